//! The layering of src/: which top-level module may use which. Every `crate::NAME` path in a
//! module's files (in `use` lines, grouped `use crate::{a, b}` included, and inline paths)
//! must name the module itself or one it may use. The table is the one docs/architecture.md
//! draws; a new module needs a row here before it can be used.
//!
//! The rule behind the table: the modules form layers, lowest first, and a module uses only
//! modules of lower layers, never one above it, so there is no circle.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// (module, the modules it may use). Lowest layer first.
const LAYERS: &[(&str, &[&str])] = &[
    ("error", &[]),
    ("flags", &["error"]),
    ("shader_interface", &[]),
    ("scene", &["error", "flags"]),
    ("projection", &["scene"]),
    ("shadow", &["scene"]),
    ("shaders", &[]),
    ("gpu", &["error"]),
    ("reference", &["error", "scene", "shadow"]),
    ("bake", &["error", "scene", "reference"]),
    ("settings", &["error", "flags", "scene", "shader_interface"]),
    ("output", &["error", "scene", "settings"]),
    ("plan", &["error", "scene", "projection", "shadow", "shader_interface", "settings"]),
    ("gpu_scene", &["error", "scene", "projection", "shadow", "gpu", "reference", "plan", "shader_interface"]),
    ("passes", &["error", "scene", "shadow", "shaders", "gpu", "plan", "gpu_scene", "shader_interface"]),
    (
        "renderer",
        &["error", "scene", "projection", "shadow", "gpu", "settings", "output", "plan", "gpu_scene", "passes"],
    ),
    ("capture", &["error", "scene", "gpu", "settings", "output", "plan", "gpu_scene", "passes", "renderer"]),
    (
        "study",
        &[
            "error",
            "scene",
            "shadow",
            "gpu",
            "reference",
            "bake",
            "settings",
            "output",
            "plan",
            "gpu_scene",
            "passes",
            "renderer",
        ],
    ),
    ("bench", &["error", "flags", "scene", "gpu", "settings", "output", "plan", "renderer", "study"]),
    ("viewer", &["error", "flags", "scene", "gpu", "settings", "output", "plan", "renderer", "capture"]),
];

/// The crate's exported macros, with the module that defines each.
const MACROS: &[(&str, &str)] = &[("choice", "flags"), ("words_flag", "flags")];

/// The top-level module a file of src/ belongs to: `src/gpu/image.rs` and `src/gpu.rs` are
/// `gpu`; `bench_sweep.rs` is part of `bench`. None for the crate roots and the binary
/// (main.rs and cli/ use the library from outside, through `blinn::`).
fn module_of(relative: &Path) -> Option<String> {
    let first = relative.components().next()?.as_os_str().to_str()?;
    let name = first.strip_suffix(".rs").unwrap_or(first);
    match name {
        "lib" | "main" | "cli" => None,
        "bench_sweep" => Some("bench".into()),
        other => Some(other.into()),
    }
}

/// The text with `//` comments removed (doc comments name modules in prose).
fn without_comments(text: &str) -> String {
    text.lines().map(|line| line.split("//").next().unwrap_or("")).collect::<Vec<_>>().join("\n")
}

/// Every top-level module named by a `crate::` path in `text`.
fn crate_paths(text: &str) -> BTreeSet<String> {
    let code = without_comments(text);
    let mut found = BTreeSet::new();
    let mut rest = code.as_str();
    while let Some(at) = rest.find("crate::") {
        let before = rest[..at].chars().next_back();
        rest = &rest[at + "crate::".len()..];
        // `blinn_crate::` or `$crate::` are other paths.
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == '$') {
            continue;
        }
        if let Some(group) = rest.strip_prefix('{') {
            found.extend(group_heads(group));
        } else {
            let name = identifier(rest);
            // `crate::choice!` is a macro at the crate's root: a use of the module that
            // exports it.
            let is_macro = rest[name.len()..].starts_with('!');
            found.insert(match MACROS.iter().find(|(m, _)| is_macro && *m == name) {
                Some((_, module)) => module.to_string(),
                None => name,
            });
        }
    }
    found.retain(|m| !m.is_empty() && m != "self");
    // The crate root re-exports error's Error and Result.
    found.into_iter().map(|m| if m == "Error" || m == "Result" { "error".into() } else { m }).collect()
}

/// The first identifiers of the paths in a `{a::b, c, d::{e, f}}` group (from after `{`).
fn group_heads(group: &str) -> Vec<String> {
    let mut heads = Vec::new();
    let mut depth = 0;
    let mut at_start = true;
    for (i, c) in group.char_indices() {
        match c {
            '{' => depth += 1,
            '}' if depth == 0 => break,
            '}' => depth -= 1,
            ',' if depth == 0 => at_start = true,
            c if at_start && !c.is_whitespace() => {
                heads.push(identifier(&group[i..]));
                at_start = false;
            }
            _ => {}
        }
    }
    heads
}

fn identifier(s: &str) -> String {
    s.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect()
}

/// "FILE: MODULE uses TARGET" for every path that the table does not allow.
fn violations(files: &[(PathBuf, String)], layers: &[(&str, &[&str])]) -> Vec<String> {
    let mut out = Vec::new();
    for (path, text) in files {
        let Some(module) = module_of(path) else { continue };
        let Some((_, allowed)) = layers.iter().find(|(m, _)| *m == module) else {
            out.push(format!("{}: module {module} has no row in the layer table", path.display()));
            continue;
        };
        for target in crate_paths(text) {
            if target != module && !allowed.contains(&target.as_str()) {
                out.push(format!("{}: {module} uses {target}, which it may not", path.display()));
            }
        }
    }
    out
}

fn source_files(dir: &Path, root: &Path, out: &mut Vec<(PathBuf, String)>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir).expect("src/ is readable").flatten().map(|e| e.path()).collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            source_files(&path, root, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            let text = std::fs::read_to_string(&path).expect("source files are UTF-8");
            out.push((path.strip_prefix(root).expect("under src/").to_path_buf(), text));
        }
    }
}

#[test]
fn every_module_uses_only_the_layers_below_it() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    source_files(&root, &root, &mut files);
    assert!(files.len() > 50, "found only {} source files under {}", files.len(), root.display());
    let found = violations(&files, LAYERS);
    assert!(found.is_empty(), "forbidden imports:\n{}", found.join("\n"));
}

#[test]
fn the_table_is_layered_each_module_uses_only_rows_above_its_own() {
    for (i, (module, allowed)) in LAYERS.iter().enumerate() {
        for target in *allowed {
            let row = LAYERS.iter().position(|(m, _)| m == target);
            assert!(row.is_some_and(|r| r < i), "{module} may use {target}, which is not in a lower layer");
        }
    }
}

#[test]
fn the_checker_finds_a_forbidden_import_in_every_form() {
    let file = |path: &str, text: &str| vec![(PathBuf::from(path), text.to_string())];
    // A plain use, a grouped use, an inline path and a nested group, each upwards.
    let forbidden = [
        "use crate::plan::FramePlan;",
        "use crate::{error::Result, renderer::Renderer};",
        "fn f() { let _ = crate::passes::forward::CLEAR_COLOR; }",
        "use crate::{error::{Error, Result}, scene::{Scene, Camera}};",
    ];
    for text in forbidden {
        let found = violations(&file("gpu/image.rs", text), LAYERS);
        assert_eq!(found.len(), 1, "{text}: {found:?}");
        assert!(found[0].starts_with("gpu/image.rs: gpu uses "), "{found:?}");
    }
    // Downwards, to itself, in a comment, or another crate's path: allowed.
    let allowed = [
        "use crate::error::Result;",
        "use super::barriers::ImageUse; use crate::gpu::Image;",
        "// see crate::plan::FramePlan",
        "macro_rules! m { () => { $crate::plan::x } }",
    ];
    for text in allowed {
        assert_eq!(violations(&file("gpu/image.rs", text), LAYERS), Vec::<String>::new(), "{text}");
    }
    // A module without a row is reported, and the binary is outside the table.
    assert_eq!(violations(&file("newthing.rs", "use crate::error::Result;"), LAYERS).len(), 1);
    assert!(violations(&file("cli/render.rs", "use crate::cli::args;"), LAYERS).is_empty());
}

/// docs/architecture.md draws the same table: one row per module, in the same order, with
/// the same modules it may use.
#[test]
fn the_architecture_page_draws_the_same_table() {
    let page = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/architecture.md"))
        .expect("docs/architecture.md is readable");
    let rows: Vec<String> = page.lines().filter(|l| l.starts_with("| `")).map(str::to_string).collect();
    let want: Vec<String> = LAYERS
        .iter()
        .map(|(module, uses)| {
            let uses = if uses.is_empty() {
                "—".to_string()
            } else {
                uses.iter().map(|u| format!("`{u}`")).collect::<Vec<_>>().join(", ")
            };
            format!("| `{module}` | {uses} |")
        })
        .collect();
    let table: Vec<&String> =
        rows.iter().filter(|r| want.iter().any(|w| w.split(" | ").next() == r.split(" | ").next())).collect();
    assert_eq!(table, want.iter().collect::<Vec<_>>(), "the layer table in docs/architecture.md differs from LAYERS");
}

/// The module path of a file of src/: `scene/gltf/source.rs` is scene::gltf::source, and
/// `scene/gltf/mod.rs` scene::gltf.
fn module_path(relative: &Path) -> Vec<String> {
    let mut parts: Vec<String> = relative.iter().map(|p| p.to_string_lossy().into_owned()).collect();
    if let Some(last) = parts.pop() {
        let stem = last.strip_suffix(".rs").unwrap_or(&last).to_string();
        if stem != "mod" {
            parts.push(stem);
        }
    }
    parts
}

/// The text without `//` comments and without its unit tests (a trailing `#[cfg(test)]`
/// module may use what it likes).
fn code_of(text: &str) -> String {
    let code = without_comments(text);
    match code.find("#[cfg(test)]\nmod tests") {
        Some(at) => code[..at].to_string(),
        None => code,
    }
}

/// Every path named in `code` that starts with `crate::`, `super::`, `self::` or a child of
/// `module`, made absolute (`children`: the names of `module`'s own submodules). Groups
/// (`use super::{a, b::c}`) give one path each.
fn paths_in(code: &str, module: &[String], children: &[String]) -> Vec<Vec<String>> {
    let mut found = Vec::new();
    let bytes = code.as_bytes();
    let mut at = 0;
    while at < code.len() {
        let starts_word = at == 0
            || !(bytes[at - 1].is_ascii_alphanumeric()
                || bytes[at - 1] == b'_'
                || bytes[at - 1] == b':'
                || bytes[at - 1] == b'$');
        let rest = &code[at..];
        let head = identifier(rest);
        if !starts_word || head.is_empty() {
            at += rest.chars().next().map_or(1, char::len_utf8);
            continue;
        }
        let base: Option<Vec<String>> = match head.as_str() {
            "crate" => Some(Vec::new()),
            "super" => Some(module[..module.len().saturating_sub(1)].to_vec()),
            "self" => Some(module.to_vec()),
            child if children.iter().any(|c| c == child) => Some(module.to_vec()),
            _ => None,
        };
        let after = &rest[head.len()..];
        match base {
            Some(mut base) if after.starts_with("::") => {
                if !matches!(head.as_str(), "crate" | "super" | "self") {
                    base.push(head.clone());
                }
                found.extend(expand(base, &after[2..]));
            }
            _ => {}
        }
        at += head.len();
    }
    found
}

/// The paths `base::` + `tail` names: `a::b::C`, or each member of a `{...}` group.
fn expand(base: Vec<String>, tail: &str) -> Vec<Vec<String>> {
    let mut path = base;
    let mut rest = tail;
    loop {
        if let Some(group) = rest.strip_prefix('{') {
            let mut out = Vec::new();
            let mut depth = 0;
            let mut start = 0;
            for (i, c) in group.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' if depth == 0 => {
                        out.extend(expand(path.clone(), group[start..i].trim()));
                        return out;
                    }
                    '}' => depth -= 1,
                    ',' if depth == 0 => {
                        out.extend(expand(path.clone(), group[start..i].trim()));
                        start = i + 1;
                    }
                    _ => {}
                }
            }
            return out;
        }
        let name = identifier(rest.trim_start());
        if name.is_empty() || name == "self" {
            return vec![path];
        }
        path.push(name.clone());
        rest = &rest.trim_start()[name.len()..];
        match rest.strip_prefix("::") {
            Some(more) => rest = more,
            None => return vec![path],
        }
    }
}

/// Per file of `module` (by module path), the other files of `module` its code refers to: a
/// path resolves to the longest prefix of it that is a file, so `crate::scene::Scene` is
/// scene/mod.rs and `crate::scene::texture::ImageData` scene/texture.rs.
fn file_graph(
    files: &[(PathBuf, String)],
    module: &str,
) -> std::collections::BTreeMap<Vec<String>, BTreeSet<Vec<String>>> {
    let nodes: Vec<(Vec<String>, &String)> = files
        .iter()
        .map(|(path, text)| (module_path(path), text))
        .filter(|(m, _)| m.first().is_some_and(|first| first == module))
        .collect();
    let is_node = |p: &[String]| nodes.iter().any(|(m, _)| m == p);
    let mut graph = std::collections::BTreeMap::new();
    for (path, text) in &nodes {
        let children: Vec<String> = nodes
            .iter()
            .filter(|(m, _)| m.len() == path.len() + 1 && m.starts_with(path))
            .map(|(m, _)| m[path.len()].clone())
            .collect();
        let mut uses = BTreeSet::new();
        for named in paths_in(&code_of(text), path, &children) {
            if named.first().map(String::as_str) != Some(module) {
                continue;
            }
            if let Some(end) = (1..=named.len()).rev().find(|&n| is_node(&named[..n])) {
                if named[..end] != path[..] {
                    uses.insert(named[..end].to_vec());
                }
            }
        }
        graph.insert(path.clone(), uses);
    }
    graph
}

/// A circle of the graph, as the files around it, or None.
fn a_circle(graph: &std::collections::BTreeMap<Vec<String>, BTreeSet<Vec<String>>>) -> Option<Vec<String>> {
    fn visit(
        node: &Vec<String>,
        graph: &std::collections::BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
        stack: &mut Vec<Vec<String>>,
        done: &mut BTreeSet<Vec<String>>,
    ) -> Option<Vec<String>> {
        if let Some(at) = stack.iter().position(|n| n == node) {
            return Some(stack[at..].iter().chain([node]).map(|n| n.join("::")).collect());
        }
        if done.contains(node) {
            return None;
        }
        stack.push(node.clone());
        for next in graph.get(node).into_iter().flatten() {
            if let Some(circle) = visit(next, graph, stack, done) {
                return Some(circle);
            }
        }
        stack.pop();
        done.insert(node.clone());
        None
    }
    let mut done = BTreeSet::new();
    graph.keys().find_map(|node| visit(node, graph, &mut Vec::new(), &mut done))
}

/// The modules whose mod.rs and a file of theirs still use each other (the file the parent's
/// types, the parent the file's functions). The test fails when one of them loses its
/// circle, so that the list only shrinks.
const CIRCLES_LEFT: &[&str] = &["plan", "gpu_scene", "renderer", "capture"];

/// Inside a module too the files form layers: no file reaches itself through the files it
/// uses. (A circle means neither side can be read, tested or moved without the other.)
#[test]
fn no_module_has_a_circle_of_files_inside_it() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    source_files(&root, &root, &mut files);
    let mut circles = Vec::new();
    for (module, _) in LAYERS {
        match (a_circle(&file_graph(&files, module)), CIRCLES_LEFT.contains(module)) {
            (Some(circle), false) => circles.push(format!("{module}: {}", circle.join(" -> "))),
            (None, true) => circles.push(format!("{module} has no circle left: take it off CIRCLES_LEFT")),
            _ => {}
        }
    }
    assert!(circles.is_empty(), "circles of files:\n{}", circles.join("\n"));
}

#[test]
fn the_file_graph_follows_every_form_of_path_and_finds_a_circle() {
    let file = |path: &str, text: &str| (PathBuf::from(path), text.to_string());
    let files = vec![
        file("gpu/mod.rs", "pub mod a;\npub mod b;\npub mod c;\npub use a::A;\npub struct Root;"),
        file("gpu/a.rs", "use super::{b::B, c};\nfn f() { let _ = crate::gpu::Root; }"),
        file(
            "gpu/b.rs",
            "// use super::a;\nuse crate::error::Result;\n#[cfg(test)]\nmod tests { use super::super::a; }",
        ),
        file("gpu/c.rs", "fn g() -> crate::gpu::b::B { todo!() }"),
    ];
    let graph = file_graph(&files, "gpu");
    let names = |n: &str| -> Vec<String> {
        graph[&n.split("::").map(str::to_string).collect::<Vec<_>>()].iter().map(|p| p.join("::")).collect()
    };
    assert_eq!(names("gpu"), ["gpu::a"]);
    assert_eq!(names("gpu::a"), ["gpu", "gpu::b", "gpu::c"]);
    assert_eq!(names("gpu::b"), Vec::<String>::new(), "comments, other modules and tests are not uses");
    assert_eq!(names("gpu::c"), ["gpu::b"]);
    assert_eq!(a_circle(&graph), Some(vec!["gpu".into(), "gpu::a".into(), "gpu".into()]));
    let acyclic = vec![file("gpu/a.rs", "use super::b::B;"), file("gpu/b.rs", "")];
    assert_eq!(a_circle(&file_graph(&acyclic, "gpu")), None);
}

/// What counts as settings code: lines of src/settings/ that are not blank and not only a
/// comment, before any unit-test module. Options are fields with their `#[arg]` and enums
/// declared by `choice!`; past this size, decisions are creeping back in that belong to the
/// plan.
const SETTINGS_CODE_LINES: usize = 400;

#[test]
fn settings_stay_declarations_under_their_line_budget() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    source_files(&root.join("settings"), &root, &mut files);
    let lines: usize =
        files.iter().map(|(_, text)| code_of(text).lines().filter(|line| !line.trim().is_empty()).count()).sum();
    println!("src/settings/: {lines} lines of code in {} files", files.len());
    assert!(files.len() >= 2, "found {} files under src/settings/", files.len());
    assert!(lines < SETTINGS_CODE_LINES, "src/settings/ has {lines} lines of code, the budget {SETTINGS_CODE_LINES}");
}
