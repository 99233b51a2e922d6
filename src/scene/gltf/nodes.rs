//! The node hierarchy: world transforms (TRS or matrix), mesh instances (EXT_mesh_gpu_instancing
//! included), cameras and KHR_lights_punctual lights, with cycles refused instead of followed
//! forever.

use super::element::ElementError;
use super::instancing;
use crate::scene::{Attenuation, Camera, Light, LightKind, LightShadow};
use glam::{Mat4, Vec2, Vec3};

/// A node that draws a mesh, with its world transform.
pub struct MeshNode {
    pub node: usize,
    pub mesh: usize,
    pub transform: Mat4,
}

#[derive(Default)]
pub struct Flattened {
    pub meshes: Vec<MeshNode>,
    pub cameras: Vec<Camera>,
    pub lights: Vec<Light>,
}

const MAX_VISITS: usize = 4_000_000;

/// Where the instancing extension's accessors are read from.
pub struct InstanceData<'a> {
    pub buffers: &'a [Vec<u8>],
    /// The file declares KHR_mesh_quantization: integer translations and scales are allowed.
    pub quantized: bool,
}

/// Walks the hierarchy below `roots` depth first.
pub fn flatten(
    document: &gltf::Document,
    roots: &[gltf::Node],
    data: &InstanceData,
) -> Result<Flattened, ElementError> {
    // Every node, not only those below `roots`: a cycle no scene reaches still makes the file
    // invalid (glTF nodes are disjoint trees), and in a file without scenes the nodes of a
    // cycle are nobody's root, so the walk below would silently skip them.
    check_acyclic(document)?;
    let mut out = Flattened::default();
    let node_count = document.nodes().len();
    // (node, parent world transform, depth); `on_path[i]` marks the ancestors of the node being
    // visited, so a child that is its own ancestor is a cycle.
    let mut on_path = vec![false; node_count];
    let mut stack: Vec<(gltf::Node, Mat4, bool)> =
        roots.iter().rev().map(|n| (n.clone(), Mat4::IDENTITY, false)).collect();
    let mut path: Vec<usize> = Vec::new();
    let mut visited = 0usize;
    while let Some((node, parent, leaving)) = stack.pop() {
        let i = node.index();
        visited += 1;
        // Nodes shared by several parents are instanced once per path; a file that nests
        // sharing deeply could expand without end.
        if visited > MAX_VISITS {
            return Err(("nodes".into(), format!("the hierarchy expands to more than {MAX_VISITS} node visits")));
        }
        if leaving {
            on_path[i] = false;
            path.pop();
            continue;
        }
        if on_path[i] {
            let cycle: Vec<String> = path.iter().skip_while(|&&p| p != i).map(|p| format!("nodes[{p}]")).collect();
            return Err((
                format!("nodes[{i}]"),
                format!("the node hierarchy has a cycle: {} -> nodes[{i}]", cycle.join(" -> ")),
            ));
        }
        let local = Mat4::from_cols_array_2d(&node.transform().matrix());
        if !local.is_finite() {
            return Err((format!("nodes[{i}]"), "its transform is not finite (NaN or Inf)".into()));
        }
        let world = parent * local;
        if let Some(mesh) = node.mesh() {
            match instancing::transforms(document, &node, data.buffers, data.quantized)? {
                Some(instances) => {
                    if out.meshes.len() + instances.len() > instancing::MAX_INSTANCES {
                        return Err((
                            format!("nodes[{i}]"),
                            format!("the file draws more than {} mesh instances", instancing::MAX_INSTANCES),
                        ));
                    }
                    let at = |instance: Mat4| MeshNode { node: i, mesh: mesh.index(), transform: world * instance };
                    out.meshes.extend(instances.into_iter().map(at));
                }
                None => out.meshes.push(MeshNode { node: i, mesh: mesh.index(), transform: world }),
            }
        }
        if let Some(camera) = node.camera() {
            out.cameras.push(camera_at(&camera, world));
        }
        if let Some(light) = node.light() {
            out.lights.push(light_at(&light, world)?);
        }
        on_path[i] = true;
        path.push(i);
        stack.push((node.clone(), parent, true));
        for child in node.children().collect::<Vec<_>>().into_iter().rev() {
            stack.push((child, world, false));
        }
    }
    Ok(out)
}

/// Refuses a node that is its own ancestor anywhere in the document: an iterative depth-first
/// search over all nodes (O(nodes + children), no recursion for a hostile depth). Nodes with
/// several parents are not a cycle and stay allowed (`flatten` instances them per path).
fn check_acyclic(document: &gltf::Document) -> Result<(), ElementError> {
    #[derive(Clone, Copy, PartialEq)]
    enum State {
        New,
        OnPath,
        Done,
    }
    let children: Vec<Vec<usize>> = document.nodes().map(|n| n.children().map(|c| c.index()).collect()).collect();
    let mut state = vec![State::New; children.len()];
    for root in 0..children.len() {
        if state[root] != State::New {
            continue;
        }
        // (node, how many of its children were visited); the stack is the current path.
        let mut stack = vec![(root, 0usize)];
        state[root] = State::OnPath;
        while let Some(&mut (node, ref mut next)) = stack.last_mut() {
            let Some(&child) = children[node].get(*next) else {
                state[node] = State::Done;
                stack.pop();
                continue;
            };
            *next += 1;
            match state.get(child) {
                Some(State::New) => {
                    state[child] = State::OnPath;
                    stack.push((child, 0));
                }
                Some(State::OnPath) => {
                    let cycle: Vec<String> =
                        stack.iter().skip_while(|&&(n, _)| n != child).map(|&(n, _)| format!("nodes[{n}]")).collect();
                    return Err((
                        format!("nodes[{child}]"),
                        format!("the node hierarchy has a cycle: {} -> nodes[{child}]", cycle.join(" -> ")),
                    ));
                }
                // Done, or an index the validator would already have refused.
                _ => {}
            }
        }
    }
    Ok(())
}

/// Position, viewing direction (-Z) and up (+Y) of a node's world transform.
fn frame_of(world: Mat4) -> (Vec3, Vec3, Vec3) {
    let eye = world.transform_point3(Vec3::ZERO);
    let forward = world.transform_vector3(-Vec3::Z).normalize_or(-Vec3::Z);
    let up = world.transform_vector3(Vec3::Y).normalize_or(Vec3::Y);
    (eye, forward, up)
}

fn camera_at(camera: &gltf::Camera, world: Mat4) -> Camera {
    let (eye, forward, up) = frame_of(world);
    let base = Camera {
        eye,
        target: eye + forward,
        up,
        yfov_degrees: 45.0,
        znear: 0.1,
        zfar: None,
        orthographic: None,
        aspect_ratio: None,
    };
    match camera.projection() {
        gltf::camera::Projection::Perspective(p) => Camera {
            yfov_degrees: p.yfov().to_degrees(),
            znear: p.znear(),
            zfar: p.zfar(),
            aspect_ratio: p.aspect_ratio(),
            ..base
        },
        gltf::camera::Projection::Orthographic(o) => Camera {
            znear: o.znear(),
            zfar: Some(o.zfar()),
            orthographic: Some(Vec2::new(o.xmag(), o.ymag())),
            aspect_ratio: (o.ymag() != 0.0).then(|| o.xmag() / o.ymag()),
            ..base
        },
    }
}

fn light_at(light: &gltf::khr_lights_punctual::Light, world: Mat4) -> Result<Light, ElementError> {
    let (position, direction, _) = frame_of(world);
    let kind = match light.kind() {
        gltf::khr_lights_punctual::Kind::Directional => LightKind::Directional { direction },
        gltf::khr_lights_punctual::Kind::Point => LightKind::Point { position },
        gltf::khr_lights_punctual::Kind::Spot { inner_cone_angle, outer_cone_angle } => {
            LightKind::Spot { position, direction, inner_cone: inner_cone_angle, outer_cone: outer_cone_angle }
        }
    };
    Ok(Light {
        name: light.name().map_or_else(|| format!("lights[{}]", light.index()), str::to_string),
        kind,
        color: Vec3::from(light.color()),
        intensity: light.intensity(),
        range: light.range(),
        shadow: shadow_extras(light.extras()).map_err(|e| (element(light), e))?,
        attenuation: attenuation_extras(light.extras()).map_err(|e| (element(light), e))?,
    })
}

fn element(light: &gltf::khr_lights_punctual::Light) -> String {
    format!("extensions.KHR_lights_punctual.lights[{}]", light.index())
}

/// A light's `extras.blinn.falloff` ("inverse-square", the default, or "none") and
/// `extras.blinn.cone` (false: a spot lights every direction; its cone bounds only its
/// shadow map).
fn attenuation_extras(extras: &gltf::json::Extras) -> Result<Attenuation, String> {
    let mut attenuation = Attenuation::default();
    let Some(raw) = extras else { return Ok(attenuation) };
    let value: serde_json::Value = serde_json::from_str(raw.get()).map_err(|e| format!("extras: {e}"))?;
    let Some(blinn) = value.get("blinn") else { return Ok(attenuation) };
    if let Some(falloff) = blinn.get("falloff") {
        attenuation.inverse_square = match falloff.as_str() {
            Some("inverse-square") => true,
            Some("none") => false,
            _ => return Err(format!("extras.blinn.falloff must be \"inverse-square\" or \"none\", not {falloff}")),
        };
    }
    if let Some(cone) = blinn.get("cone") {
        attenuation.cone = cone.as_bool().ok_or("extras.blinn.cone must be true or false")?;
    }
    Ok(attenuation)
}

/// A light's `extras.cast_shadows` (a boolean, default true) and `extras.light_size` (a
/// positive finite number, the emitter's diameter in scene units).
fn shadow_extras(extras: &gltf::json::Extras) -> Result<LightShadow, String> {
    let mut shadow = LightShadow::default();
    let Some(raw) = extras else { return Ok(shadow) };
    let value: serde_json::Value = serde_json::from_str(raw.get()).map_err(|e| format!("extras: {e}"))?;
    if let Some(cast) = value.get("cast_shadows") {
        shadow.cast = cast.as_bool().ok_or("extras.cast_shadows must be true or false")?;
    }
    if let Some(size) = value.get("light_size") {
        let size = size.as_f64().filter(|s| s.is_finite() && *s > 0.0 && *s <= f64::from(f32::MAX));
        shadow.size = Some(size.ok_or("extras.light_size must be a positive number")? as f32);
    }
    Ok(shadow)
}
