//! The CPU-side scene model: meshes, Blinn-Phong materials, lights and a camera. It never
//! touches Vulkan, so it is built, validated and tested without a device.

pub mod ao_scene;
pub mod basis;
pub mod builtin;
pub mod bumps;
pub mod draw_batches;
pub mod environment;
pub mod environment_files;
pub mod environment_ktx2;
pub mod gltf;
pub mod marble;
pub mod material;
pub mod mips;
pub mod neutral_environment;
pub mod noise_table;
pub mod normals;
pub mod peers;
pub mod shapes;
pub mod solid;
pub mod srgb;
pub mod tangents;
pub mod texture;
pub mod volume;
pub mod volume_builtin;
pub mod volume_files;
pub mod volume_look;

pub use material::{AlphaMode, Material, MetalRough};
pub use texture::{ImageData, SamplerDesc, Texture, TextureRef};

use glam::{Mat4, Vec2, Vec3, Vec4};

/// Triangle mesh in object space; `indices` has three entries per triangle. The optional
/// attributes are either empty or as long as `positions`.
#[derive(Clone, Debug, Default)]
pub struct Mesh {
    pub name: String,
    pub positions: Vec<Vec3>,
    pub normals: Vec<Vec3>,
    /// xyz unit tangent, w = +1 or -1 the handedness of the bitangent (glTF TANGENT).
    pub tangents: Vec<Vec4>,
    /// TEXCOORD_0 and TEXCOORD_1.
    pub uv0: Vec<Vec2>,
    pub uv1: Vec<Vec2>,
    /// COLOR_0 as linear RGBA.
    pub colors: Vec<Vec4>,
    /// Baked ambient occlusion per vertex (glTF `_AO`, 0 closed to 1 open); it multiplies
    /// the occlusion map.
    pub ao: Vec<f32>,
    pub indices: Vec<u32>,
}

impl Mesh {
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LightKind {
    /// Falls off as I/r^2 from `position`.
    Point { position: Vec3 },
    /// No falloff; `direction` is the direction the light travels (glTF: the node's -Z).
    Directional { direction: Vec3 },
    /// A point light restricted to a cone around `direction` (the direction it shines):
    /// full intensity inside `inner_cone`, none outside `outer_cone` (half-angles, radians),
    /// a smooth falloff between.
    Spot { position: Vec3, direction: Vec3, inner_cone: f32, outer_cone: f32 },
}

#[derive(Clone, Debug, PartialEq)]
pub struct Light {
    pub name: String,
    pub kind: LightKind,
    /// Linear RGB colour; I = color * intensity.
    pub color: Vec3,
    pub intensity: f32,
    /// glTF `range`: beyond it the light adds nothing, with a smooth window before it.
    /// `None`: pure 1/r^2.
    pub range: Option<f32>,
    pub shadow: LightShadow,
    /// How the light weakens with distance and, for a spot, off its axis.
    pub attenuation: Attenuation,
}

/// A light's attenuation: glTF's (1/r^2, and a spot's cone) by default; either can be turned
/// off to match renderers that leave it out (wgpu's examples), through the light's
/// `extras.blinn.falloff = "none"` and `extras.blinn.cone = false`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Attenuation {
    /// I / r^2; false: I at every distance (the range window still applies).
    pub inverse_square: bool,
    /// A spot's cone; false: the spot lights every direction, and its cone only bounds its
    /// shadow map (outside it, points count as lit).
    pub cone: bool,
}

impl Default for Attenuation {
    fn default() -> Self {
        Attenuation { inverse_square: true, cone: true }
    }
}

/// How a light casts shadows (glTF: the light's `extras.cast_shadows` and `extras.light_size`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightShadow {
    /// False: the light has no shadow pass and no shadow map; it lights everything it reaches.
    pub cast: bool,
    /// The diameter of the light's emitting disk, in scene units, for PCSS's penumbrae;
    /// `None`: the renderer's default.
    pub size: Option<f32>,
}

impl Default for LightShadow {
    fn default() -> Self {
        LightShadow { cast: true, size: None }
    }
}

impl Light {
    pub fn radiance(&self) -> Vec3 {
        self.color * self.intensity
    }
}

/// A perspective camera, glTF style: right-handed, looking from `eye` toward `target`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    pub eye: Vec3,
    pub target: Vec3,
    pub up: Vec3,
    /// Vertical field of view in degrees.
    pub yfov_degrees: f32,
    pub znear: f32,
    /// `None` for an infinite far plane.
    pub zfar: Option<f32>,
    /// Orthographic half-extents (glTF xmag, ymag); `None` for a perspective camera.
    pub orthographic: Option<Vec2>,
    /// The camera's own aspect ratio, which only sets the default render size.
    pub aspect_ratio: Option<f32>,
}

impl Camera {
    /// A perspective camera with an infinite far plane.
    pub fn look_at(eye: Vec3, target: Vec3, yfov_degrees: f32, znear: f32) -> Camera {
        Camera { eye, target, up: Vec3::Y, yfov_degrees, znear, zfar: None, orthographic: None, aspect_ratio: None }
    }
}

/// One mesh drawn with one material and an object-to-world transform.
#[derive(Clone, Debug)]
pub struct MeshInstance {
    pub mesh: usize,
    pub material: usize,
    pub transform: Mat4,
}

/// The background of a scene that sets none, linear RGBA; alpha 0 marks pixels no geometry
/// covered.
pub const DEFAULT_BACKGROUND: [f32; 4] = [0.018, 0.022, 0.032, 0.0];

/// How far above the front a scene without a camera is seen from (Scene::camera_or_default).
pub const DEFAULT_VIEW_ELEVATION_DEGREES: f32 = 25.0;

#[derive(Clone, Debug, Default)]
pub struct Scene {
    pub name: String,
    pub meshes: Vec<Mesh>,
    pub materials: Vec<Material>,
    pub instances: Vec<MeshInstance>,
    pub lights: Vec<Light>,
    pub camera: Option<Camera>,
    /// Every camera the file defines (`--camera N`); `camera` is the one in use.
    pub cameras: Vec<Camera>,
    /// Ia, the ambient light.
    pub ambient: Vec3,
    /// The clear colour where no geometry or sky covers a pixel, linear RGB
    /// (`scenes[i].extras.blinn.background`); None: DEFAULT_BACKGROUND.
    pub background: Option<Vec3>,
    pub images: Vec<ImageData>,
    pub textures: Vec<Texture>,
    /// The surroundings (skybox, reflections); `None` for none.
    pub environment: Option<environment::Environment>,
    /// For a scene loaded from glTF, where each instance came from (one per instance, in
    /// order): `blinn bake-ao` writes its results back there. Empty for built-in scenes.
    pub sources: Vec<InstanceSource>,
    /// Volumes the volume pass ray-marches after the opaque geometry.
    pub volumes: Vec<volume_look::SceneVolume>,
}

/// The glTF node, mesh and primitive an instance was converted from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct InstanceSource {
    pub node: usize,
    pub mesh: usize,
    pub primitive: usize,
}

impl Scene {
    pub fn triangle_count(&self) -> usize {
        self.instances.iter().map(|i| self.meshes[i.mesh].triangle_count()).sum()
    }

    /// The scene's camera, or one that frames its bounding box from the front (+Z) and
    /// DEFAULT_VIEW_ELEVATION_DEGREES above, so that a plane lying at y = 0 is seen, not
    /// edge-on.
    pub fn camera_or_default(&self) -> Camera {
        self.camera.unwrap_or_else(|| {
            let (lo, hi) = self.bounds().unwrap_or((Vec3::splat(-1.0), Vec3::splat(1.0)));
            let center = (lo + hi) * 0.5;
            let radius = ((hi - lo).length() * 0.5).max(1e-3);
            let yfov = 45.0f32;
            let distance = radius / (yfov.to_radians() * 0.5).sin();
            let elevation = DEFAULT_VIEW_ELEVATION_DEGREES.to_radians();
            Camera::look_at(
                center + Vec3::new(0.0, elevation.sin(), elevation.cos()) * distance,
                center,
                yfov,
                (distance - radius).max(distance * 1e-3),
            )
        })
    }

    /// World-space bounding box of every instance, if there is any geometry; an instance
    /// whose material displaces counts grown by its reach (HeightMap::reach), whether or not
    /// --tessellation draws the displacement: a box too large only loosens the shadow maps'
    /// fit, one too small would cut their shadows.
    pub fn bounds(&self) -> Option<(Vec3, Vec3)> {
        let volumes = self.volumes.iter().map(|v| {
            let corners = (0..8).map(|c| {
                let t = glam::DVec3::new(f64::from(c & 1), f64::from((c >> 1) & 1), f64::from((c >> 2) & 1));
                v.box_matrix.transform_point3(t).as_vec3()
            });
            corners.fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), p| (lo.min(p), hi.max(p)))
        });
        self.instances
            .iter()
            .filter_map(|i| self.instance_bounds(i))
            .chain(volumes)
            .reduce(|(lo, hi), (l, h)| (lo.min(l), hi.max(h)))
    }

    /// One instance's world-space bounding box, grown by its material's displacement reach;
    /// None for a mesh without vertices.
    pub fn instance_bounds(&self, instance: &MeshInstance) -> Option<(Vec3, Vec3)> {
        let mut points = self.meshes[instance.mesh].positions.iter().map(|p| instance.transform.transform_point3(*p));
        let first = points.next()?;
        let (lo, hi) = points.fold((first, first), |(lo, hi), p| (lo.min(p), hi.max(p)));
        let reach = Vec3::splat(self.displacement_reach(instance));
        Some((lo - reach, hi + reach))
    }

    /// How far `instance`'s material may move its geometry (HeightMap::reach), 0 if it does not.
    pub fn displacement_reach(&self, instance: &MeshInstance) -> f32 {
        self.materials.get(instance.material).and_then(|m| m.height.as_ref()).map_or(0.0, |h| h.reach())
    }
}

#[cfg(test)]
mod tests {
    use super::material::{HeightDifference, HeightMap, HeightMode};
    use super::*;

    /// The bounds grow by the reach of a displacing material (|c|: h is in 0..1), in every
    /// direction, and not for bump mapping.
    #[test]
    fn a_displacing_material_grows_the_bounds_by_its_reach() {
        let height = |mode| HeightMap {
            texture: TextureRef::new(0, 0),
            scale: -0.25,
            mode,
            difference: HeightDifference::Forward,
        };
        let mut scene = Scene {
            meshes: vec![shapes::unit_cube("cube")],
            materials: vec![Material { height: Some(height(HeightMode::Bump)), ..Material::default() }],
            instances: vec![MeshInstance { mesh: 0, material: 0, transform: Mat4::IDENTITY }],
            ..Scene::default()
        };
        let (lo, hi) = scene.bounds().unwrap();
        scene.materials[0].height = Some(height(HeightMode::Both));
        let (glo, ghi) = scene.bounds().unwrap();
        assert_eq!((glo, ghi), (lo - 0.25, hi + 0.25));
        assert_eq!(Scene::default().bounds(), None);
    }
}
