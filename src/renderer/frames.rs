//! Rendering frames: offscreen with supersampling, logged for a capture, pass by pass,
//! into the viewer's command buffer, and timed for `blinn bench`. Each is a thin caller of
//! the executor (record::record_frame).

use super::record::{self, FrameOptions, PassLog, Recording, READBACK_SPAN};
use super::{supersample, Renderer};
use crate::error::Result;
use crate::gpu::queries::{PipelineStatistics, Timestamps};
use crate::passes::FrameResources;
use crate::plan::{PassKind, PlannedPass};
use ash::vk;
use std::time::Instant;

/// One rendered frame, read back: linear RGBA f32, row-major from the top-left.
pub struct Frame {
    pub width: u32,
    pub height: u32,
    /// Empty where the renderer keeps an 8-bit target's bytes alone
    /// (Renderer::bytes_only_frames) until Frame::decode.
    pub rgba: Vec<f32>,
    /// The target's own bytes when it is 8-bit sRGB RGBA (`rgba` is them decoded).
    pub srgb8: Option<Vec<u8>>,
    /// GPU time per pass from timestamps, in milliseconds (empty if the device has none).
    pub pass_gpu_ms: Vec<(String, f64)>,
    /// GPU time of the copy from the colour target into the host-visible buffer.
    pub readback_gpu_ms: Option<f64>,
    /// CPU time to copy the mapped buffer into `srgb8` or `rgba` (decoding it to `rgba`
    /// unless the renderer keeps bytes alone).
    pub host_readback_ms: f64,
    /// The passes actually recorded, in order.
    pub recorded: Vec<PassKind>,
}

impl Frame {
    /// Fills `rgba` from the 8-bit bytes where the renderer left it empty.
    pub fn decode(&mut self) {
        if let (true, Some(bytes)) = (self.rgba.is_empty(), &self.srgb8) {
            self.rgba = decode_srgb8(bytes);
        }
    }
}

/// What `Renderer::timed_frame` measured.
#[derive(Clone, Debug)]
pub struct FrameTiming {
    /// CPU time to record the command buffer.
    pub record_ms: f64,
    /// Wall time from recording to the GPU having finished.
    pub wall_ms: f64,
    pub frame_gpu_ms: Option<f64>,
    pub pass_gpu_ms: Vec<(String, f64)>,
    pub recorded: Vec<PassKind>,
}

const FRAME_SPAN: &str = "frame";

impl Renderer {
    /// Renders `spp` jittered samples per pixel (settings) and returns their mean; GPU times
    /// are summed over the samples.
    pub fn render(&mut self) -> Result<Frame> {
        let offsets = supersample::offsets(self.spp);
        if offsets.len() == 1 {
            return self.render_once();
        }
        let (width, height) = self.readback.size();
        let mut sum: Option<Frame> = None;
        let mut accumulated = vec![0.0f32; (width * height * 4) as usize];
        for &[dx, dy] in &offsets {
            self.scene.set_jitter(dx, dy, width, height)?;
            let mut frame = self.render_once()?;
            frame.decode();
            for (a, v) in accumulated.iter_mut().zip(&frame.rgba) {
                *a += v;
            }
            sum = Some(match sum {
                None => frame,
                Some(mut total) => {
                    // By label: samples after the first reuse the shadow maps, so their passes
                    // are fewer.
                    for (label, ms) in &frame.pass_gpu_ms {
                        match total.pass_gpu_ms.iter_mut().find(|(l, _)| l == label) {
                            Some((_, t)) => *t += ms,
                            None => total.pass_gpu_ms.push((label.clone(), *ms)),
                        }
                    }
                    total.readback_gpu_ms = total.readback_gpu_ms.zip(frame.readback_gpu_ms).map(|(a, b)| a + b);
                    total.host_readback_ms += frame.host_readback_ms;
                    total
                }
            });
        }
        self.scene.set_jitter(0.0, 0.0, width, height)?;
        let n = offsets.len() as f32;
        let mut frame = sum.expect("at least one sample");
        frame.rgba = accumulated.into_iter().map(|v| v / n).collect();
        // The mean is in f32; no one sample's bytes stand for it.
        frame.srgb8 = None;
        Ok(frame)
    }

    /// Records every planned pass and the readback, submits, waits, and returns the pixels.
    /// Makes the next frame render the shadow maps again: to call when a light or a shadow
    /// caster has changed. Until then, frames after the first reuse them.
    pub fn invalidate_shadows(&mut self) {
        self.shadows_current = false;
    }

    /// Frames of an 8-bit sRGB target keep their bytes alone, without the linear f32 copy,
    /// until Frame::decode: for a PNG written as rendered. At 1024x768 the decode took 8-14
    /// ms of a one-frame render, most of it the first touch of its 12 MiB
    /// (`blinn render --timings`, "readback to host").
    pub fn bytes_only_frames(&mut self, bytes_only: bool) {
        self.decode_srgb8 = !bytes_only;
    }

    fn render_once(&mut self) -> Result<Frame> {
        self.render_once_logged(None)
    }

    /// Renders one frame (no supersampling) and logs, for each pass recorded, its barriers,
    /// its draws, its GPU time and its pipeline statistics: what a capture lists.
    pub fn render_logged(&mut self) -> Result<(Frame, Vec<PassLog>)> {
        let mut log = Vec::new();
        let frame = self.render_once_logged(Some(&mut log))?;
        for (entry, (_, ms)) in log.iter_mut().zip(&frame.pass_gpu_ms) {
            entry.gpu_ms = Some(*ms);
        }
        Ok((frame, log))
    }

    fn frame_resources(&self, slot: u32) -> FrameResources<'_> {
        FrameResources {
            scene: &self.scene,
            frame_offset: self.scene.frame_offset(slot),
            images: &self.images,
            shadows: &self.shadows,
        }
    }

    /// Runs the frame's passes one submission each, every shadow pass included, and calls
    /// `after` once each pass has completed: a capture reads the pass's outputs there, as
    /// they are at that point of the frame. The shadow maps are current afterwards.
    pub fn render_pass_by_pass(
        &mut self,
        mut after: impl FnMut(&PlannedPass, &FrameResources) -> Result<()>,
    ) -> Result<()> {
        let ctx = self.ctx.clone();
        let frame = self.frame_resources(0);
        for s in &self.passes {
            ctx.submit_and_wait(&s.planned.kind.label(), |cmd| {
                let options = FrameOptions::default();
                record::record_frame(&ctx, cmd, std::slice::from_ref(s), &frame, options, &mut Recording::default());
                Ok(())
            })?;
            after(&s.planned, &frame)?;
        }
        self.shadows_current = true;
        Ok(())
    }

    /// Records the frame's passes into `cmd` for the viewer, with frame-constant slot
    /// `slot`, leaving the image in the HDR target (color_image). The shadow passes are
    /// recorded only while the maps are not current; the queue's order makes them current
    /// for every later submission.
    pub fn record_frame(
        &mut self,
        cmd: vk::CommandBuffer,
        slot: u32,
        timestamps: Option<&mut Timestamps>,
    ) -> Vec<PassKind> {
        let frame = self.frame_resources(slot);
        let options = FrameOptions { skip_shadows: self.shadows_current, ..FrameOptions::default() };
        let mut rec = Recording { timestamps, ..Recording::default() };
        let recorded = record::record_frame(&self.ctx, cmd, &self.passes, &frame, options, &mut rec);
        self.shadows_current = true;
        recorded
    }

    /// One frame for `blinn bench`: the passes only (no readback), submitted and waited
    /// for, with the CPU time spent recording, the wall time, and GPU time per pass and for
    /// the whole frame from timestamps.
    pub fn timed_frame(&mut self) -> Result<FrameTiming> {
        let ctx = self.ctx.clone();
        let frame =
            FrameResources { scene: &self.scene, frame_offset: 0, images: &self.images, shadows: &self.shadows };
        // The whole frame's span takes the slot the readback's has in a render.
        let options = FrameOptions {
            skip_shadows: self.shadows_current,
            frame_span: Some(FRAME_SPAN),
            ..FrameOptions::default()
        };
        let (passes, timestamps) = (&self.passes, &mut self.timestamps);
        let mut record_ms = 0.0;
        let mut recorded = Vec::new();
        let start = Instant::now();
        ctx.submit_and_wait("bench frame", |cmd| {
            let recording_start = Instant::now();
            let mut rec = Recording { timestamps: timestamps.as_mut(), ..Recording::default() };
            recorded = record::record_frame(&ctx, cmd, passes, &frame, options, &mut rec);
            record_ms = recording_start.elapsed().as_secs_f64() * 1e3;
            Ok(())
        })?;
        let wall_ms = start.elapsed().as_secs_f64() * 1e3;
        self.shadows_current = true;
        let mut pass_gpu_ms = match &self.timestamps {
            Some(ts) => ts.read_ms()?,
            None => Vec::new(),
        };
        let frame_gpu_ms = match pass_gpu_ms.first() {
            Some((label, _)) if label == FRAME_SPAN => Some(pass_gpu_ms.remove(0).1),
            _ => None,
        };
        Ok(FrameTiming { record_ms, wall_ms, frame_gpu_ms, pass_gpu_ms, recorded })
    }

    fn render_once_logged(&mut self, mut log: Option<&mut Vec<PassLog>>) -> Result<Frame> {
        let ctx = self.ctx.clone();
        if log.is_some() && self.statistics.is_none() {
            self.statistics = PipelineStatistics::new(&ctx, self.passes.len() as u32)?;
        }
        let logging = log.is_some();
        // The shadow maps depend on the lights and the casters only, which a renderer's scene
        // does not change: once rendered, they are current until invalidate_shadows.
        let options = FrameOptions {
            skip_shadows: self.shadows_current,
            readback: Some(&self.readback),
            ..FrameOptions::default()
        };
        let frame =
            FrameResources { scene: &self.scene, frame_offset: 0, images: &self.images, shadows: &self.shadows };
        let (passes, timestamps) = (&self.passes, &mut self.timestamps);
        let statistics = if logging { self.statistics.as_mut() } else { None };
        let mut rec = Recording { timestamps: timestamps.as_mut(), statistics, log: log.as_deref_mut() };
        let mut recorded = Vec::new();
        ctx.submit_and_wait("frame", |cmd| {
            recorded = record::record_frame(&ctx, cmd, passes, &frame, options, &mut rec);
            Ok(())
        })?;
        self.shadows_current = true;
        if let (Some(log), Some(stats)) = (log, self.statistics.as_ref()) {
            for (entry, s) in log.iter_mut().zip(stats.read()?) {
                entry.statistics = Some(s);
            }
        }
        let mut pass_gpu_ms = match &self.timestamps {
            Some(ts) => ts.read_ms()?,
            None => Vec::new(),
        };
        let readback_gpu_ms = match pass_gpu_ms.last() {
            Some((label, _)) if label == READBACK_SPAN => pass_gpu_ms.pop().map(|(_, ms)| ms),
            _ => None,
        };
        let (width, height) = self.readback.size();
        let start = Instant::now();
        // An 8-bit sRGB target (--hdr-format srgb8) keeps its bytes too: a PNG is written
        // from them as they are.
        let (rgba, srgb8) = if self.readback.format() == vk::Format::R8G8B8A8_SRGB {
            let bytes = self.readback.rgba8()?;
            (if self.decode_srgb8 { decode_srgb8(&bytes) } else { Vec::new() }, Some(bytes))
        } else {
            (self.readback.rgba_f32()?, None)
        };
        let host_readback_ms = start.elapsed().as_secs_f64() * 1e3;
        Ok(Frame { width, height, rgba, srgb8, pass_gpu_ms, readback_gpu_ms, host_readback_ms, recorded })
    }
}

/// A colour readback as linear RGBA f32: an 8-bit sRGB image (--hdr-format srgb8, an 8-bit
/// KTX2 environment cube) has its RGB decoded (the gpu layer reads formats, not colour
/// spaces), alpha as stored.
pub fn linear_rgba(readback: &crate::gpu::readback::Readback) -> Result<Vec<f32>> {
    if readback.format() != vk::Format::R8G8B8A8_SRGB {
        return readback.rgba_f32();
    }
    Ok(decode_srgb8(&readback.rgba8()?))
}

/// 8-bit sRGB RGBA as linear f32: RGB through the table of decoded codes, alpha as stored.
pub fn decode_srgb8(bytes: &[u8]) -> Vec<f32> {
    let table = crate::scene::srgb::srgb8_to_linear();
    bytes
        .chunks_exact(4)
        .flat_map(|c| [table[c[0] as usize], table[c[1] as usize], table[c[2] as usize], f32::from(c[3]) / 255.0])
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bytes_only_frame_decodes_to_what_a_decoded_one_holds() {
        let bytes = vec![0u8, 128, 255, 64, 10, 20, 30, 255];
        let mut frame = Frame {
            width: 2,
            height: 1,
            rgba: Vec::new(),
            srgb8: Some(bytes.clone()),
            pass_gpu_ms: Vec::new(),
            readback_gpu_ms: None,
            host_readback_ms: 0.0,
            recorded: Vec::new(),
        };
        frame.decode();
        assert_eq!(frame.rgba, decode_srgb8(&bytes));
        assert_eq!(frame.rgba.len(), 8);
        // A frame that has its f32 pixels keeps them.
        frame.rgba[0] = 0.25;
        frame.decode();
        assert_eq!(frame.rgba[0], 0.25);
    }
}
