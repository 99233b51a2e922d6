//! GPU time of one frame, measured the way every study does it: warm-up frames first (the
//! first use of a pipeline includes LLVM compilation on lavapipe), then the median of many
//! frames' timestamp sums.

use crate::error::Result;
use crate::renderer::{Frame, Renderer};
use std::io::{IsTerminal, Write};

pub const WARMUP_FRAMES: usize = 3;
pub const TIMED_FRAMES: usize = 20;

/// Renders warm-up and timed frames; returns the last frame and the median GPU milliseconds
/// (sum over passes, from timestamps). `label` is shown in the progress line.
pub fn median_gpu_ms(renderer: &mut Renderer, label: &str) -> Result<(Frame, f64)> {
    let (frame, times) = timed_frames(renderer, label, &[""])?;
    Ok((frame, times[0]))
}

/// Like median_gpu_ms, with the GPU time of groups of passes: for each prefix, the median
/// over frames of the summed time of the passes whose label starts with it.
pub fn median_pass_ms(renderer: &mut Renderer, label: &str, prefixes: &[&str]) -> Result<Vec<f64>> {
    Ok(timed_frames(renderer, label, prefixes)?.1)
}

fn timed_frames(renderer: &mut Renderer, label: &str, prefixes: &[&str]) -> Result<(Frame, Vec<f64>)> {
    let mut samples = vec![Vec::with_capacity(TIMED_FRAMES); prefixes.len()];
    let mut last = None;
    step(&format!("{label}: {} frames", WARMUP_FRAMES + TIMED_FRAMES));
    for i in 0..WARMUP_FRAMES + TIMED_FRAMES {
        progress(&format!("{label}: frame {}/{}", i + 1, WARMUP_FRAMES + TIMED_FRAMES));
        // Every pass every frame: the studies time the work a frame does when nothing can be
        // reused, shadow maps included.
        renderer.invalidate_shadows();
        let frame = renderer.render()?;
        if i >= WARMUP_FRAMES {
            for (prefix, times) in prefixes.iter().zip(&mut samples) {
                // fold, not sum: an empty f64 sum is -0.0, which the reports would print as "-0".
                times.push(
                    frame.pass_gpu_ms.iter().filter(|(l, _)| l.starts_with(prefix)).fold(0.0, |sum, (_, ms)| sum + ms),
                );
            }
        }
        last = Some(frame);
    }
    let medians = samples.iter_mut().map(|t| median(t)).collect();
    Ok((last.expect("at least one frame"), medians))
}

fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

/// One progress line on stderr, rewritten in place on a terminal; elsewhere (a CI log)
/// only the steps are printed, one line each, so the log shows where time goes.
pub fn progress(text: &str) {
    let mut err = std::io::stderr();
    if err.is_terminal() {
        let _ = write!(err, "\r\x1b[2K{text}");
        let _ = err.flush();
    }
}

/// The start of a step: a progress line on a terminal, a line of its own elsewhere.
pub fn step(text: &str) {
    if std::io::stderr().is_terminal() {
        progress(text);
    } else {
        eprintln!("{text}");
    }
}

/// Ends the progress line.
pub fn progress_done() {
    if std::io::stderr().is_terminal() {
        eprintln!();
    }
}
