//! `--solid baked N`: which materials' solid textures are baked into volumes, once, and the
//! volumes' images.

use super::features::ForwardVariant;
use super::resources::{Access, Format, ImageSpec, Levels, Resource, ResourceTable, Shape, Use};
use super::{PassKind, PlannedPass, PlannedPipeline};
use crate::scene::Scene;
use crate::settings::{Settings, SolidMode};

impl Resource {
    /// One N^3 volume per baked solid material.
    pub const SOLID_VOLUMES: Resource = Resource::named("baked solid textures");
}

#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct SolidPlan {
    /// The materials whose solid textures are baked, in volume order (none: computed).
    pub materials: Vec<usize>,
    /// N, the volumes' side.
    pub size: u32,
}

/// Baked solid textures: under `--solid baked N`, the materials whose pipelines show one.
pub fn plan(settings: &Settings, variants: &[ForwardVariant]) -> SolidPlan {
    match settings.solid {
        SolidMode::Baked(size) => {
            let mut materials: Vec<usize> =
                variants.iter().filter(|v| v.features.solid).flat_map(|v| v.materials.iter().copied()).collect();
            materials.sort_unstable();
            SolidPlan { materials, size }
        }
        SolidMode::Computed => SolidPlan::default(),
    }
}

/// The bake, once, where some material is baked; its volumes go into `images`.
pub fn bake_pass(scene: &Scene, plan: &SolidPlan, images: &mut ResourceTable) -> Option<PlannedPass> {
    if plan.materials.is_empty() {
        return None;
    }
    let n = plan.size;
    let names: Vec<&str> = plan.materials.iter().map(|&m| scene.materials[m].name.as_str()).collect();
    let volume = |m: usize| {
        let name = format!("{} baked solid ({n}^3)", scene.materials[m].name);
        ImageSpec::new(name, Format::Rgba16F, (n, n), Shape::Volume { depth: n })
    };
    images.declare(Resource::SOLID_VOLUMES, plan.materials.iter().map(|&m| volume(m)).collect());
    let reason =
        format!("--solid baked {n}: bakes the solid textures of {} into {n}^3 volumes, once", names.join(", "));
    let uses = vec![Use::levels(Resource::SOLID_VOLUMES, Access::StorageWrite, Levels::BASE)];
    let pipeline = PlannedPipeline::new("solid bake", vec![("size", format!("{n}^3 RGBA16F"))]);
    Some(
        PlannedPass::new(PassKind::SolidBake, reason, uses)
            .unread("nothing samples the baked volumes")
            .pipelines(vec![pipeline]),
    )
}
