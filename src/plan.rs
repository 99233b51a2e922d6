//! The frame plan: from a scene and settings to the ordered list of passes that run, each with
//! the reason it runs. The renderer executes whatever the plan says and nothing else; new
//! effects add passes here rather than special cases in the renderer. No Vulkan in this file.

use crate::scene::Scene;
use crate::settings::Settings;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PassKind {
    /// Clears the HDR target and depth, draws every mesh instance with Blinn-Phong.
    Forward,
}

impl PassKind {
    pub fn name(self) -> &'static str {
        match self {
            PassKind::Forward => "forward",
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct PlannedPass {
    pub kind: PassKind,
    pub reason: String,
    /// Resources the pass reads and writes, by name (for `blinn plan` and captures).
    pub reads: Vec<&'static str>,
    pub writes: Vec<&'static str>,
}

/// An effect that the plan does not run, with why.
#[derive(Clone, Debug, PartialEq)]
pub struct SkippedEffect {
    pub effect: &'static str,
    pub reason: String,
}

#[derive(Clone, Debug, PartialEq)]
pub struct FramePlan {
    pub passes: Vec<PlannedPass>,
    pub skipped: Vec<SkippedEffect>,
}

impl FramePlan {
    pub fn build(scene: &Scene, settings: &Settings) -> FramePlan {
        let reason = if scene.instances.is_empty() {
            "clears the colour target: the scene has no meshes".to_string()
        } else {
            format!(
                "shades {} mesh instance(s), {} triangles, under {} light(s) with {} shading",
                scene.instances.len(),
                scene.triangle_count(),
                scene.lights.len(),
                settings.shading.name()
            )
        };
        let forward = PlannedPass {
            kind: PassKind::Forward,
            reason,
            reads: vec!["scene buffers"],
            writes: vec!["hdr colour", "depth"],
        };
        let mut skipped = Vec::new();
        if scene.lights.is_empty() {
            skipped.push(SkippedEffect {
                effect: "direct lighting",
                reason: "the scene has no lights: only the ambient term ka*Ia remains".into(),
            });
        }
        FramePlan { passes: vec![forward], skipped }
    }

    pub fn has(&self, kind: PassKind) -> bool {
        self.passes.iter().any(|p| p.kind == kind)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::builtin;

    #[test]
    fn default_scene_plans_one_forward_pass_with_a_reason() {
        let plan = FramePlan::build(&builtin::default_scene(), &Settings::default());
        assert_eq!(plan.passes.len(), 1);
        assert!(plan.has(PassKind::Forward));
        assert!(plan.passes[0].reason.contains("phong"), "{}", plan.passes[0].reason);
        assert!(plan.skipped.is_empty());
    }

    #[test]
    fn a_scene_without_lights_says_so() {
        let mut scene = builtin::sphere_scene();
        scene.lights.clear();
        let plan = FramePlan::build(&scene, &Settings::default());
        assert_eq!(plan.skipped.len(), 1);
        assert_eq!(plan.skipped[0].effect, "direct lighting");
    }
}
