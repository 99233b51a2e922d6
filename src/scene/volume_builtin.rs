//! builtin:volume: NVIDIA's Bucky (a 32^3 8-bit buckyball from the CUDA volumeRender sample)
//! in the box [-1, 1]^3, seen as that sample sees it: from (0, 0, 4) down -Z with the image
//! plane at distance 2 (a vertical field of view of 2 atan(1/2)), with its transfer function,
//! density and brightness. The voxels are compiled in, so no file is needed at run time.
//! A key light from the upper left and a little ambient light the volume only under
//! `--volume-shading on` (CUDA's sample has no lighting).

use super::volume::{VolumeData, VolumeFormat};
use super::volume_look::{SceneVolume, VolumeLook};
use super::{Camera, Light, LightKind, LightShadow, Scene};
use glam::{DMat4, DVec3, Vec3};

const BUCKY: &[u8] = include_bytes!("../../assets/volumes/bucky/Bucky_32x32x32_uint8.raw");

/// The vertical field of view of CUDA volumeRender's camera: 2 atan(1/2), in degrees.
pub fn cuda_fov_degrees() -> f32 {
    (2.0 * 0.5f64.atan()).to_degrees() as f32
}

pub fn bucky() -> VolumeData {
    VolumeData {
        name: "Bucky".into(),
        width: 32,
        height: 32,
        depth: 32,
        format: VolumeFormat::R8,
        texels: BUCKY.iter().map(|&b| f32::from(b) / 255.0).collect(),
    }
}

pub fn volume_scene() -> Scene {
    let box_matrix = DMat4::from_translation(DVec3::splat(-1.0)) * DMat4::from_scale(DVec3::splat(2.0));
    Scene {
        name: "builtin:volume".into(),
        volumes: vec![SceneVolume {
            name: "Bucky".into(),
            data: bucky(),
            box_matrix,
            look: VolumeLook::cuda_volume_render(),
        }],
        lights: vec![Light {
            name: "key".into(),
            kind: LightKind::Directional { direction: Vec3::new(0.5, -0.6, -0.62).normalize() },
            color: Vec3::ONE,
            intensity: 1.0,
            range: None,
            // Nothing in the scene casts a shadow.
            shadow: LightShadow { cast: false, size: None },
            attenuation: Default::default(),
        }],
        ambient: Vec3::splat(0.2),
        camera: Some(Camera {
            aspect_ratio: None,
            ..Camera::look_at(Vec3::new(0.0, 0.0, 4.0), Vec3::ZERO, cuda_fov_degrees(), 0.1)
        }),
        ..Scene::default()
    }
}
