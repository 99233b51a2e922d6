//! Volume rendering in f64: a ray marched through a volume's box, each sample's value through
//! a transfer function, composited front to back or back to front; the truth for the volume
//! pass's tests and `blinn study volume`, at whatever step is asked (1/16 of a voxel for the
//! truth).
//!
//! Conventions, shared with shaders/volume.frag: the box is the unit cube of texture
//! coordinates mapped to the world by a matrix; voxel i's centre is at (i + 0.5) / n; values
//! between centres are trilinear (or the nearest's), clamped at the edges.

use super::blinn_phong::{incidence, light_term, safe_normalize, RefLight, RefMaterial};
use crate::scene::volume::VolumeData;
use glam::{DMat3, DMat4, DVec3, DVec4};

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
    /// Blinn-Phong lighting of the samples; None: the transfer colour as it is.
    pub shading: Option<Shading>,
}

/// How samples are lit (scene::volume_look::VolumeShading, with the scene's light).
#[derive(Clone, Debug)]
pub struct Shading {
    pub specular: f64,
    pub shininess: f64,
    /// Ia.
    pub ambient: DVec3,
    pub lights: Vec<RefLight>,
}

/// The value's gradient at texture coordinate `t`, per world unit: central differences one
/// voxel apart along each texture axis (sampled as the march samples), taken to the world by
/// the chain rule, through the transpose of `to_box`'s linear part.
pub fn gradient(volume: &VolumeData, to_box: &DMat4, t: DVec3, sampling: Sampling) -> DVec3 {
    let dims = DVec3::new(f64::from(volume.width), f64::from(volume.height), f64::from(volume.depth));
    let along = |k: usize| {
        let h = DVec3::AXES[k] / dims[k];
        (sample(volume, t + h, sampling) - sample(volume, t - h, sampling)) * dims[k] * 0.5
    };
    let in_texture = DVec3::new(along(0), along(1), along(2));
    DMat3::from_mat4(*to_box).transpose() * in_texture
}

/// A sample's lit colour: ka = kd = `rgb`, ks grey, the normal the gradient's opposite turned
/// to face the viewer (lighting is two-sided: a ray meets the far side of a shell as often as
/// the near one); a zero gradient gets the ambient term alone. `v` points to the viewer.
pub fn shade_sample(rgb: DVec3, gradient: DVec3, p: DVec3, v: DVec3, s: &Shading) -> DVec3 {
    let mut n = safe_normalize(-gradient);
    if n.dot(v) < 0.0 {
        n = -n;
    }
    let m = RefMaterial { ka: rgb, kd: rgb, ks: DVec3::splat(s.specular), p: s.shininess };
    s.lights.iter().fold(m.ka * s.ambient, |sum, light| {
        let (l, irradiance) = incidence(light, p);
        sum + light_term(n, v, l, irradiance, &m)
    })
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
    // (the transfer function's RGBA at t, lit if asked, the sample's opacity: tf.a * density,
    // corrected).
    let colour = |t: f64| {
        let p = origin + dir * t;
        let texture = to_box.transform_point3(p);
        let v = sample(volume, texture, m.sampling);
        let mut c = m.transfer.at((v - m.offset) * m.scale);
        let mut a = c.w * m.density;
        if let Some(reference) = m.correction {
            a = 1.0 - (1.0 - a.clamp(0.0, 1.0)).powf(m.step / reference);
        }
        if let Some(shading) = m.shading.as_ref().filter(|_| a != 0.0) {
            let g = gradient(volume, &to_box, texture, m.sampling);
            c = shade_sample(c.truncate(), g, p, -dir, shading).extend(c.w);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::volume::VolumeFormat;

    /// A 16^3 volume whose value is its texture coordinate x (at voxel centres, and so
    /// everywhere trilinear reaches between them).
    fn ramp_x() -> VolumeData {
        VolumeData::from_fn("ramp", (16, 16, 16), VolumeFormat::R32F, |x, _, _| [(x as f32 + 0.5) / 16.0; 4])
    }

    #[test]
    fn the_gradient_follows_the_box_to_the_world() {
        // The box: 2 long along its texture x, turned 90 degrees about z, so texture x runs
        // along world y; the value rises by 1 over 2 world units of y.
        let box_matrix =
            DMat4::from_rotation_z(std::f64::consts::FRAC_PI_2) * DMat4::from_scale(DVec3::new(2.0, 1.0, 1.0));
        let to_box = box_matrix.inverse();
        let g = gradient(&ramp_x(), &to_box, DVec3::new(0.5, 0.4, 0.6), Sampling::Trilinear);
        assert!(g.abs_diff_eq(DVec3::new(0.0, 0.5, 0.0), 1e-12), "{g}");
        // At the edge, the clamped sample halves the difference: one-sided, not wrong-signed.
        let edge = gradient(&ramp_x(), &to_box, DVec3::new(0.5 / 16.0, 0.4, 0.6), Sampling::Trilinear);
        assert!(edge.y > 0.0 && edge.y < 0.5, "{edge}");
    }

    fn shading(lights: Vec<RefLight>) -> Shading {
        Shading { specular: 0.5, shininess: 16.0, ambient: DVec3::splat(0.1), lights }
    }

    #[test]
    fn a_zero_gradient_gets_the_ambient_term_alone() {
        let s = shading(vec![RefLight::point(DVec3::new(0.0, 0.0, 2.0), DVec3::ONE)]);
        let rgb = DVec3::new(0.8, 0.4, 0.2);
        let lit = shade_sample(rgb, DVec3::ZERO, DVec3::ZERO, DVec3::Z, &s);
        assert_eq!(lit, rgb * 0.1);
    }

    #[test]
    fn lighting_is_two_sided_and_follows_the_lambert_and_blinn_terms() {
        // A light straight ahead of the viewer, the gradient along the view: n = v = l, so
        // the sample gets ka*Ia + kd*I + ks*I whichever way the gradient points.
        let s = shading(vec![RefLight::point(DVec3::new(0.0, 0.0, 1.0), DVec3::ONE)]);
        let rgb = DVec3::new(0.8, 0.4, 0.2);
        let want = rgb * 0.1 + rgb + DVec3::splat(0.5);
        for g in [DVec3::Z, -DVec3::Z * 3.0] {
            let lit = shade_sample(rgb, g, DVec3::ZERO, DVec3::Z, &s);
            assert!(lit.abs_diff_eq(want, 1e-12), "gradient {g}: {lit}");
        }
        // The normal turned 60 degrees from the light (and the half vector, which is v = l):
        // kd*I*cos 60 and ks*I*cos^16 60.
        let n = DVec3::new(60f64.to_radians().sin(), 0.0, 60f64.to_radians().cos());
        let lit = shade_sample(rgb, -n, DVec3::ZERO, DVec3::Z, &s);
        let want = rgb * 0.1 + rgb * 0.5 + DVec3::splat(0.5 * 0.5f64.powi(16));
        assert!(lit.abs_diff_eq(want, 1e-12), "{lit} against {want}");
    }
}
