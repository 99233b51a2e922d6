//! Which instances are drawn together: a run of consecutive instances of one mesh and one
//! opaque (or masked) material, all facing the same way, is one instanced draw. That is what
//! a glTF node's EXT_mesh_gpu_instancing instances become, and any other run of copies.
//! Blended instances stay one draw each: each is sorted back to front by its own depth.

use super::{AlphaMode, Scene};
use std::ops::Range;

/// The scene's instances, in order, cut into the runs drawn by one instanced draw each.
pub fn draw_batches(scene: &Scene) -> Vec<Range<usize>> {
    let mut batches: Vec<Range<usize>> = Vec::new();
    for (i, inst) in scene.instances.iter().enumerate() {
        let joins = |batch: &Range<usize>| {
            let first = &scene.instances[batch.start];
            let blended = scene.materials[inst.material].alpha_mode == AlphaMode::Blend;
            // A negative determinant turns the front faces clockwise: another pipeline state.
            let mirrored = |t: glam::Mat4| t.determinant() < 0.0;
            !blended
                && first.mesh == inst.mesh
                && first.material == inst.material
                && mirrored(first.transform) == mirrored(inst.transform)
        };
        match batches.last_mut() {
            Some(batch) if joins(batch) => batch.end = i + 1,
            _ => batches.push(i..i + 1),
        }
    }
    batches
}

/// What the draws of a frame amount to, for `blinn plan`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DrawCount {
    pub instances: usize,
    pub draws: usize,
    /// Draws of more than one instance.
    pub instanced: usize,
}

impl DrawCount {
    pub fn of(scene: &Scene) -> DrawCount {
        let batches = draw_batches(scene);
        DrawCount {
            instances: scene.instances.len(),
            draws: batches.len(),
            instanced: batches.iter().filter(|b| b.len() > 1).count(),
        }
    }
}

impl std::fmt::Display for DrawCount {
    /// "25 mesh instance(s) in 1 draw(s), 1 instanced".
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} mesh instance(s) in {} draw(s)", self.instances, self.draws)?;
        if self.instanced > 0 {
            write!(f, ", {} instanced", self.instanced)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{Material, Mesh, MeshInstance};
    use glam::{Mat4, Vec3};

    #[test]
    fn runs_of_copies_are_one_draw_and_the_rest_stay_apart() {
        let blended = Material { alpha_mode: AlphaMode::Blend, ..Material::default() };
        let at = |x: f32| Mat4::from_translation(Vec3::new(x, 0.0, 0.0));
        let mirror = Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0));
        let instance = |mesh, material, transform| MeshInstance { mesh, material, transform };
        let scene = Scene {
            meshes: vec![Mesh::default(), Mesh::default()],
            materials: vec![Material::default(), blended],
            instances: vec![
                instance(0, 0, at(0.0)),
                instance(0, 0, at(1.0)),
                instance(0, 0, at(2.0)),
                // Mirrored: its own draw.
                instance(0, 0, mirror),
                instance(1, 0, at(0.0)),
                instance(1, 0, at(1.0)),
                // Blended copies: one draw each.
                instance(1, 1, at(0.0)),
                instance(1, 1, at(1.0)),
                // The first mesh again, after others: a new batch.
                instance(0, 0, at(3.0)),
            ],
            ..Scene::default()
        };
        assert_eq!(draw_batches(&scene), [0..3, 3..4, 4..6, 6..7, 7..8, 8..9]);
        let count = DrawCount::of(&scene);
        assert_eq!(count, DrawCount { instances: 9, draws: 6, instanced: 2 });
        assert_eq!(count.to_string(), "9 mesh instance(s) in 6 draw(s), 2 instanced");
    }
}
