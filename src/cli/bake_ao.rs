//! `blinn bake-ao`: ambient occlusion ray-cast on the CPU into a copy of a glTF file.

use blinn::bake::{self, gltf_copy, BakeOptions, InstanceAo};
use blinn::scene::gltf::{self, LoadOptions};
use clap::Args;
use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args)]
pub struct BakeAoCommand {
    /// The glTF scene (.gltf or .glb) to bake.
    scene: PathBuf,
    /// The copy to write, always a .glb with everything embedded.
    #[arg(short, long, value_name = "OUT.glb")]
    output: PathBuf,
    /// Rays per texel or vertex: the error falls about as rays^-3/4 (docs/ambient-occlusion.md).
    #[arg(long, default_value_t = 64, value_parser = clap::value_parser!(u32).range(1..=65536))]
    rays: u32,
    /// How far a ray looks for an occluder, in scene units [default: a tenth of the scene's
    /// bounding-box diagonal]. 0 sees nothing: AO 1 everywhere.
    #[arg(long, value_name = "D")]
    distance: Option<f64>,
    /// Side of each baked texture in texels.
    #[arg(long, default_value_t = 256, value_parser = clap::value_parser!(u32).range(1..=4096))]
    size: u32,
    /// The rays' jitter: the same seed gives a bit-identical file.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Worker threads [default: one per CPU core].
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// Which scene of the file (--scene N), as for render.
    #[arg(long = "scene", value_name = "N")]
    scene_index: Option<usize>,
}

pub const AFTER_HELP: &str = "Examples:\n  blinn bake-ao model.glb -o model-ao.glb\n  blinn bake-ao model.gltf -o model-ao.glb --rays 256 --distance 0.5 --size 512\n\nEach primitive's AO goes into an occlusion texture through the first UV set (TEXCOORD_0,\nthen TEXCOORD_1) that maps it one to one, and otherwise into a per-vertex _AO attribute.";

fn usage(message: String) -> anyhow::Error {
    blinn::Error::Usage(message).into()
}

pub fn run(cmd: BakeAoCommand) -> anyhow::Result<ExitCode> {
    let name = cmd.scene.display().to_string();
    if name.starts_with("builtin:") {
        return Err(usage(format!(
            "bake-ao writes into a copy of a glTF file, and {name} has none; `blinn study ao` bakes the built-in scenes in memory"
        )));
    }
    if cmd.output.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() != Some("glb") {
        return Err(usage(format!("-o {}: the copy is written as GLB; name it .glb", cmd.output.display())));
    }
    if let Some(d) = cmd.distance.filter(|d| !d.is_finite() || *d < 0.0) {
        return Err(usage(format!("--distance {d}: must be a finite distance, 0 or more")));
    }
    if !cmd.scene.exists() {
        return Err(blinn::Error::bad_input(&cmd.scene, "no such file").into());
    }
    // An output that does not exist yet cannot be the input.
    let same_file =
        cmd.output.exists() && std::fs::canonicalize(&cmd.output).ok() == std::fs::canonicalize(&cmd.scene).ok();
    if same_file {
        return Err(usage(format!("-o {}: that is the input; the bake writes a copy", cmd.output.display())));
    }
    let loaded = gltf::load(&cmd.scene, &LoadOptions { scene: cmd.scene_index, ..LoadOptions::default() })?;
    let scene = loaded.scene;
    let options =
        BakeOptions { rays: cmd.rays, distance: cmd.distance, size: cmd.size, seed: cmd.seed, threads: cmd.threads };
    let terminal = std::io::stderr().is_terminal();
    let mut progress = |done: usize, total: usize| {
        if terminal {
            let percent = (done * 100).checked_div(total).unwrap_or(100);
            let filled = percent / 4;
            eprint!("\rbake-ao: [{}{}] {percent:3}% of {total} points", "#".repeat(filled), ".".repeat(25 - filled));
            let _ = std::io::stderr().flush();
        }
    };
    let result = bake::bake(&scene, &options, &mut progress);
    if terminal {
        eprintln!();
    }
    let (glb, report) = gltf_copy::bake_into_copy(&cmd.scene, &scene.sources, &result)?;
    // Written beside the target and renamed: a failure leaves no half-written file.
    let partial = cmd.output.with_extension(format!("glb.partial-{}", std::process::id()));
    std::fs::write(&partial, &glb).map_err(|e| blinn::Error::io(&partial, e))?;
    std::fs::rename(&partial, &cmd.output).map_err(|e| blinn::Error::io(&cmd.output, e))?;
    for (baked, source) in result.instances.iter().zip(&scene.sources) {
        let mesh = &scene.meshes[scene.instances[baked.instance].mesh];
        let what =
            format!("nodes[{}] meshes[{}].primitives[{}] ({})", source.node, source.mesh, source.primitive, mesh.name);
        match &baked.ao {
            InstanceAo::Texture { uv_set, size, .. } => {
                say!("{what}: occlusion texture {size}x{size} through TEXCOORD_{uv_set}");
            }
            InstanceAo::Vertex { values, why } => say!("{what}: _AO on {} vertices: {why}", values.len()),
        }
        for note in &baked.notes {
            say!("  {note}");
        }
    }
    for warning in loaded.warnings.iter().chain(&report.warnings) {
        eprintln!("blinn: warning: {name}: {warning}");
    }
    say!(
        "baked {} points x {} rays within distance {:.4} in {:.2} s; wrote {}",
        result.points,
        result.rays,
        result.distance,
        result.seconds,
        cmd.output.display()
    );
    Ok(ExitCode::SUCCESS)
}
