//! The `--volume` flags that edit the scene's volumes: a volume file added to it (or rendered
//! alone), and overrides of every volume's look (its transfer function, density, lighting),
//! which are content, as the file's own look is. How volumes are marched is a quality option
//! (blinn::settings::VolumeSettings).

use blinn::flags::{finite, non_negative, on_off, Parser};
use blinn::scene::volume_files;
use blinn::scene::volume_look::{read_transfer, SceneVolume, VolumeLook, VolumeShading};
use blinn::scene::Scene;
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
    /// Opacity per sample = transfer alpha * density.
    #[arg(long = "volume-density", value_name = "D", allow_negative_numbers = true, value_parser = non_negative(), help_heading = "Volumes")]
    pub density: Option<f32>,
    /// The colour of each sample is scaled by this.
    #[arg(long = "volume-brightness", value_name = "B", allow_negative_numbers = true, value_parser = finite::<false>(), help_heading = "Volumes")]
    pub brightness: Option<f32>,
    /// The transfer function is read at (value - offset) * scale.
    #[arg(long = "volume-transfer-offset", value_name = "O", allow_negative_numbers = true, value_parser = finite::<false>(), help_heading = "Volumes")]
    pub offset: Option<f32>,
    /// See --volume-transfer-offset.
    #[arg(long = "volume-transfer-scale", value_name = "S", allow_negative_numbers = true, value_parser = finite::<false>(), help_heading = "Volumes")]
    pub scale: Option<f32>,
    /// The transfer function: a JSON list of [x, r, g, b, a] points, x over the normalised
    /// voxel value (u8 / 255, or the type's range), linear between points.
    #[arg(long = "volume-transfer", value_name = "FILE.json", value_parser = Parser::new(|path, _| read_transfer(Path::new(path)).map_err(|e| e.to_string())), help_heading = "Volumes")]
    pub transfer: Option<Vec<(f32, Vec4)>>,
    /// Light the samples with Blinn-Phong, the value's gradient as the normal, by the scene's
    /// lights and ambient (unshadowed) [default: as the volume says; builtin and --volume
    /// volumes: off].
    #[arg(id = "volume_shading", long = "volume-shading", value_name = "on|off", value_parser = on_off(), help_heading = "Volumes")]
    pub shading: Option<bool>,
    /// The shaded samples' grey specular coefficient ks [default: 0.25].
    #[arg(long = "volume-specular", value_name = "KS", allow_negative_numbers = true, value_parser = non_negative(), help_heading = "Volumes")]
    pub specular: Option<f32>,
    /// The shaded samples' Blinn-Phong exponent p [default: 32].
    #[arg(long = "volume-shininess", value_name = "P", allow_negative_numbers = true, value_parser = non_negative(), help_heading = "Volumes")]
    pub shininess: Option<f32>,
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

impl VolumeArgs {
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

    /// Every volume's look with the flags' overrides.
    pub fn override_looks(&self, scene: &mut Scene) {
        for look in scene.volumes.iter_mut().map(|v| &mut v.look) {
            if let Some(transfer) = &self.transfer {
                look.transfer = transfer.clone();
            }
            look.density = self.density.unwrap_or(look.density);
            look.brightness = self.brightness.unwrap_or(look.brightness);
            look.offset = self.offset.unwrap_or(look.offset);
            look.scale = self.scale.unwrap_or(look.scale);
            if self.shading.unwrap_or(look.shading.is_some()) {
                let base = look.shading.unwrap_or_default();
                look.shading = Some(VolumeShading {
                    specular: self.specular.unwrap_or(base.specular),
                    shininess: self.shininess.unwrap_or(base.shininess),
                });
            } else {
                look.shading = None;
            }
        }
    }
}
