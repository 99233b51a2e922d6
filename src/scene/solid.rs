//! Solid (procedural) textures: a pattern defined everywhere in space by Perlin's improved
//! noise, evaluated at the surface point in the object's own coordinates times `scale`, so
//! the object looks carved out of the material and the pattern moves with it. Each pattern
//! gives a value t in 0..1, which picks the colour on a ramp (kd), and optionally scales ks
//! and bumps the normal as a height `bump` t (world units) through its analytic gradient.
//! With q = object position x scale, and fbm/turbulence over `octaves` octaves of the
//! given lacunarity and gain (reference::noise):
//!
//! - `fbm`:     t = 0.5 + 0.5 fbm(q), clamped to 0..1;
//! - `marble`:  t = 0.5 + 0.5 sin(frequency q.x + amplitude turbulence(q));
//! - `wood`:    g = frequency |q.xz| + amplitude fbm(q), t = g - floor(g) (rings about y);
//! - `granite`: t = 2 turbulence(q), clamped to 0..1.
//!
//! The f64 evaluation is reference::solid; the GLSL one shaders/include/solid.glsl. No Vulkan
//! in this file.

use glam::Vec3;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SolidPattern {
    Fbm,
    Marble,
    Wood,
    Granite,
}

impl SolidPattern {
    pub const ALL: [SolidPattern; 4] =
        [SolidPattern::Fbm, SolidPattern::Marble, SolidPattern::Wood, SolidPattern::Granite];

    pub fn name(self) -> &'static str {
        match self {
            SolidPattern::Fbm => "fbm",
            SolidPattern::Marble => "marble",
            SolidPattern::Wood => "wood",
            SolidPattern::Granite => "granite",
        }
    }

    /// The pattern's defaults: (frequency, amplitude, colour ramp).
    fn defaults(self) -> (f32, f32, Vec<Vec3>) {
        match self {
            SolidPattern::Fbm => (1.0, 1.0, vec![Vec3::ZERO, Vec3::ONE]),
            SolidPattern::Marble => {
                (4.0, 4.0, vec![Vec3::new(0.9, 0.9, 0.88), Vec3::new(0.55, 0.56, 0.62), Vec3::new(0.18, 0.18, 0.24)])
            }
            SolidPattern::Wood => (6.0, 0.6, vec![Vec3::new(0.62, 0.4, 0.2), Vec3::new(0.33, 0.18, 0.07)]),
            SolidPattern::Granite => {
                (1.0, 1.0, vec![Vec3::new(0.75, 0.72, 0.7), Vec3::new(0.42, 0.4, 0.4), Vec3::new(0.1, 0.1, 0.11)])
            }
        }
    }
}

/// The most colours a ramp holds.
pub const MAX_RAMP: usize = 4;
/// The most octaves a pattern sums (past 2^23 in float32 an octave adds 0 anyway).
pub const MAX_OCTAVES: u32 = 32;

/// `material.extras.blinn_phong.solid`.
#[derive(Clone, Debug, PartialEq)]
pub struct SolidTexture {
    pub pattern: SolidPattern,
    /// Pattern units per object-space unit.
    pub scale: f32,
    pub octaves: u32,
    pub lacunarity: f32,
    pub gain: f32,
    pub frequency: f32,
    pub amplitude: f32,
    /// Linear RGB, 1 to MAX_RAMP entries, equally spaced over t in 0..1.
    pub colors: Vec<Vec3>,
    /// ks is multiplied by t.
    pub specular_from_pattern: bool,
    /// The normal is bumped as by a height of `bump` t world units; 0 for none.
    pub bump: f32,
}

impl SolidTexture {
    /// The pattern with its defaults: scale 1, 4 octaves, lacunarity 2, gain 0.5, its own
    /// frequency, amplitude and ramp, ks constant, no bump.
    pub fn new(pattern: SolidPattern) -> SolidTexture {
        let (frequency, amplitude, colors) = pattern.defaults();
        SolidTexture {
            pattern,
            scale: 1.0,
            octaves: 4,
            lacunarity: 2.0,
            gain: 0.5,
            frequency,
            amplitude,
            colors,
            specular_from_pattern: false,
            bump: 0.0,
        }
    }

    /// The ramp's colour at t (clamped to 0..1): piecewise linear between equally spaced
    /// entries.
    pub fn ramp(&self, t: f64) -> glam::DVec3 {
        let n = self.colors.len();
        if n == 0 {
            return glam::DVec3::ONE;
        }
        if n == 1 {
            return self.colors[0].as_dvec3();
        }
        let x = t.clamp(0.0, 1.0) * (n - 1) as f64;
        let i = (x.floor() as usize).min(n - 2);
        let f = x - i as f64;
        self.colors[i].as_dvec3() * (1.0 - f) + self.colors[i + 1].as_dvec3() * f
    }
}
