//! What each key does in `blinn view`, and the quality modes they cycle. The key map is one
//! table, printed by `h` and by `blinn view --help`, so the two cannot drift apart. No
//! Vulkan.

use crate::settings::{DebugView, FilterOverride, Settings, Shading, ShadowFilter};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Action {
    Quit,
    ResetCamera,
    OrbitLeft,
    OrbitRight,
    OrbitUp,
    OrbitDown,
    ZoomIn,
    ZoomOut,
    PanLeft,
    PanRight,
    PanUp,
    PanDown,
    CycleShading,
    CycleFilter,
    CycleShadows,
    CycleDebug,
    ToggleShadows,
    ToggleEnvironment,
    ToggleForceAll,
    Capture,
    RenderDocCapture,
    PrintKeys,
}

/// (key name as winit's KeyCode debug form, what it does, action).
pub const KEYS: [(&str, &str, Action); 22] = [
    ("Escape", "quit", Action::Quit),
    ("KeyR", "reset the camera to the scene's", Action::ResetCamera),
    ("KeyA", "orbit left", Action::OrbitLeft),
    ("KeyD", "orbit right", Action::OrbitRight),
    ("KeyQ", "orbit up", Action::OrbitUp),
    ("KeyE", "orbit down", Action::OrbitDown),
    ("KeyW", "zoom in", Action::ZoomIn),
    ("KeyS", "zoom out", Action::ZoomOut),
    ("ArrowLeft", "pan left", Action::PanLeft),
    ("ArrowRight", "pan right", Action::PanRight),
    ("ArrowUp", "pan up", Action::PanUp),
    ("ArrowDown", "pan down", Action::PanDown),
    ("Digit1", "cycle shading: flat, gouraud, phong", Action::CycleShading),
    ("Digit2", "cycle texture filter: the file's, nearest, bilinear, trilinear, aniso16, ewa", Action::CycleFilter),
    ("Digit3", "cycle shadow filter: hard, bilinear, pcf3, pcf5, pcss", Action::CycleShadows),
    ("Digit4", "cycle debug view: none, mip-level, uv, normals, barycentric, shadow-factor", Action::CycleDebug),
    ("Digit5", "toggle shadows", Action::ToggleShadows),
    ("Digit6", "toggle the environment (skybox and reflections)", Action::ToggleEnvironment),
    ("Digit7", "toggle --force-all (every effect on)", Action::ToggleForceAll),
    ("KeyC", "write a blinn capture of this frame to a new folder", Action::Capture),
    ("KeyP", "RenderDoc: capture the next frame (when attached)", Action::RenderDocCapture),
    ("KeyH", "print this key map", Action::PrintKeys),
];

/// The action of a key, by winit's KeyCode debug name.
pub fn action_for(key: &str) -> Option<Action> {
    KEYS.iter().find(|(k, _, _)| *k == key).map(|(_, _, a)| *a)
}

/// The key map as text: the mouse first, then every key.
pub fn key_map() -> String {
    let mut out = String::from("mouse: left drag orbits, right or middle drag pans, the wheel zooms\n");
    for (key, what, _) in KEYS {
        let name = key.trim_start_matches("Key").trim_start_matches("Digit");
        out.push_str(&format!("  {name:<10} {what}\n"));
    }
    out
}

fn next<T: Copy + PartialEq>(cycle: &[T], current: T) -> T {
    let i = cycle.iter().position(|c| *c == current).map_or(0, |i| (i + 1) % cycle.len());
    cycle[i]
}

/// Applies a quality action to the settings; true when it changed them (the viewer then
/// rebuilds the renderer, and with it the plan).
pub fn apply(action: Action, settings: &mut Settings, environment_on: &mut bool) -> bool {
    match action {
        Action::CycleShading => {
            settings.shading = next(&[Shading::Flat, Shading::Gouraud, Shading::Phong], settings.shading);
        }
        Action::CycleFilter => {
            let cycle = [
                None,
                Some(FilterOverride::Nearest),
                Some(FilterOverride::Bilinear),
                Some(FilterOverride::Trilinear),
                Some(FilterOverride::Aniso16),
                Some(FilterOverride::Ewa),
            ];
            settings.filter = next(&cycle, settings.filter);
        }
        Action::CycleShadows => {
            let cycle = [
                ShadowFilter::Hard,
                ShadowFilter::Bilinear,
                ShadowFilter::Pcf3,
                ShadowFilter::Pcf5,
                ShadowFilter::Pcss,
            ];
            settings.shadows = next(&cycle, settings.shadows);
        }
        Action::CycleDebug => {
            let cycle = [
                DebugView::None,
                DebugView::MipLevel,
                DebugView::Uv,
                DebugView::Normals,
                DebugView::Barycentric,
                DebugView::ShadowFactor,
            ];
            settings.debug = next(&cycle, settings.debug);
        }
        Action::ToggleShadows => {
            settings.shadows =
                if settings.shadows == ShadowFilter::Off { ShadowFilter::Pcf3 } else { ShadowFilter::Off };
        }
        Action::ToggleEnvironment => *environment_on = !*environment_on,
        Action::ToggleForceAll => settings.derived.force_all = !settings.derived.force_all,
        _ => return false,
    }
    true
}

/// The modes for the window title.
pub fn modes(settings: &Settings, environment_on: bool) -> String {
    format!(
        "{}, filter {}, shadows {}, env {}, debug {}{}",
        settings.shading.name(),
        settings.filter.map_or("file's", |f| f.name()),
        settings.shadows.name(),
        if environment_on { "on" } else { "off" },
        settings.debug.name(),
        if settings.derived.force_all { ", force-all" } else { "" }
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_key_is_listed_once_and_found() {
        for (i, (key, _, action)) in KEYS.iter().enumerate() {
            assert_eq!(action_for(key), Some(*action));
            assert!(KEYS[i + 1..].iter().all(|(k, _, _)| k != key), "{key} twice");
        }
        assert!(key_map().contains("Esc"));
        assert_eq!(action_for("KeyZ"), None);
    }

    #[test]
    fn cycles_come_back_round_and_toggles_undo_themselves() {
        let mut settings = Settings::default();
        let mut env = true;
        for _ in 0..3 {
            assert!(apply(Action::CycleShading, &mut settings, &mut env));
        }
        assert_eq!(settings.shading, Shading::Phong);
        apply(Action::ToggleShadows, &mut settings, &mut env);
        assert_eq!(settings.shadows, ShadowFilter::Off);
        apply(Action::ToggleShadows, &mut settings, &mut env);
        assert_eq!(settings.shadows, ShadowFilter::Pcf3);
        apply(Action::ToggleEnvironment, &mut settings, &mut env);
        assert!(!env);
        assert!(!apply(Action::ZoomIn, &mut settings, &mut env), "camera actions leave the settings alone");
    }
}
