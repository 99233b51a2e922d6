//! Culling by reachability: a pass runs only if something the frame shows (its outputs) reads
//! what the pass writes, directly or through later passes. Walking the passes backwards, a
//! pass is live when it writes a resource still needed; a live pass's reads become needed,
//! and a write that replaces the whole resource (a cleared target) ends the need for the
//! passes before it.

use super::resources::Resource;
use super::PlannedPass;
use std::collections::BTreeSet;

/// Per pass of `passes` (in the order they run): whether it is needed for `outputs`.
pub fn live(passes: &[&PlannedPass], outputs: &[Resource]) -> Vec<bool> {
    let mut needed: BTreeSet<Resource> = outputs.iter().copied().collect();
    let mut live = vec![false; passes.len()];
    for (i, pass) in passes.iter().enumerate().rev() {
        let feeds = pass.uses.iter().any(|u| u.access.writes() && needed.contains(&u.resource));
        if !(feeds || pass.side_effect) {
            continue;
        }
        live[i] = true;
        for u in &pass.uses {
            if u.access.writes() && !u.access.reads() && u.levels.is_all() {
                needed.remove(&u.resource);
            }
        }
        for u in pass.uses.iter().filter(|u| u.access.reads()) {
            needed.insert(u.resource);
        }
    }
    live
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::resources::{Access, Levels, Use};
    use crate::plan::PassKind;

    fn pass(kind: PassKind, uses: Vec<Use>) -> PlannedPass {
        PlannedPass::new(kind, "", uses)
    }

    #[test]
    fn passes_nothing_reads_are_culled_and_reads_reach_back() {
        let shadow = pass(
            PassKind::Shadow { light: 0, map: 0 },
            vec![Use::new(Resource::SHADOW_ATLAS, Access::DepthTarget { keep: false })],
        );
        let forward_lit = pass(
            PassKind::Forward,
            vec![
                Use::new(Resource::HDR_COLOUR, Access::ColourTarget { keep: false }),
                Use::new(Resource::SHADOW_ATLAS, Access::SampledGraphics),
            ],
        );
        assert_eq!(live(&[&shadow, &forward_lit], &[Resource::HDR_COLOUR]), [true, true]);
        let forward_unlit =
            pass(PassKind::Forward, vec![Use::new(Resource::HDR_COLOUR, Access::ColourTarget { keep: false })]);
        assert_eq!(live(&[&shadow, &forward_unlit], &[Resource::HDR_COLOUR]), [false, true]);
        // A debug view that shows the atlas keeps the shadow pass.
        assert_eq!(live(&[&shadow, &forward_unlit], &[Resource::HDR_COLOUR, Resource::SHADOW_ATLAS]), [true, true]);
    }

    #[test]
    fn a_cleared_target_ends_the_need_for_what_was_drawn_before() {
        let skybox = pass(PassKind::Skybox, vec![Use::new(Resource::HDR_COLOUR, Access::ColourTarget { keep: false })]);
        let over = pass(PassKind::Forward, vec![Use::new(Resource::HDR_COLOUR, Access::ColourTarget { keep: true })]);
        let clearing =
            pass(PassKind::Forward, vec![Use::new(Resource::HDR_COLOUR, Access::ColourTarget { keep: false })]);
        assert_eq!(live(&[&skybox, &over], &[Resource::HDR_COLOUR]), [true, true]);
        assert_eq!(live(&[&skybox, &clearing], &[Resource::HDR_COLOUR]), [false, true]);
    }

    #[test]
    fn a_partial_write_keeps_the_earlier_writers_and_side_effects_always_run() {
        let mips =
            pass(PassKind::Mips(crate::plan::MipTarget::EnvCube), vec![Use::new(Resource::ENV_CUBE, Access::MipBlits)]);
        let convert = pass(
            PassKind::Environment,
            vec![
                Use::new(Resource::ENV_LAT_LONG, Access::SampledCompute),
                Use::levels(Resource::ENV_CUBE, Access::StorageWrite, Levels::BASE),
            ],
        );
        let lat_long_mips = pass(
            PassKind::Mips(crate::plan::MipTarget::EnvLatLong),
            vec![Use::new(Resource::ENV_LAT_LONG, Access::MipBlits)],
        );
        let sky = pass(
            PassKind::Skybox,
            vec![
                Use::new(Resource::HDR_COLOUR, Access::ColourTarget { keep: false }),
                Use::new(Resource::ENV_CUBE, Access::SampledGraphics),
            ],
        );
        assert_eq!(live(&[&lat_long_mips, &convert, &mips, &sky], &[Resource::HDR_COLOUR]), [true, true, true, true]);
        let mut marker = pass(PassKind::Forward, vec![]);
        assert_eq!(live(&[&marker], &[Resource::HDR_COLOUR]), [false]);
        marker.side_effect = true;
        assert_eq!(live(&[&marker], &[Resource::HDR_COLOUR]), [true]);
    }
}
