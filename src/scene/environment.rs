//! Environment maps: the radiance E(d) arriving from every direction d, as an
//! equirectangular (lat-long) image or as six cube faces, in linear RGB.
//!
//! The lat-long convention, used everywhere in blinn: +Y is up, and a unit direction d maps
//! to u = 0.5 + atan2(d.x, -d.z) / (2 pi), v = acos(d.y) / pi, so the image's centre is the
//! view down -Z and its top row is +Y. Six faces follow Vulkan's cube-map face order (+X,
//! -X, +Y, -Y, +Z, -Z) and orientation (shadow::views::CUBE_FACES).

use crate::error::{Error, Result};
use std::f64::consts::PI;

/// The largest value an RGBA16F texel holds; brighter texels are clamped to it.
pub const MAX_RADIANCE: f32 = 65504.0;

#[derive(Clone, Debug, PartialEq)]
pub enum EnvSource {
    /// width = 2 x height; row-major from the top (+Y) row.
    LatLong { width: u32, height: u32, texels: Vec<[f32; 3]> },
    /// Six square faces of `size`, each row-major from its top-left, in Vulkan's order.
    Faces { size: u32, faces: Vec<Vec<[f32; 3]>> },
}

#[derive(Clone, Debug, PartialEq)]
pub struct Environment {
    pub name: String,
    pub source: EnvSource,
    /// The levels below the base that the file carries (a KTX2's), each laid out as the
    /// source is (one lat-long image, or six faces one after the other), used as they are.
    /// Empty where blinn builds the chain.
    pub own_mips: Vec<Vec<[f32; 3]>>,
    /// The file's own 8-bit texels, where a cube's file stores them so (an 8-bit KTX2): the
    /// GPU samples these as they are, and the f32 texels above, decoded from them, serve the
    /// CPU side.
    pub rgba8: Option<Rgba8Levels>,
    /// Why blinn added it to a scene that had none (scene::neutral_environment); None for the
    /// scene's own or `--env`'s.
    pub added_because: Option<String>,
}

/// Every level of an 8-bit environment as stored, RGBA with alpha 255, level after level
/// and face after face within each. Uploaded as R8G8B8A8 (SRGB or UNORM), it takes half the
/// bytes of the RGBA16F it would become, and no conversion: for builtin:wgpu-skybox that was
/// 10-15 ms of its 130-150 ms one-frame render (`blinn render builtin:wgpu-skybox
/// --timings`, "renderer: the rest"), most of it the first touch of the 4 MiB of halves,
/// their staging buffer and the image.
#[derive(Clone, Debug, PartialEq)]
pub struct Rgba8Levels {
    /// The codes are sRGB (R8G8B8A8_SRGB); else linear (R8G8B8A8_UNORM).
    pub srgb: bool,
    pub bytes: Vec<u8>,
}

/// How many texels loading had to repair.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Repairs {
    pub nan: usize,
    pub infinite: usize,
    pub negative: usize,
    pub clamped: usize,
}

impl Repairs {
    pub fn total(&self) -> usize {
        self.nan + self.infinite + self.negative + self.clamped
    }

    /// One warning for all of them, or None.
    pub fn warning(&self, name: &str) -> Option<String> {
        (self.total() > 0).then(|| {
            format!(
                "{name}: {} NaN, {} infinite and {} negative texel channels set to 0, {} above {MAX_RADIANCE} clamped",
                self.nan, self.infinite, self.negative, self.clamped
            )
        })
    }
}

/// Makes every channel finite, non-negative and at most MAX_RADIANCE, counting what changed.
/// +Inf counts as infinite and becomes 0 like -Inf: an infinite texel is broken data, not a
/// very bright one.
pub fn sanitise(texels: &mut [[f32; 3]], repairs: &mut Repairs) {
    for c in texels.iter_mut().flat_map(|t| t.iter_mut()) {
        if c.is_nan() {
            repairs.nan += 1;
            *c = 0.0;
        } else if c.is_infinite() {
            repairs.infinite += 1;
            *c = 0.0;
        } else if *c < 0.0 {
            repairs.negative += 1;
            *c = 0.0;
        } else if *c > MAX_RADIANCE {
            repairs.clamped += 1;
            *c = MAX_RADIANCE;
        }
    }
}

impl Environment {
    /// A lat-long environment from its texels, checked and sanitised.
    pub fn lat_long(name: &str, width: u32, height: u32, mut texels: Vec<[f32; 3]>) -> Result<(Environment, Repairs)> {
        if width != 2 * height || height == 0 {
            return Err(Error::bad_input(
                name,
                format!(
                    "an equirectangular environment must be 2:1 (width = 2 x height); this one is {width}x{height}"
                ),
            ));
        }
        if texels.len() != (width as usize) * (height as usize) {
            return Err(Error::bad_input(name, format!("{width}x{height} does not match its {} texels", texels.len())));
        }
        let mut repairs = Repairs::default();
        sanitise(&mut texels, &mut repairs);
        Ok((
            Environment {
                name: name.into(),
                source: EnvSource::LatLong { width, height, texels },
                own_mips: Vec::new(),
                rgba8: None,
                added_because: None,
            },
            repairs,
        ))
    }

    /// Six square faces in Vulkan's order, checked and sanitised.
    pub fn faces(name: &str, size: u32, mut faces: Vec<Vec<[f32; 3]>>) -> Result<(Environment, Repairs)> {
        let texels = (size as usize) * (size as usize);
        if faces.len() != 6 || size == 0 || faces.iter().any(|f| f.len() != texels) {
            return Err(Error::bad_input(name, "a cube-map environment needs six square faces of one size"));
        }
        let mut repairs = Repairs::default();
        for f in &mut faces {
            sanitise(f, &mut repairs);
        }
        let source = EnvSource::Faces { size, faces };
        Ok((Environment { name: name.into(), source, own_mips: Vec::new(), rgba8: None, added_because: None }, repairs))
    }

    /// How many mip levels the file carries, the base included.
    pub fn own_levels(&self) -> u32 {
        1 + self.own_mips.len() as u32
    }

    /// The cube face size the source suggests: a lat-long image's width / 4 (its texels per
    /// 90 degrees at the equator), or the faces' own size.
    pub fn natural_face_size(&self) -> u32 {
        match &self.source {
            EnvSource::LatLong { width, .. } => (width / 4).max(1),
            EnvSource::Faces { size, .. } => *size,
        }
    }
}

/// The face file names of a six-face folder, in Vulkan's order.
pub const FACE_NAMES: [&str; 6] = ["posx", "negx", "posy", "negy", "posz", "negz"];

/// The lat-long coordinates of unit direction d (see the module's convention). At the poles,
/// where atan2(0, 0) depends on the zeros' signs, u is 0.5 by definition (every u is the
/// same point there).
pub fn lat_long_uv(d: [f64; 3]) -> (f64, f64) {
    let u = if d[0] == 0.0 && d[2] == 0.0 { 0.5 } else { 0.5 + d[0].atan2(-d[2]) / (2.0 * PI) };
    let v = d[1].clamp(-1.0, 1.0).acos() / PI;
    (u, v)
}

/// The unit direction at lat-long coordinates (u, v): the inverse of lat_long_uv.
pub fn lat_long_direction(u: f64, v: f64) -> [f64; 3] {
    let phi = (u - 0.5) * 2.0 * PI;
    let theta = v * PI;
    [theta.sin() * phi.sin(), theta.cos(), -theta.sin() * phi.cos()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_convention_puts_minus_z_at_the_centre_and_plus_y_on_top() {
        assert_eq!(lat_long_uv([0.0, 0.0, -1.0]), (0.5, 0.5));
        let (u, v) = lat_long_uv([1.0, 0.0, 0.0]);
        assert!((u - 0.75).abs() < 1e-12 && (v - 0.5).abs() < 1e-12);
        assert_eq!(lat_long_uv([0.0, 1.0, 0.0]).1, 0.0);
        assert_eq!(lat_long_uv([0.0, -1.0, 0.0]), (0.5, 1.0));
        for &(u, v) in &[(0.1, 0.2), (0.5, 0.5), (0.9, 0.7), (0.25, 0.999)] {
            let (u2, v2) = lat_long_uv(lat_long_direction(u, v));
            assert!((u - u2).abs() < 1e-12 && (v - v2).abs() < 1e-12, "{u} {v}: {u2} {v2}");
        }
    }

    #[test]
    fn broken_texels_are_repaired_and_counted() {
        let texels = [[f32::NAN, 1.0, -2.0], [f32::INFINITY, f32::NEG_INFINITY, 1e9]];
        let (env, repairs) = Environment::lat_long("t", 2, 1, texels.to_vec()).unwrap();
        assert_eq!(repairs, Repairs { nan: 1, infinite: 2, negative: 1, clamped: 1 });
        let EnvSource::LatLong { texels, .. } = env.source else { panic!() };
        assert_eq!(texels, vec![[0.0, 1.0, 0.0], [0.0, 0.0, MAX_RADIANCE]]);
        assert!(repairs.warning("t").unwrap().contains("1 NaN, 2 infinite and 1 negative"));
        assert!(Repairs::default().warning("t").is_none());
    }

    #[test]
    fn only_two_to_one_lat_long_images_and_six_equal_faces_are_accepted() {
        let err = Environment::lat_long("wide.hdr", 300, 100, vec![[0.0; 3]; 30000]).unwrap_err();
        assert!(err.to_string().contains("must be 2:1"), "{err}");
        assert!(Environment::lat_long("x", 2, 1, vec![[0.0; 3]; 3]).is_err());
        assert!(Environment::faces("x", 1, vec![vec![[0.0; 3]]; 5]).is_err());
        let (one, _) = Environment::faces("x", 1, vec![vec![[1.0; 3]]; 6]).unwrap();
        assert_eq!(one.natural_face_size(), 1);
    }
}
