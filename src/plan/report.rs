//! `blinn plan`: the frame plan of a scene and settings, with the pipelines and resources it
//! implies, as text or as JSON. No Vulkan: sizes are what the renderer will ask for (a
//! device's limits can still drop shadow maps at render time, with a warning).
//!
//! JSON schema `blinn-plan/1`:
//! `{schema, scene, settings: {width, height, shading, shadows, shadow_res, shadow_depth,
//! env_map}, once: [pass], passes: [pass], skipped: [{effect, reason}], pipelines: [{name,
//! pass, specialization}], resources: [{name, kind, extent, format, bytes, used_by}]}` with
//! `pass = {name, kind, reason, inputs, outputs}`. `once` runs when the renderer is made,
//! `passes` every frame, in order. Only what runs has resources: a scene without shadow
//! casters has no shadow atlas, one without an environment no cube map (plan::features).

use crate::plan::features::EnvRead;
use crate::plan::resources::Resource;
use crate::plan::{FramePlan, MipTarget, PassKind, PlannedPass};
use crate::scene::environment::{EnvSource, Environment};
use crate::scene::Scene;
use crate::settings::{Settings, TargetFormat};
use serde_json::{json, Value};

/// The shadow pass's pipelines: every caster's depth, and the tessellated one of displaced
/// materials (passes::shadow builds them under these names).
pub const SHADOW_PIPELINE: &str = "shadow depth";
pub const SHADOW_DISPLACED_PIPELINE: &str = "shadow depth [displaced (tessellated)]";

/// One pipeline the renderer builds, with the specialization that shapes its code.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannedPipeline {
    pub name: String,
    pub pass: &'static str,
    pub specialization: Vec<(&'static str, String)>,
}

/// One image or buffer the renderer creates.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannedResource {
    pub name: String,
    pub kind: &'static str,
    pub extent: String,
    pub format: &'static str,
    pub bytes: u64,
    pub used_by: Vec<&'static str>,
}

fn mip_bytes(base: u64) -> u64 {
    // A full chain adds a third.
    base + base / 3
}

pub fn pipelines(plan: &FramePlan, scene: &Scene, settings: &Settings) -> Vec<PlannedPipeline> {
    let mut out = Vec::new();
    let bindings = &plan.bindings;
    for p in plan.once.iter().chain(&plan.passes) {
        match p.kind {
            PassKind::SolidBake => out.push(PlannedPipeline {
                name: "solid bake".into(),
                pass: "solid bake",
                specialization: vec![("size", format!("{}^3 RGBA16F", plan.bake_size))],
            }),
            PassKind::Environment => out.push(PlannedPipeline {
                name: "environment conversion".into(),
                pass: "environment",
                specialization: Vec::new(),
            }),
            PassKind::Shadow { map: 0, .. } => {
                let depth = ("depth", settings.shadow_depth.name().to_uppercase());
                let b = settings.shadow_bias;
                let bias = ("bias", format!("{},{},{}", b.constant, b.slope, b.normal));
                out.push(PlannedPipeline {
                    name: SHADOW_PIPELINE.into(),
                    pass: "shadow",
                    specialization: vec![depth.clone(), bias.clone()],
                });
                let displaced: Vec<&str> = plan
                    .displaced_materials(scene.materials.len())
                    .iter()
                    .enumerate()
                    .filter(|(_, &d)| d)
                    .map(|(m, _)| scene.materials[m].name.as_str())
                    .collect();
                if !displaced.is_empty() {
                    out.push(PlannedPipeline {
                        name: SHADOW_DISPLACED_PIPELINE.into(),
                        pass: "shadow",
                        specialization: vec![
                            depth,
                            bias,
                            ("tessellation", format!("{} at the camera's levels", settings.tessellation)),
                            ("why", "these materials displace their geometry, and the displaced surface casts".into()),
                            ("materials", displaced.join(", ")),
                        ],
                    });
                }
            }
            PassKind::Shadow { .. } | PassKind::Mips(_) => {}
            PassKind::AoPrepass => out.push(PlannedPipeline {
                name: "ao pre-pass".into(),
                pass: "ao pre-pass",
                specialization: vec![("writes", "depth and geometric normals of the opaque materials".into())],
            }),
            PassKind::Ssao => {
                let ao = plan.ao.expect("an ssao pass has its plan");
                out.push(PlannedPipeline {
                    name: "ssao".into(),
                    pass: "ssao",
                    specialization: vec![
                        ("rays", ao.samples.to_string()),
                        ("radius", format!("{:.4}", ao.radius)),
                        ("resolution", ao.resolution.to_string()),
                    ],
                })
            }
            PassKind::VolumeOccupancy => out.push(PlannedPipeline {
                name: "volume occupancy".into(),
                pass: "volume occupancy",
                specialization: vec![("block", "8^3 voxels".into())],
            }),
            PassKind::Volume => {
                let lit = |v: &crate::scene::volume_look::SceneVolume| v.look.shading.is_some();
                for shaded in [false, true] {
                    if scene.volumes.iter().any(|v| lit(v) == shaded) {
                        let mut specialization = vec![("target", plan.colour.to_string())];
                        if shaded {
                            specialization.push(("lights", scene.lights.len().to_string()));
                        }
                        let name = if shaded { "volume (lit)" } else { "volume" };
                        out.push(PlannedPipeline { name: name.into(), pass: "volume", specialization });
                    }
                }
            }
            PassKind::SsaoBlur => out.push(PlannedPipeline {
                name: "ssao blur".into(),
                pass: "ssao blur",
                specialization: vec![("kernel", "5x5, depth and normal weighted".into())],
            }),
            PassKind::Skybox => out.push(PlannedPipeline {
                name: "skybox".into(),
                pass: "skybox",
                specialization: vec![("environment", bindings.skybox_env.name().into())],
            }),
            PassKind::Forward => {
                let shadows = if bindings.shadow_atlas { settings.shadows.name() } else { "none" };
                for variant in &plan.variants {
                    let names: Vec<&str> =
                        variant.materials.iter().map(|&m| scene.materials[m].name.as_str()).collect();
                    let specialization = vec![
                        ("shading", settings.shading.name().into()),
                        (
                            "features",
                            if variant.features.names().is_empty() {
                                "none".into()
                            } else {
                                variant.features.names().join(" + ")
                            },
                        ),
                        ("shadows", shadows.into()),
                        ("environment", bindings.forward_env.name().into()),
                        ("debug", settings.debug.name().into()),
                        ("materials", names.join(", ")),
                    ];
                    out.push(PlannedPipeline { name: variant.name(settings.shading), pass: "forward", specialization });
                }
            }
        }
    }
    out
}

pub fn resources(plan: &FramePlan, scene: &Scene, settings: &Settings) -> Vec<PlannedResource> {
    let mut out = target_resources(plan, settings);
    out.extend(shadow_atlas(plan, settings));
    if let Some(env) = &scene.environment {
        out.extend(environment_images(plan, env, settings));
    }
    out.extend(texture_images(plan, scene));
    out.extend(plan.baked.iter().map(|&m| {
        let n = plan.bake_size;
        PlannedResource {
            name: format!("{} baked solid", scene.materials[m].name),
            kind: "3D image",
            extent: format!("{n}x{n}x{n}"),
            format: "RGBA16F",
            bytes: u64::from(n).pow(3) * 8,
            used_by: vec!["solid bake", "forward"],
        }
    }));
    if plan.has(PassKind::Volume) {
        out.extend(scene.volumes.iter().map(|v| {
            let d = &v.data;
            PlannedResource {
                name: v.name.clone(),
                kind: "3D image",
                extent: format!("{}x{}x{}", d.width, d.height, d.depth),
                format: d.format.name(),
                bytes: (d.texel_count() * d.format.texel_bytes()) as u64,
                used_by: vec!["volume"],
            }
        }));
        if plan.has(PassKind::VolumeOccupancy) {
            out.extend(scene.volumes.iter().map(|v| {
                // One texel per block of 8^3 voxels (passes::volume_occupancy::BLOCK).
                let [w, h, d] = [v.data.width, v.data.height, v.data.depth].map(|n| n.div_ceil(8));
                PlannedResource {
                    name: format!("{} occupancy", v.name),
                    kind: "3D image",
                    extent: format!("{w}x{h}x{d} blocks"),
                    format: "R32F",
                    bytes: u64::from(w * h * d) * 4,
                    used_by: vec!["volume occupancy", "volume"],
                }
            }));
        }
    }
    if let Some(ao) = &plan.ao {
        let (w, h) = (settings.width, settings.height);
        let (aw, ah) = super::ao::ao_extent(ao, w, h);
        let image = |name: &str, (w, h): (u32, u32), used_by: Vec<&'static str>| PlannedResource {
            name: name.into(),
            kind: "image",
            extent: format!("{w}x{h}"),
            format: "RGBA16F",
            bytes: u64::from(w) * u64::from(h) * 8,
            used_by,
        };
        out.push(image("ao normals", (w, h), vec!["ao pre-pass", "ssao", "ssao blur"]));
        out.push(image("ao (unblurred)", (aw, ah), vec!["ssao", "ssao blur"]));
        out.push(image("ao", (aw, ah), vec!["ssao blur", "forward"]));
    }
    out.push(scene_buffers(scene));
    out
}

/// The frame's colour and depth targets, and the buffer the colour is read back into.
fn target_resources(plan: &FramePlan, settings: &Settings) -> Vec<PlannedResource> {
    let (w, h) = (u64::from(settings.width), u64::from(settings.height));
    let (colour_format, colour_bpp) = match plan.colour {
        TargetFormat::Rgba16F | TargetFormat::Auto => ("RGBA16F", 8),
        TargetFormat::Rgba32F => ("RGBA32F", 16),
        TargetFormat::Srgb8 => ("RGBA8 sRGB", 4),
    };
    let mut colour_users = Vec::new();
    if plan.has(PassKind::Skybox) {
        colour_users.push("skybox");
    }
    colour_users.extend(["forward", "readback"]);
    let depth = PlannedResource {
        name: "depth".into(),
        kind: "image",
        extent: format!("{w}x{h}"),
        format: "D32",
        bytes: w * h * 4,
        used_by: if plan.ao.is_some() { vec!["ao pre-pass", "ssao", "ssao blur", "forward"] } else { vec!["forward"] },
    };
    let mut out = vec![
        PlannedResource {
            name: "hdr colour".into(),
            kind: "image",
            extent: format!("{w}x{h}"),
            format: colour_format,
            bytes: w * h * colour_bpp,
            used_by: colour_users,
        },
        PlannedResource {
            name: "readback".into(),
            kind: "buffer",
            extent: format!("{w}x{h}"),
            format: colour_format,
            bytes: w * h * colour_bpp,
            used_by: vec!["readback"],
        },
    ];
    // A flat scene's forward pass has none (plan::features::forward_needs_depth).
    if plan.uses(Resource::Depth) {
        out.insert(1, depth);
    }
    out
}

/// One atlas holds every shadow-casting light's tiles; none when no light casts.
fn shadow_atlas(plan: &FramePlan, settings: &Settings) -> Option<PlannedResource> {
    let layout = &plan.shadow_atlas;
    let tiles: usize = layout.maps.iter().map(|m| m.tiles.len()).sum();
    if tiles == 0 {
        return None;
    }
    let (depth_format, depth_bytes) = match settings.shadow_depth {
        crate::settings::ShadowDepth::D32 => ("D32", 4),
        crate::settings::ShadowDepth::D16 => ("D16", 2),
    };
    let (aw, ah) = (u64::from(layout.width), u64::from(layout.height));
    Some(PlannedResource {
        name: format!("shadow atlas ({tiles} tile{})", if tiles == 1 { "" } else { "s" }),
        kind: "image",
        extent: format!("{aw}x{ah}"),
        format: depth_format,
        bytes: aw * ah * depth_bytes,
        used_by: vec!["shadow", "forward"],
    })
}

/// The cube map and the lat-long image the environment pass writes, where the plan binds them.
fn environment_images(plan: &FramePlan, env: &Environment, settings: &Settings) -> Vec<PlannedResource> {
    let bindings = &plan.bindings;
    let n = u64::from(crate::plan::environment::cube_size(env, settings));
    // The environment pass writes both; the skybox and the forward pass read one each.
    let readers = |which: EnvRead| {
        let mut users = vec!["environment"];
        if bindings.skybox_env == which {
            users.push("skybox");
        }
        if bindings.forward_env == which {
            users.push("forward");
        }
        users
    };
    let mut out = Vec::new();
    if bindings.env_cube {
        // An 8-bit KTX2 cube is sampled as stored (gpu_scene::environment).
        let (format, texel_bytes) = match (&env.source, &env.rgba8) {
            (EnvSource::Faces { .. }, Some(codes)) => (if codes.srgb { "RGBA8 sRGB" } else { "RGBA8" }, 4),
            _ => ("RGBA16F", 8),
        };
        out.push(PlannedResource {
            name: "environment cube".into(),
            kind: "image",
            extent: format!("6x{n}x{n} with mips"),
            format,
            bytes: mip_bytes(6 * n * n * texel_bytes),
            used_by: readers(EnvRead::Cube),
        });
    }
    if bindings.env_lat_long_image {
        // Six faces get one resampled on the CPU (4N x 2N, at most 4096 x 2048).
        let (lw, lh) = crate::plan::environment::lat_long_size(env);
        let (lw, lh) = (u64::from(lw), u64::from(lh));
        out.push(PlannedResource {
            name: "environment lat-long".into(),
            kind: "image",
            extent: format!("{lw}x{lh} with mips"),
            format: "RGBA16F",
            bytes: mip_bytes(lw * lh * 8),
            used_by: readers(EnvRead::LatLong),
        });
    }
    out
}

/// The scene's texture images, summed into one entry; none for a scene without textures.
fn texture_images(plan: &FramePlan, scene: &Scene) -> Option<PlannedResource> {
    if scene.textures.is_empty() {
        return None;
    }
    let images = texture_uploads(plan, scene);
    let bytes: u64 = images
        .iter()
        .map(|&((i, _), chain)| {
            let base = u64::from(scene.images[i].width) * u64::from(scene.images[i].height) * 4;
            if chain {
                mip_bytes(base)
            } else {
                base
            }
        })
        .sum();
    let chains = images.iter().filter(|(_, c)| *c).count();
    Some(PlannedResource {
        name: format!("textures ({} images, {chains} with mip chains)", images.len()),
        kind: "image",
        extent: "as decoded (at most 8192 a side)".into(),
        format: "RGBA8",
        bytes,
        used_by: if plan.has(PassKind::Mips(MipTarget::Textures)) {
            vec!["mip chains", "forward"]
        } else {
            vec!["forward"]
        },
    })
}

/// One image per (scene image, colour space), as the renderer uploads them, in first-use
/// order, each with whether it gets a chain: it does where any texture using it is minified.
fn texture_uploads(plan: &FramePlan, scene: &Scene) -> Vec<((usize, bool), bool)> {
    let needs = &plan.mip_needs;
    let mut images: Vec<((usize, bool), bool)> = Vec::new();
    for (t, texture) in scene.textures.iter().enumerate() {
        let key = (texture.image, texture.srgb);
        let chain = needs[t].needs_chain();
        match images.iter_mut().find(|(k, _)| *k == key) {
            Some((_, c)) => *c |= chain,
            None => images.push((key, chain)),
        }
    }
    images
}

/// The vertex and index storage buffers every mesh shares.
fn scene_buffers(scene: &Scene) -> PlannedResource {
    let vertices: u64 = scene.meshes.iter().map(|m| m.positions.len() as u64).sum();
    let indices: u64 = scene.meshes.iter().map(|m| m.indices.len() as u64).sum();
    PlannedResource {
        name: "scene buffers".into(),
        kind: "buffer",
        extent: format!("{vertices} vertices, {indices} indices"),
        format: "storage",
        bytes: vertices * 80 + indices * 4,
        used_by: vec!["shadow", "forward"],
    }
}

fn pass_json(p: &PlannedPass) -> Value {
    json!({
        "name": p.kind.label(),
        "kind": p.kind.name(),
        "reason": p.reason,
        "inputs": p.reads(),
        "outputs": p.writes(),
    })
}

pub fn to_json(plan: &FramePlan, scene: &Scene, settings: &Settings) -> Value {
    json!({
        "schema": "blinn-plan/1",
        "scene": scene.name,
        "settings": {
            "width": settings.width,
            "height": settings.height,
            "shading": settings.shading.name(),
            "shadows": settings.shadows.name(),
            "shadow_res": settings.shadow_res,
            "shadow_depth": settings.shadow_depth.name(),
            "env_map": settings.env_map.name(),
        },
        "once": plan.once.iter().map(pass_json).collect::<Vec<_>>(),
        "passes": plan.passes.iter().map(pass_json).collect::<Vec<_>>(),
        "skipped": plan.skipped.iter().map(|s| json!({"effect": s.effect, "reason": s.reason})).collect::<Vec<_>>(),
        "pipelines": pipelines(plan, scene, settings).iter().map(|p| json!({
            "name": p.name,
            "pass": p.pass,
            "specialization": p.specialization.iter().map(|(k, v)| (k.to_string(), Value::from(v.clone()))).collect::<serde_json::Map<_, _>>(),
        })).collect::<Vec<_>>(),
        "resources": resources(plan, scene, settings).iter().map(|r| json!({
            "name": r.name,
            "kind": r.kind,
            "extent": r.extent,
            "format": r.format,
            "bytes": r.bytes,
            "used_by": r.used_by,
        })).collect::<Vec<_>>(),
    })
}

pub fn to_text(plan: &FramePlan, scene: &Scene, settings: &Settings) -> String {
    let mut out = format!(
        "plan for {} at {}x{} ({} shading, shadows {}, environment {})\n",
        scene.name,
        settings.width,
        settings.height,
        settings.shading.name(),
        settings.shadows.name(),
        if scene.environment.is_some() { settings.env_map.name() } else { "none" }
    );
    let list = |out: &mut String, title: &str, passes: &[PlannedPass]| {
        out.push_str(&format!("{title}:\n"));
        if passes.is_empty() {
            out.push_str("  (none)\n");
        }
        for (i, p) in passes.iter().enumerate() {
            out.push_str(&format!("  {}. {}: {}\n", i + 1, p.kind.label(), p.reason));
            let reads = if p.reads().is_empty() { "nothing".to_string() } else { p.reads().join(", ") };
            out.push_str(&format!("     reads {reads}; writes {}\n", p.writes().join(", ")));
        }
    };
    list(&mut out, "once, when the renderer is made", &plan.once);
    list(&mut out, "every frame", &plan.passes);
    out.push_str("skipped:\n");
    if plan.skipped.is_empty() {
        out.push_str("  (nothing)\n");
    }
    for s in &plan.skipped {
        out.push_str(&format!("  {}: skipped, {}\n", s.effect, s.reason));
    }
    out.push_str("pipelines:\n");
    for p in pipelines(plan, scene, settings) {
        let spec: Vec<String> = p.specialization.iter().map(|(k, v)| format!("{k} {v}")).collect();
        if spec.is_empty() {
            out.push_str(&format!("  {}\n", p.name));
        } else {
            out.push_str(&format!("  {} ({})\n", p.name, spec.join(", ")));
        }
    }
    out.push_str("resources:\n");
    for r in resources(plan, scene, settings) {
        out.push_str(&format!(
            "  {:<40} {:<28} {:<8} {:>10.2} MiB\n",
            r.name,
            r.extent,
            r.format,
            r.bytes as f64 / 1048576.0
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::builtin;

    /// The JSON keeps its documented shape, and agrees with the plan it describes.
    #[test]
    fn the_json_follows_the_schema_and_the_plan() {
        let scene = builtin::shadows_scene();
        let settings = Settings::default();
        let plan = FramePlan::build(&scene, &settings, &crate::plan::DeviceLimits::UNLIMITED).unwrap();
        let v = to_json(&plan, &scene, &settings);
        assert_eq!(v["schema"], "blinn-plan/1");
        let passes = v["passes"].as_array().unwrap();
        assert_eq!(passes.len(), plan.passes.len());
        for (p, want) in passes.iter().zip(&plan.passes) {
            for key in ["name", "kind", "reason", "inputs", "outputs"] {
                assert!(p.get(key).is_some(), "{key} missing in {p}");
            }
            assert_eq!(p["kind"], want.kind.name());
        }
        let names: Vec<&str> = v["pipelines"].as_array().unwrap().iter().map(|p| p["name"].as_str().unwrap()).collect();
        assert_eq!(names, ["shadow depth", "forward phong [specular]"]);
        assert!(v["resources"]
            .as_array()
            .unwrap()
            .iter()
            .all(|r| !r["name"].as_str().unwrap().contains("environment")));
        // Nine tiles: three lights of 2048x2048 and the lamp's six faces, sized by what they
        // cover on screen, in an atlas no larger than the nine tiles' 3x3 grid of 2048^2 (with guard rings).
        let atlas = v["resources"].as_array().unwrap().iter().find(|r| r["name"] == "shadow atlas (9 tiles)").unwrap();
        let layout = &plan.shadow_atlas;
        let lamp: Vec<u32> =
            layout.maps.iter().find(|m| m.tiles.len() == 6).unwrap().tiles.iter().map(|t| t.side).collect();
        assert!(lamp.iter().all(|&s| (64..=2048).contains(&s)) && lamp.iter().any(|&s| s < 2048), "{lamp:?}");
        assert_eq!(atlas["extent"], format!("{}x{}", layout.width, layout.height));
        assert_eq!(atlas["bytes"], u64::from(layout.width) * u64::from(layout.height) * 4);
        let grid = 3 * u64::from(2048 + 2 * crate::shadow::atlas::GUARD);
        assert!(atlas["bytes"].as_u64().unwrap() < grid * grid * 4, "{atlas}");
    }

    /// builtin:mirror: the environment runs once, the skybox every frame, and no shadow pass
    /// (its sun casts none); the text names what is skipped and why.
    #[test]
    fn the_mirror_plan_explains_itself() {
        let scene = builtin::mirror_scene();
        let settings = Settings::default();
        let plan = FramePlan::build(&scene, &settings, &crate::plan::DeviceLimits::UNLIMITED).unwrap();
        let text = to_text(&plan, &scene, &settings);
        assert!(text.contains("2. environment: converts the 1024x512 lat-long map"), "{text}");
        assert!(text.contains("1. forward:") && text.contains("2. skybox:"), "{text}");
        assert!(text.contains("shadow: skipped, light 0 'sun' has extras.cast_shadows = false"), "{text}");
        assert!(text.contains("environment conversion") && text.contains("skybox (environment cube)"), "{text}");
    }
}
