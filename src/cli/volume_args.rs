//! The `--volume*` flags: a volume file added to the scene (or rendered alone), and the volume
//! pass's march and look.

use blinn::scene::volume_files;
use blinn::scene::volume_look::{SceneVolume, VolumeLook, MAX_TRANSFER_POINTS};
use blinn::scene::Scene;
use blinn::settings::{VolumeCompositing, VolumeSampling, VolumeSettings, VolumeStep};
use clap::Args;
use glam::{DMat4, DVec3, Vec4};
use std::path::{Path, PathBuf};

#[derive(Args, Clone)]
pub struct VolumeArgs {
    /// A volume to ray-march: a raw file's .json sidecar, a .nrrd/.nhdr, or a vtk.js .vti
    /// folder. Without a SCENE it is rendered alone.
    #[arg(long, value_name = "FILE")]
    pub volume: Option<PathBuf>,
    /// The world box the volume fills, X0,Y0,Z0,X1,Y1,Z1 [default: the file's origin, spacing
    /// and direction].
    #[arg(long, value_name = "BOX", value_parser = parse_box)]
    pub volume_box: Option<[f64; 6]>,
    /// The transfer function: a JSON list of [x, r, g, b, a] points, x over the normalised
    /// voxel value (u8 / 255, or the type's range), linear between points.
    #[arg(long, value_name = "FILE.json")]
    pub volume_transfer: Option<PathBuf>,
    /// Opacity per sample = transfer alpha * density.
    #[arg(long, value_name = "D", allow_negative_numbers = true)]
    pub volume_density: Option<f32>,
    #[arg(long, value_name = "B", allow_negative_numbers = true)]
    pub volume_brightness: Option<f32>,
    /// The transfer function is read at (value - offset) * scale.
    #[arg(long, value_name = "O", allow_negative_numbers = true)]
    pub volume_transfer_offset: Option<f32>,
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub volume_transfer_scale: Option<f32>,
    /// The step between samples: N voxels, or N world units with the suffix "world"
    /// (0.01world).
    #[arg(long, value_name = "N[world]", default_value = "0.5", value_parser = parse_step)]
    pub volume_step: VolumeStep,
    #[arg(long, value_name = "N", default_value_t = 4096, value_parser = clap::value_parser!(u32).range(1..=1_000_000))]
    pub volume_max_steps: u32,
    /// Front to back: stop once the accumulated alpha passes this.
    #[arg(long, value_name = "A", default_value_t = 0.95)]
    pub volume_cutoff: f32,
    #[arg(long, value_parser = ["trilinear", "nearest"], default_value = "trilinear")]
    pub volume_sampling: String,
    #[arg(long, value_parser = ["front-to-back", "back-to-front"], default_value = "front-to-back")]
    pub volume_compositing: String,
    /// Opacity correction for the step (to one voxel): on, or off to reproduce renderers
    /// without it.
    #[arg(long, value_parser = ["on", "off"], default_value = "on")]
    pub volume_correction: String,
    /// Start each pixel's ray a hashed fraction of a step in (against banding).
    #[arg(long, value_parser = ["on", "off"], default_value = "off")]
    pub volume_jitter: String,
    /// Apply the transfer function after interpolating the voxels (default) or to each voxel
    /// before.
    #[arg(long, value_parser = ["after", "before"], default_value = "after")]
    pub volume_transfer_order: String,
    /// Empty-space skipping: rays step over blocks of 8^3 voxels the transfer function makes
    /// fully transparent (the image is the same either way).
    #[arg(long, value_parser = ["on", "off"], default_value = "on")]
    pub volume_skipping: String,
    /// Light the samples with Blinn-Phong, the value's gradient as the normal, by the scene's
    /// lights and ambient (unshadowed) [default: as the volume says; builtin and --volume
    /// volumes: off].
    #[arg(long, value_parser = ["on", "off"])]
    pub volume_shading: Option<String>,
    /// The shaded samples' grey specular coefficient ks [default: 0.25].
    #[arg(long, value_name = "KS", allow_negative_numbers = true)]
    pub volume_specular: Option<f32>,
    /// The shaded samples' Blinn-Phong exponent p [default: 32].
    #[arg(long, value_name = "P", allow_negative_numbers = true)]
    pub volume_shininess: Option<f32>,
}

fn parse_box(s: &str) -> Result<[f64; 6], String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|p| p.trim().parse::<f64>().map_err(|_| format!("'{p}' is not a number")))
        .collect::<Result<_, _>>()?;
    let b: [f64; 6] = v.try_into().map_err(|_| "six numbers: X0,Y0,Z0,X1,Y1,Z1".to_string())?;
    if !b.iter().all(|x| x.is_finite()) || (0..3).any(|k| b[k + 3] <= b[k]) {
        return Err("a finite box with X1 > X0, Y1 > Y0, Z1 > Z0".into());
    }
    Ok(b)
}

fn parse_step(s: &str) -> Result<VolumeStep, String> {
    let (number, world) = match s.strip_suffix("world") {
        Some(n) => (n, true),
        None => (s.strip_suffix("vox").unwrap_or(s), false),
    };
    let n: f32 = number.trim().parse().map_err(|_| format!("'{s}' is not N or Nworld"))?;
    if !(n.is_finite() && n > 0.0) {
        return Err(format!("'{s}': the step must be positive"));
    }
    Ok(if world { VolumeStep::World(n) } else { VolumeStep::Voxels(n) })
}

/// A transfer function file: [[x, r, g, b, a], ...], x increasing.
pub fn read_transfer(path: &Path) -> blinn::Result<Vec<(f32, Vec4)>> {
    let bad = |reason: String| blinn::Error::bad_input(path, reason);
    let text = std::fs::read(path).map_err(|e| bad(format!("cannot read it: {e}")))?;
    let json: serde_json::Value = serde_json::from_slice(&text).map_err(|e| bad(format!("not JSON: {e}")))?;
    let list = json.as_array().ok_or_else(|| bad("must be a list of [x, r, g, b, a] points".into()))?;
    if list.is_empty() || list.len() > MAX_TRANSFER_POINTS {
        return Err(bad(format!("has {} points; 1 to {MAX_TRANSFER_POINTS} are allowed", list.len())));
    }
    let mut points = Vec::new();
    for (i, p) in list.iter().enumerate() {
        let v: Option<Vec<f32>> = p
            .as_array()
            .filter(|a| a.len() == 5)
            .and_then(|a| a.iter().map(|x| x.as_f64().map(|x| x as f32)).collect());
        let v = v
            .filter(|v| v.iter().all(|x| x.is_finite()))
            .ok_or_else(|| bad(format!("point {i}: {p} is not [x, r, g, b, a]")))?;
        if points.last().is_some_and(|(x, _): &(f32, Vec4)| v[0] < *x) {
            return Err(bad(format!("point {i}: x = {} comes before the point above it", v[0])));
        }
        points.push((v[0], Vec4::new(v[1], v[2], v[3], v[4])));
    }
    Ok(points)
}

impl VolumeArgs {
    pub fn settings(&self) -> blinn::Result<VolumeSettings> {
        if !(0.0..=1.0).contains(&self.volume_cutoff) {
            return Err(blinn::Error::Usage(format!("--volume-cutoff {} must be between 0 and 1", self.volume_cutoff)));
        }
        for (name, v) in [
            ("--volume-density", self.volume_density),
            ("--volume-brightness", self.volume_brightness),
            ("--volume-transfer-offset", self.volume_transfer_offset),
            ("--volume-transfer-scale", self.volume_transfer_scale),
            ("--volume-specular", self.volume_specular),
            ("--volume-shininess", self.volume_shininess),
        ] {
            if v.is_some_and(|v| !v.is_finite()) {
                return Err(blinn::Error::Usage(format!("{name} must be a finite number")));
            }
        }
        for (name, v) in [
            ("--volume-density", self.volume_density),
            ("--volume-specular", self.volume_specular),
            ("--volume-shininess", self.volume_shininess),
        ] {
            if v.is_some_and(|v| v < 0.0) {
                return Err(blinn::Error::Usage(format!("{name} must be 0 or more")));
            }
        }
        Ok(VolumeSettings {
            step: self.volume_step,
            max_steps: self.volume_max_steps,
            cutoff: self.volume_cutoff,
            sampling: if self.volume_sampling == "nearest" {
                VolumeSampling::Nearest
            } else {
                VolumeSampling::Trilinear
            },
            compositing: if self.volume_compositing == "back-to-front" {
                VolumeCompositing::BackToFront
            } else {
                VolumeCompositing::FrontToBack
            },
            correction: (self.volume_correction == "on").then_some(VolumeStep::Voxels(1.0)),
            jitter: self.volume_jitter == "on",
            transfer_before_interpolation: self.volume_transfer_order == "before",
            skipping: self.volume_skipping == "on",
            density: self.volume_density,
            brightness: self.volume_brightness,
            offset: self.volume_transfer_offset,
            scale: self.volume_transfer_scale,
            transfer: self.volume_transfer.as_deref().map(read_transfer).transpose()?,
            shading: self.volume_shading.as_deref().map(|s| s == "on"),
            specular: self.volume_specular,
            shininess: self.volume_shininess,
        })
    }

    /// Adds --volume's file to `scene`.
    pub fn add_to(&self, scene: &mut Scene) -> blinn::Result<()> {
        let Some(path) = &self.volume else { return Ok(()) };
        let file = volume_files::load(path)?;
        let box_matrix = match self.volume_box {
            Some(b) => {
                let (lo, hi) = (DVec3::new(b[0], b[1], b[2]), DVec3::new(b[3], b[4], b[5]));
                DMat4::from_translation(lo) * DMat4::from_scale(hi - lo)
            }
            None => file.box_matrix(),
        };
        let name = file.data.name.clone();
        scene.volumes.push(SceneVolume { name, data: file.data, box_matrix, look: VolumeLook::default() });
        Ok(())
    }
}
