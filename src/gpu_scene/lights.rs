//! The order of the lights in the uniform buffer: by kind, points first, then directional
//! lights, then spots (LIGHT_* codes ascending), each kind in the scene's order. In a scene of
//! mixed kinds the forward fragment shader loops over each kind's slots separately with the
//! kind as a constant (scene.glsl's add_lights_of_kind), so that on llvmpipe, which runs the
//! code of branches no pixel takes, a light runs only its own kind's lighting and shadow
//! lookup.

use super::layout::GpuLight;
use crate::shader_interface::{LIGHT_DIRECTIONAL, LIGHT_POINT, LIGHT_SPOT};

/// The lights' slots: `order[slot]` is the scene's light index, and the counts of the first
/// two kinds bound the shader's loops (the spots are the rest).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LightSlots {
    pub order: Vec<usize>,
    pub point: u32,
    pub directional: u32,
}

impl LightSlots {
    /// The slots of `lights` (in scene order).
    pub fn of(lights: &[GpuLight]) -> LightSlots {
        let mut order: Vec<usize> = (0..lights.len()).collect();
        // Stable: lights of one kind keep the scene's order.
        order.sort_by_key(|&i| lights[i].kind[0]);
        let count = |kind: u32| lights.iter().filter(|l| l.kind[0] == kind).count() as u32;
        const { assert!(LIGHT_POINT < LIGHT_DIRECTIONAL && LIGHT_DIRECTIONAL < LIGHT_SPOT) };
        LightSlots { order, point: count(LIGHT_POINT), directional: count(LIGHT_DIRECTIONAL) }
    }

    /// The slot of scene light `index`, or `index` itself when there is no such light (what
    /// the shader then treats as none).
    pub fn slot_of(&self, index: usize) -> usize {
        self.order.iter().position(|&i| i == index).unwrap_or(index)
    }

    /// The lights in slot order.
    pub fn arrange(&self, lights: &[GpuLight]) -> Vec<GpuLight> {
        self.order.iter().map(|&i| lights[i]).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn light(kind: u32, tag: f32) -> GpuLight {
        let mut l: GpuLight = bytemuck::Zeroable::zeroed();
        l.kind[0] = kind;
        l.radiance[0] = tag;
        l
    }

    #[test]
    fn slots_group_the_kinds_in_the_shaders_order_and_keep_the_scenes_order_within_one() {
        let lights = [
            light(LIGHT_SPOT, 0.0),
            light(LIGHT_DIRECTIONAL, 1.0),
            light(LIGHT_POINT, 2.0),
            light(LIGHT_SPOT, 3.0),
            light(LIGHT_POINT, 4.0),
        ];
        let slots = LightSlots::of(&lights);
        assert_eq!(slots.order, vec![2, 4, 1, 0, 3]);
        assert_eq!((slots.point, slots.directional), (2, 1));
        let arranged = slots.arrange(&lights);
        let kinds: Vec<u32> = arranged.iter().map(|l| l.kind[0]).collect();
        assert_eq!(kinds, vec![LIGHT_POINT, LIGHT_POINT, LIGHT_DIRECTIONAL, LIGHT_SPOT, LIGHT_SPOT]);
        // The shader's ranges: [0, point) points, then directional, then spots.
        let (p, d) = (slots.point as usize, slots.directional as usize);
        assert!(arranged[..p].iter().all(|l| l.kind[0] == LIGHT_POINT));
        assert!(arranged[p..p + d].iter().all(|l| l.kind[0] == LIGHT_DIRECTIONAL));
        assert!(arranged[p + d..].iter().all(|l| l.kind[0] == LIGHT_SPOT));
        assert_eq!(slots.slot_of(0), 3);
        assert_eq!(slots.slot_of(1), 2);
        assert_eq!(slots.slot_of(7), 7);
    }
}
