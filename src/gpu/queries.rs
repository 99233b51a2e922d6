//! GPU timestamps: a pair of queries around each pass, read back after the frame completes;
//! and pipeline statistics (shader invocations, primitives) per pass, for captures.

use super::context::Context;
use super::deferred::Retired;
use crate::error::{Result, VkContext};
use ash::vk;

pub struct Timestamps {
    ctx: Context,
    pool: vk::QueryPool,
    capacity: u32,
    labels: Vec<String>,
}

impl Timestamps {
    /// `None` when the queue cannot write timestamps (timestampValidBits == 0).
    pub fn new(ctx: &Context, max_spans: u32) -> Result<Option<Timestamps>> {
        if ctx.info().timestamp_valid_bits == 0 {
            return Ok(None);
        }
        let capacity = max_spans * 2;
        let info = vk::QueryPoolCreateInfo::default().query_type(vk::QueryType::TIMESTAMP).query_count(capacity);
        // SAFETY: valid device and create info.
        let pool = unsafe { ctx.device().create_query_pool(&info, None) }.vk("vkCreateQueryPool")?;
        ctx.set_name(pool, "timestamps");
        Ok(Some(Timestamps { ctx: ctx.clone(), pool, capacity, labels: Vec::new() }))
    }

    /// Resets the pool; must be recorded before the first span of the frame.
    pub fn reset(&mut self, cmd: vk::CommandBuffer) {
        self.labels.clear();
        // SAFETY: our pool, recorded outside any render pass.
        unsafe { self.ctx.device().cmd_reset_query_pool(cmd, self.pool, 0, self.capacity) };
    }

    /// Starts a span; returns its index, or `None` when the pool is full.
    pub fn begin(&mut self, cmd: vk::CommandBuffer, label: &str) -> Option<u32> {
        let span = self.labels.len() as u32;
        if (span + 1) * 2 > self.capacity {
            return None;
        }
        self.labels.push(label.to_string());
        // SAFETY: the query was reset in this command buffer and is written once.
        unsafe { self.ctx.cmds().write_timestamp2(cmd, vk::PipelineStageFlags2::ALL_COMMANDS, self.pool, span * 2) };
        Some(span)
    }

    pub fn end(&mut self, cmd: vk::CommandBuffer, span: u32) {
        // SAFETY: as in begin.
        unsafe {
            self.ctx.cmds().write_timestamp2(cmd, vk::PipelineStageFlags2::ALL_COMMANDS, self.pool, span * 2 + 1)
        };
    }

    /// Milliseconds per span, in the order begun. Call after the submission completed.
    pub fn read_ms(&self) -> Result<Vec<(String, f64)>> {
        let count = self.labels.len() as u32 * 2;
        if count == 0 {
            return Ok(Vec::new());
        }
        let mut ticks = vec![0u64; count as usize];
        // SAFETY: the queries were written by a completed submission.
        unsafe {
            self.ctx.device().get_query_pool_results(
                self.pool,
                0,
                &mut ticks,
                vk::QueryResultFlags::TYPE_64 | vk::QueryResultFlags::WAIT,
            )
        }
        .vk("vkGetQueryPoolResults")?;
        let bits = self.ctx.info().timestamp_valid_bits;
        let mask = if bits >= 64 { u64::MAX } else { (1u64 << bits) - 1 };
        let period_ns = f64::from(self.ctx.info().timestamp_period);
        Ok(self
            .labels
            .iter()
            .enumerate()
            .map(|(i, label)| {
                let elapsed = (ticks[2 * i + 1] & mask).wrapping_sub(ticks[2 * i] & mask) & mask;
                (label.clone(), elapsed as f64 * period_ns * 1e-6)
            })
            .collect())
    }
}

impl Drop for Timestamps {
    fn drop(&mut self) {
        self.ctx.retire(Retired::QueryPool(self.pool));
    }
}

/// What one pass did, from a pipeline-statistics query.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PassStatistics {
    pub input_primitives: u64,
    pub vertex_invocations: u64,
    pub clipping_primitives: u64,
    pub fragment_invocations: u64,
}

/// One pipeline-statistics query per pass.
pub struct PipelineStatistics {
    ctx: Context,
    pool: vk::QueryPool,
    capacity: u32,
    used: u32,
}

/// In the order Vulkan writes the results: by bit position.
const STATISTICS: [vk::QueryPipelineStatisticFlags; 4] = [
    vk::QueryPipelineStatisticFlags::INPUT_ASSEMBLY_PRIMITIVES,
    vk::QueryPipelineStatisticFlags::VERTEX_SHADER_INVOCATIONS,
    vk::QueryPipelineStatisticFlags::CLIPPING_PRIMITIVES,
    vk::QueryPipelineStatisticFlags::FRAGMENT_SHADER_INVOCATIONS,
];

impl PipelineStatistics {
    /// `None` when the device has no pipelineStatisticsQuery feature.
    pub fn new(ctx: &Context, passes: u32) -> Result<Option<PipelineStatistics>> {
        if !ctx.info().pipeline_statistics || passes == 0 {
            return Ok(None);
        }
        let flags = STATISTICS.iter().fold(vk::QueryPipelineStatisticFlags::empty(), |a, &f| a | f);
        let info = vk::QueryPoolCreateInfo::default()
            .query_type(vk::QueryType::PIPELINE_STATISTICS)
            .query_count(passes)
            .pipeline_statistics(flags);
        // SAFETY: valid device and create info; the feature is enabled.
        let pool = unsafe { ctx.device().create_query_pool(&info, None) }.vk("vkCreateQueryPool")?;
        ctx.set_name(pool, "pipeline statistics");
        Ok(Some(PipelineStatistics { ctx: ctx.clone(), pool, capacity: passes, used: 0 }))
    }

    pub fn reset(&mut self, cmd: vk::CommandBuffer) {
        self.used = 0;
        // SAFETY: our pool, outside any render pass.
        unsafe { self.ctx.device().cmd_reset_query_pool(cmd, self.pool, 0, self.capacity) };
    }

    /// Begins the next query (outside a render pass instance); None when the pool is full.
    pub fn begin(&mut self, cmd: vk::CommandBuffer) -> Option<u32> {
        if self.used >= self.capacity {
            return None;
        }
        let query = self.used;
        self.used += 1;
        // SAFETY: reset in this command buffer, begun and ended once.
        unsafe { self.ctx.device().cmd_begin_query(cmd, self.pool, query, vk::QueryControlFlags::empty()) };
        Some(query)
    }

    pub fn end(&mut self, cmd: vk::CommandBuffer, query: u32) {
        // SAFETY: begun in this command buffer.
        unsafe { self.ctx.device().cmd_end_query(cmd, self.pool, query) };
    }

    /// The statistics of every query begun, in order. Call after the submission completed.
    pub fn read(&self) -> Result<Vec<PassStatistics>> {
        if self.used == 0 {
            return Ok(Vec::new());
        }
        // ash reads one element per query: each is STATISTICS.len() 64-bit values.
        let mut values = vec![[0u64; STATISTICS.len()]; self.used as usize];
        // SAFETY: the queries were written by a completed submission.
        unsafe {
            self.ctx.device().get_query_pool_results(
                self.pool,
                0,
                &mut values,
                vk::QueryResultFlags::TYPE_64 | vk::QueryResultFlags::WAIT,
            )
        }
        .vk("vkGetQueryPoolResults")?;
        Ok(values
            .iter()
            .map(|v| PassStatistics {
                input_primitives: v[0],
                vertex_invocations: v[1],
                clipping_primitives: v[2],
                fragment_invocations: v[3],
            })
            .collect())
    }
}

impl Drop for PipelineStatistics {
    fn drop(&mut self) {
        self.ctx.retire(Retired::QueryPool(self.pool));
    }
}
