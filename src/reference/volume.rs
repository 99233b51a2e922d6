//! Volume rendering in f64: a ray marched through a volume's box, each sample's value through
//! a transfer function, composited front to back or back to front; the truth for the volume
//! pass's tests and `blinn study volume`, at whatever step is asked (1/16 of a voxel for the
//! truth).
//!
//! Conventions, shared with shaders/volume.frag: the box is the unit cube of texture
//! coordinates mapped to the world by a matrix; voxel i's centre is at (i + 0.5) / n; values
//! between centres are trilinear (or the nearest's), clamped at the edges.

use crate::scene::volume::VolumeData;
use glam::{DMat4, DVec3, DVec4};

/// The transfer function: RGBA points over the normalised value, linear between them and
/// clamped to the first and last outside; points sorted by x.
#[derive(Clone, Debug, PartialEq)]
pub struct Transfer {
    pub points: Vec<(f64, DVec4)>,
}

impl Transfer {
    pub fn at(&self, x: f64) -> DVec4 {
        let p = &self.points;
        let Some(first) = p.first() else { return DVec4::ZERO };
        if x <= first.0 {
            return first.1;
        }
        for w in p.windows(2) {
            let ((x0, c0), (x1, c1)) = (w[0], w[1]);
            if x <= x1 {
                let t = if x1 > x0 { (x - x0) / (x1 - x0) } else { 1.0 };
                return c0 + (c1 - c0) * t;
            }
        }
        p[p.len() - 1].1
    }

    /// A transfer function given as n evenly spaced texels read with linear filtering and
    /// clamping (CUDA's volumeRender): texel i sits at x = (i + 0.5) / n.
    pub fn from_texels(texels: &[DVec4]) -> Transfer {
        let n = texels.len() as f64;
        Transfer { points: texels.iter().enumerate().map(|(i, &c)| ((i as f64 + 0.5) / n, c)).collect() }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Compositing {
    /// From the eye: a = tf.a * density, sum += (rgb * a, a) * (1 - sum.a), stopping at the
    /// cutoff.
    FrontToBack,
    /// From the far side of the box towards the eye: sum = lerp(sum, tf, tf.a * density),
    /// without early exit.
    BackToFront,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sampling {
    Trilinear,
    Nearest,
}

/// Everything a march needs besides the volume and the ray.
#[derive(Clone, Debug)]
pub struct March {
    /// World units between samples.
    pub step: f64,
    pub max_steps: u32,
    pub density: f64,
    pub brightness: f64,
    /// The lookup is at (v - offset) * scale.
    pub offset: f64,
    pub scale: f64,
    pub transfer: Transfer,
    pub compositing: Compositing,
    pub sampling: Sampling,
    /// Front to back: stop once the accumulated alpha passes this.
    pub cutoff: f64,
    /// Opacity correction for the step: alpha' = 1 - (1 - alpha)^(step / reference_step).
    pub correction: Option<f64>,
}

/// The volume's value at texture coordinate `t` (the unit cube).
pub fn sample(volume: &VolumeData, t: DVec3, sampling: Sampling) -> f64 {
    let dims = [volume.width, volume.height, volume.depth];
    let at = |i: [i64; 3]| {
        let c = |k: usize| i[k].clamp(0, i64::from(dims[k]) - 1) as usize;
        let index = (c(2) * dims[1] as usize + c(1)) * dims[0] as usize + c(0);
        f64::from(volume.texels[index * volume.format.channels()])
    };
    let p = [t.x, t.y, t.z];
    match sampling {
        Sampling::Nearest => at([0, 1, 2].map(|k| (p[k] * f64::from(dims[k])).floor() as i64)),
        Sampling::Trilinear => {
            let u = [0, 1, 2].map(|k| p[k] * f64::from(dims[k]) - 0.5);
            let base = u.map(|v| v.floor() as i64);
            let f = [0, 1, 2].map(|k| u[k] - base[k] as f64);
            let mut sum = 0.0;
            for corner in 0..8 {
                let bit = |k: usize| (corner >> k) & 1;
                let w: f64 = (0..3).map(|k| if bit(k) == 1 { f[k] } else { 1.0 - f[k] }).product();
                sum += w * at([0, 1, 2].map(|k| base[k] + bit(k) as i64));
            }
            sum
        }
    }
}

/// Where the ray origin + t dir is inside the unit cube after `to_box` (world to texture
/// coordinates): (t_near, t_far) with t_near >= 0, or None when it misses.
pub fn box_interval(to_box: &DMat4, origin: DVec3, dir: DVec3) -> Option<(f64, f64)> {
    let o = to_box.transform_point3(origin);
    let d = to_box.transform_vector3(dir);
    let (mut near, mut far) = (0.0f64, f64::INFINITY);
    for k in 0..3 {
        if d[k] == 0.0 {
            if !(0.0..=1.0).contains(&o[k]) {
                return None;
            }
            continue;
        }
        let (a, b) = ((0.0 - o[k]) / d[k], (1.0 - o[k]) / d[k]);
        near = near.max(a.min(b));
        far = far.min(a.max(b));
    }
    (near <= far).then_some((near, far))
}

/// The premultiplied RGBA the march of `ray` (unit `dir`) gives through the volume whose
/// box is `box_matrix` (texture coordinates to world), stopping at `t_opaque` (the first
/// opaque surface, infinity for none), times the brightness.
pub fn march(
    volume: &VolumeData,
    box_matrix: &DMat4,
    (origin, dir): (DVec3, DVec3),
    t_opaque: f64,
    m: &March,
) -> DVec4 {
    let to_box = box_matrix.inverse();
    let Some((near, far)) = box_interval(&to_box, origin, dir) else { return DVec4::ZERO };
    let far = far.min(t_opaque);
    if far <= near {
        return DVec4::ZERO;
    }
    // (the transfer function's RGBA at t, the sample's opacity: tf.a * density, corrected).
    let colour = |t: f64| {
        let v = sample(volume, to_box.transform_point3(origin + dir * t), m.sampling);
        let c = m.transfer.at((v - m.offset) * m.scale);
        let mut a = c.w * m.density;
        if let Some(reference) = m.correction {
            a = 1.0 - (1.0 - a.clamp(0.0, 1.0)).powf(m.step / reference);
        }
        (c, a)
    };
    let mut sum = DVec4::ZERO;
    match m.compositing {
        Compositing::FrontToBack => {
            let mut t = near;
            for _ in 0..m.max_steps {
                let (c, a) = colour(t);
                let premultiplied = DVec4::new(c.x * a, c.y * a, c.z * a, a);
                sum += premultiplied * (1.0 - sum.w);
                if sum.w > m.cutoff {
                    break;
                }
                t += m.step;
                if t > far {
                    break;
                }
            }
        }
        Compositing::BackToFront => {
            let mut t = far;
            for _ in 0..m.max_steps {
                let (c, a) = colour(t);
                sum = sum.lerp(c, a);
                t -= m.step;
                if t < near {
                    break;
                }
            }
        }
    }
    sum * m.brightness
}
