//! What blinn does with each glTF extension a file names, and with the parts of core glTF
//! it does not render: nothing is dropped in silence. A required extension blinn does not
//! read refuses the file before anything else is looked at (its data may be missing
//! without it); one that is only used gets one warning saying what is lost. So do
//! animations, skins and morph targets, which blinn does not play or apply.

/// The extensions blinn reads in full.
pub const READ: &[&str] = &[
    "KHR_draco_mesh_compression",
    "KHR_lights_punctual",
    "KHR_materials_emissive_strength",
    "KHR_materials_unlit",
    "KHR_mesh_quantization",
    "KHR_texture_basisu",
    "KHR_texture_transform",
    "EXT_mesh_gpu_instancing",
    "EXT_meshopt_compression",
    "EXT_texture_webp",
];

/// What a file loses when blinn skips an extension it uses (the file stays readable
/// without it: the extension is not required).
fn what_is_lost(extension: &str) -> String {
    match extension {
        "MSFT_texture_dds" | "EXT_texture_avif" => {
            "its images in that format; each texture's fallback image is used".into()
        }
        "KHR_materials_variants" => "the variants: every material is its default".into(),
        "KHR_xmp_json_ld" => "its metadata (nothing it carries is drawn)".into(),
        "KHR_animation_pointer" => "the animated properties (animations are not played)".into(),
        e if e.starts_with("KHR_materials_") || e.starts_with("EXT_materials_") => {
            "its materials are rendered without it".into()
        }
        _ => "whatever it adds is not rendered".into(),
    }
}

/// The refusal of a file that requires an extension blinn does not read, naming every one
/// of them; None when blinn reads all it requires.
pub fn refusal(required: &[String]) -> Option<String> {
    let unread: Vec<&str> = required.iter().map(String::as_str).filter(|e| !READ.contains(e)).collect();
    if unread.is_empty() {
        return None;
    }
    let (them, it) = if unread.len() == 1 { ("this extension", "it") } else { ("these extensions", "them") };
    Some(format!(
        "extensionsRequired: the file requires {them}, and blinn does not read {it}: {} (blinn reads {})",
        unread.join(", "),
        READ.join(", ")
    ))
}

/// One warning per extension the file uses that blinn does not read, and per core feature
/// (animations, skins, morph targets) it does not render.
pub fn warnings(document: &gltf::Document) -> Vec<String> {
    let mut warnings: Vec<String> = document
        .extensions_used()
        .filter(|e| !READ.contains(e))
        .map(|e| format!("extensionsUsed: {e} is not read: {}", what_is_lost(e)))
        .collect();
    let animations = document.animations().count();
    if animations > 0 {
        warnings.push(format!("animations: {animations} animation(s) not played: the scene is drawn at rest"));
    }
    let skins = document.skins().count();
    if skins > 0 {
        warnings.push(format!("skins: {skins} skin(s) not applied: skinned meshes are drawn in their bind pose"));
    }
    let morphed = document.meshes().filter(|m| m.primitives().any(|p| p.morph_targets().next().is_some())).count();
    if morphed > 0 {
        warnings.push(format!(
            "morph targets: {morphed} mesh(es) have them and are drawn in their base shape, without their weights"
        ));
    }
    warnings
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_unread_required_extension_is_named_and_read_ones_pass() {
        let required = |names: &[&str]| names.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        assert_eq!(refusal(&required(&["KHR_mesh_quantization", "KHR_texture_basisu"])), None);
        let message = refusal(&required(&["MSFT_texture_dds", "KHR_texture_transform", "EXT_texture_avif"]))
            .expect("two unread extensions");
        assert!(message.starts_with("extensionsRequired:"), "{message}");
        assert!(message.contains("MSFT_texture_dds, EXT_texture_avif"), "{message}");
    }

    #[test]
    fn material_extensions_say_the_material_is_rendered_without_them() {
        assert!(what_is_lost("KHR_materials_clearcoat").contains("rendered without it"));
        assert!(what_is_lost("VENDOR_something").contains("not rendered"));
    }
}
