//! The executor: the only code that records passes. For every pass it derives the barriers
//! from the uses the plan declared (mapped through the renderer's Resource -> image table,
//! level by level), and wraps the pass in a debug label, a timestamp pair and, when asked, a
//! pipeline-statistics query; for a capture it logs what it recorded.

use crate::gpu::barriers::TransitionRecord;
use crate::gpu::queries::{PassStatistics, PipelineStatistics, Timestamps};
use crate::gpu::readback::Readback;
use crate::gpu::recording::Recorder;
use crate::gpu::{labels, BarrierBatch, Context, ImageUse};
use crate::passes::{DrawRecord, FrameResources, Pass};
use crate::plan::resources::Access;
use crate::plan::{PassKind, PlannedPass};
use ash::vk;

/// A pass of the plan and the object that records it.
pub struct Scheduled {
    pub planned: PlannedPass,
    pub pass: Box<dyn Pass>,
}

/// What a capture lists of one recorded pass.
#[derive(Clone, Debug)]
pub struct PassLog {
    pub kind: PassKind,
    pub label: String,
    /// The layout transitions recorded before the pass (and between its steps).
    pub barriers: Vec<TransitionRecord>,
    pub draws: Vec<DrawRecord>,
    /// Pipeline statistics, where the device has the query.
    pub statistics: Option<PassStatistics>,
    pub gpu_ms: Option<f64>,
}

/// What a recording also writes: timestamps, statistics, the capture log.
#[derive(Default)]
pub struct Recording<'a> {
    pub timestamps: Option<&'a mut Timestamps>,
    pub statistics: Option<&'a mut PipelineStatistics>,
    pub log: Option<&'a mut Vec<PassLog>>,
}

/// How a frame is recorded.
#[derive(Clone, Copy, Default)]
pub struct FrameOptions<'a> {
    /// The shadow maps are current: leave the shadow passes out.
    pub skip_shadows: bool,
    /// Copy the HDR target into this readback buffer after the passes, in a span of its own.
    pub readback: Option<&'a Readback>,
    /// One timestamp span around the whole frame, before the passes' own.
    pub frame_span: Option<&'a str>,
}

pub const READBACK_SPAN: &str = "readback";

/// The executor's mapping of a planned access to an image use, and whether the old contents
/// go; None for buffers (host writes before the submission are visible to it) and for mip
/// chains, whose passes declare their uses level by level.
fn image_use(access: Access) -> Option<(ImageUse, bool)> {
    match access {
        Access::ColourTarget { keep } => Some((ImageUse::ColorAttachment, !keep)),
        Access::DepthTarget { keep } => Some((ImageUse::DepthAttachment, !keep)),
        Access::SampledFragment => Some((ImageUse::SampledByFragment, false)),
        Access::SampledGraphics => Some((ImageUse::SampledByGraphics, false)),
        Access::SampledTessellation => Some((ImageUse::SampledByTessellation, false)),
        Access::SampledCompute => Some((ImageUse::SampledByCompute, false)),
        Access::StorageWrite => Some((ImageUse::StorageCompute, true)),
        Access::StorageReadWrite => Some((ImageUse::StorageCompute, false)),
        Access::MipBlits | Access::BufferRead => None,
    }
}

/// Declares the image uses of step `step` of a pass in `batch`: the pass's own where it has
/// finer ones, else the plan's, mapped through the frame's image table.
fn declare_step<'a>(batch: &mut BarrierBatch<'a>, s: &Scheduled, step: u32, frame: &FrameResources<'a>) {
    if let Some(uses) = s.pass.step_uses(step, frame) {
        for a in uses {
            batch.use_levels(a.image, a.levels, a.usage, a.discard);
        }
        return;
    }
    for u in &s.planned.uses {
        let Some((usage, discard)) = image_use(u.access) else { continue };
        for image in frame.images.of(u.resource) {
            batch.use_levels(image, u.levels.within(image.mip_levels()), usage, discard);
        }
    }
}

/// Records one pass: per step its barriers, then its commands; all in one label, span and
/// statistics query. Returns the transitions recorded.
fn record_pass(recorder: &Recorder, s: &Scheduled, frame: &FrameResources, rec: &mut Recording) {
    let (ctx, cmd) = (recorder.context(), recorder.command_buffer());
    let label = s.planned.kind.label();
    labels::begin(ctx, cmd, &label);
    let span = rec.timestamps.as_deref_mut().and_then(|ts| ts.begin(cmd, &label));
    let mut barriers = Vec::new();
    let mut query = None;
    for step in 0..s.pass.steps(frame) {
        let mut batch = BarrierBatch::default();
        declare_step(&mut batch, s, step, frame);
        batch.record(ctx, cmd);
        if rec.log.is_some() {
            barriers.extend(batch.records);
        }
        if step == 0 && s.pass.takes_statistics() {
            query = rec.statistics.as_deref_mut().and_then(|stats| stats.begin(cmd));
        }
        s.pass.record(step, recorder, frame);
    }
    if let (Some(stats), Some(query)) = (rec.statistics.as_deref_mut(), query) {
        stats.end(cmd, query);
    }
    if let (Some(ts), Some(span)) = (rec.timestamps.as_deref_mut(), span) {
        ts.end(cmd, span);
    }
    if let Some(log) = rec.log.as_deref_mut() {
        log.push(PassLog {
            kind: s.planned.kind,
            label,
            barriers,
            draws: s.pass.draws(frame),
            statistics: None,
            gpu_ms: None,
        });
    }
    labels::end(ctx, cmd);
}

/// Records `passes` in order (the shadow passes unless `options.skip_shadows`), then the
/// readback if asked; returns the passes recorded.
pub fn record_frame(
    ctx: &Context,
    cmd: vk::CommandBuffer,
    passes: &[Scheduled],
    frame: &FrameResources,
    options: FrameOptions,
    rec: &mut Recording,
) -> Vec<PassKind> {
    if let Some(ts) = rec.timestamps.as_deref_mut() {
        ts.reset(cmd);
    }
    if let Some(stats) = rec.statistics.as_deref_mut() {
        stats.reset(cmd);
    }
    let frame_span =
        options.frame_span.and_then(|name| rec.timestamps.as_deref_mut().and_then(|ts| ts.begin(cmd, name)));
    // SAFETY: the caller's `cmd` is recording; the renderer keeps every pass's objects and
    // the frame's resources alive until the submission is done (it waits for it, and the
    // viewer's frames in flight retire nothing before their fence).
    let recorder = unsafe { Recorder::new(ctx, cmd) };
    let mut recorded = Vec::new();
    for s in passes {
        if options.skip_shadows && matches!(s.planned.kind, PassKind::Shadow { .. }) {
            continue;
        }
        record_pass(&recorder, s, frame, rec);
        recorded.push(s.planned.kind);
    }
    if let (Some(ts), Some(span)) = (rec.timestamps.as_deref_mut(), frame_span) {
        ts.end(cmd, span);
    }
    if let Some(readback) = options.readback {
        labels::begin(ctx, cmd, READBACK_SPAN);
        let span = rec.timestamps.as_deref_mut().and_then(|ts| ts.begin(cmd, READBACK_SPAN));
        readback.record(ctx, cmd, frame.images.colour());
        if let (Some(ts), Some(span)) = (rec.timestamps.as_deref_mut(), span) {
            ts.end(cmd, span);
        }
        labels::end(ctx, cmd);
    }
    recorded
}

/// Runs the once-passes in one submission and waits; returns each pass's GPU time where the
/// device has timestamps.
pub fn run_once(ctx: &Context, passes: &[Scheduled], frame: &FrameResources) -> crate::Result<Vec<(String, f64)>> {
    if passes.is_empty() {
        return Ok(Vec::new());
    }
    let mut timestamps = Timestamps::new(ctx, passes.len() as u32)?;
    ctx.submit_and_wait("once passes", |cmd| {
        let mut rec = Recording { timestamps: timestamps.as_mut(), ..Recording::default() };
        record_frame(ctx, cmd, passes, frame, FrameOptions::default(), &mut rec);
        Ok(())
    })?;
    match &timestamps {
        Some(ts) => ts.read_ms(),
        None => Ok(Vec::new()),
    }
}
