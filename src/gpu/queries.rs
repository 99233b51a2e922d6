//! GPU timestamps: a pair of queries around each pass, read back after the frame completes.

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
        unsafe {
            self.ctx.device().cmd_write_timestamp2(cmd, vk::PipelineStageFlags2::ALL_COMMANDS, self.pool, span * 2)
        };
        Some(span)
    }

    pub fn end(&mut self, cmd: vk::CommandBuffer, span: u32) {
        // SAFETY: as in begin.
        unsafe {
            self.ctx.device().cmd_write_timestamp2(cmd, vk::PipelineStageFlags2::ALL_COMMANDS, self.pool, span * 2 + 1)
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
