//! `blinn study`: what accuracy costs in time, as tables and plots in a folder.

use super::args::DeviceArgs;
use super::validation_verdict;
use blinn::gpu::Context;
use blinn::scene::environment::Environment;
use blinn::scene::gltf::{self, LoadOptions};
use blinn::scene::{builtin, Scene};
use blinn::study;
use blinn::study::report::{self, PlotSpec, Table};
use clap::{Args, ValueEnum};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// The environment study's lat-long map when no --env is given; its rows are named "garden".
const GARDEN: &str = "assets/env/chinese_garden_1k.hdr";

#[derive(Args)]
pub struct StudyCommand {
    /// Which study: filtering (every --filter, and bilinear at --spp 4-64, on builtin:checkerboard and a glTF scene),
    /// shading (flat/Gouraud/Phong against tessellation), shadows (shadow-map resolution x
    /// filter, a depth-bias sweep, d16 against d32 and PCSS's grids and reach, on builtin:shadows), environment (cube face size against the
    /// lat-long map, on builtin:mirror's sky and the --env map), savings (every built-in
    /// scene's frame time with its own plan and with --force-all), surface (bump, normal map
    /// and displacement at tessellation levels 1-64 and auto, against the f64 displaced
    /// sphere; with a side-by-side picture), noise (solid-texture octaves with --noise-aa
    /// off and clamp against a 256-sample truth), ao (off, baked maps at 4-256 rays and SSAO
    /// rays x radius x resolution on builtin:ao against the f64 AO of every pixel), volume
    /// (step x opacity correction x skipping x sampling, and lit, on builtin:volume against the f64
    /// march at 1/16 voxel, in a square of the smaller side), normals (--normals plain, area
    /// and angle on spheres, against the analytic normal and f64 shading), hdr-format (the
    /// colour target's precision against f64 shading), mips (--mips blit and cpu against the
    /// f64 box-filtered chain), reflection (the reflection-blur rule against alternatives on
    /// builtin:mirror's spheres, against the f64 lobe average), or all (every study, and
    /// pareto.svg/.png: every study's error against time in one picture).
    #[arg(value_enum)]
    which: StudyKind,
    /// Folder for the tables and plots (created if missing).
    #[arg(short, long, default_value = "study")]
    output: PathBuf,
    /// The studies' image size.
    #[arg(long, default_value_t = 320, value_parser = blinn::flags::in_range::<1, { blinn::settings::MAX_DIMENSION }>())]
    width: u32,
    #[arg(long, default_value_t = 180, value_parser = blinn::flags::in_range::<1, { blinn::settings::MAX_DIMENSION }>())]
    height: u32,
    /// The glTF scene of the filtering study.
    #[arg(long, default_value = "assets/gltf-samples/DamagedHelmet/glTF/DamagedHelmet.gltf")]
    gltf: PathBuf,
    /// The lat-long environment (.hdr or .exr) of the environment study, besides
    /// builtin:mirror's sky; its rows are named after the file (garden for the default).
    #[arg(long, value_name = "FILE", default_value = GARDEN)]
    env: PathBuf,
    #[command(flatten)]
    device: DeviceArgs,
}

/// The studies: blinn::study has a module for each, and no type naming them.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum StudyKind {
    Filtering,
    Shading,
    Shadows,
    Environment,
    Savings,
    Surface,
    Noise,
    Ao,
    Volume,
    Normals,
    HdrFormat,
    Mips,
    Reflection,
    All,
}

impl StudyKind {
    fn includes(self, study: StudyKind) -> bool {
        self == study || self == StudyKind::All
    }
}

pub fn run(args: StudyCommand) -> anyhow::Result<ExitCode> {
    let (width, height) = (args.width, args.height);
    // Every input is read before the folder is made, so that a bad one creates nothing.
    let gltf_scene = if args.which.includes(StudyKind::Filtering) { Some(load_gltf(&args.gltf)?) } else { None };
    let env = if args.which.includes(StudyKind::Environment) { Some(load_env(&args.env)?) } else { None };
    report::ensure_folder(&args.output)?;
    let ctx = Context::new(&args.device.context_options())?;
    let machine = study::machine_description(ctx.info());
    let mut written = Vec::new();
    // Every study's table, for the Pareto picture of `all`.
    let mut tables: Vec<(String, Table, PlotSpec)> = Vec::new();
    let started = std::time::Instant::now();
    let mut write = |stem: &str, table: &Table, plot: &PlotSpec| -> anyhow::Result<()> {
        say!("{}", report::to_markdown(table, &machine));
        written.extend(report::write_all(&args.output, stem, table, plot, &machine)?);
        study::timing::step(&format!("study {stem} done after {:.0} s", started.elapsed().as_secs_f64()));
        tables.push((stem.to_string(), table.clone(), plot.clone()));
        Ok(())
    };
    if let Some(gltf_scene) = gltf_scene {
        let stem = args.gltf.file_stem().map_or("gltf".into(), |s| s.to_string_lossy().to_lowercase());
        for (name, scene) in [("checkerboard", builtin::checkerboard_scene()), (stem.as_str(), gltf_scene)] {
            let table = study::filtering::study_scene(&ctx, name, &scene, width, height)?;
            write(&format!("filtering-{name}"), &table, &study::filtering::plot(name))?;
        }
    }
    if args.which.includes(StudyKind::Shading) {
        write("shading", &study::shading::study(&ctx, width, height)?, &study::shading::plot())?;
    }
    if let Some(env) = env {
        let sources = [("sky".to_string(), builtin::mirror_environment()), env];
        let table = study::environment::study(&ctx, &sources, width, height)?;
        write("environment", &table, &study::environment::plot())?;
    }
    if args.which.includes(StudyKind::Savings) {
        write("savings", &study::savings::study(&ctx, width, height)?, &study::savings::plot())?;
    }
    if args.which.includes(StudyKind::Shadows) {
        write("shadows", &study::shadows::study(&ctx, width, height)?, &study::shadows::plot())?;
    }
    if args.which.includes(StudyKind::Noise) {
        write("noise", &study::noise::study(&ctx, width, height)?, &study::noise::plot())?;
    }
    if args.which.includes(StudyKind::Ao) {
        write("ao", &study::ao::study(&ctx, width, height)?, &study::ao::plot())?;
    }
    if args.which.includes(StudyKind::Volume) {
        // A square frame: the volume's box is.
        write("volume", &study::volume::study(&ctx, width.min(height))?, &study::volume::plot())?;
    }
    if args.which.includes(StudyKind::Normals) {
        write("normals", &study::normals::study(&ctx, width, height)?, &study::normals::plot())?;
    }
    if args.which.includes(StudyKind::HdrFormat) {
        write("hdr-format", &study::hdr_format::study(&ctx, width, height)?, &study::hdr_format::plot())?;
    }
    if args.which.includes(StudyKind::Mips) {
        write("mips", &study::mips::study(&ctx)?, &study::mips::plot())?;
    }
    if args.which.includes(StudyKind::Reflection) {
        write("reflection", &study::reflection::study(&ctx, width, height)?, &study::reflection::plot())?;
    }
    if args.which.includes(StudyKind::Surface) {
        write("surface", &study::surface::study(&ctx, width, height)?, &study::surface::plot())?;
        let (rgba, w, h) = study::surface::side_by_side(&ctx, width, height)?;
        let png =
            blinn::output::encode(&rgba, w, h, blinn::output::OutputFormat::Png, 0.0, blinn::settings::Tonemap::None)?;
        let path = args.output.join("surface-side-by-side.png");
        blinn::output::write_atomically(&path, &png)?;
        written.push(path);
    }
    if args.which == StudyKind::All {
        // Savings has no error to plot: it compares two frame times.
        let points: Vec<_> = tables
            .iter()
            .filter(|(stem, _, _)| stem != "savings")
            .map(|(stem, table, plot)| study::pareto::StudyPoints { name: stem, table, plot })
            .collect();
        written.extend(study::pareto::write(&args.output, &points)?);
    }
    for path in &written {
        say!("wrote {}", path.display());
    }
    Ok(validation_verdict(ctx, ()))
}

/// `--gltf`: the filtering study's scene.
fn load_gltf(path: &Path) -> blinn::Result<Scene> {
    if !path.exists() {
        return Err(blinn::Error::bad_input(path, "no such file (give another with --gltf)"));
    }
    Ok(gltf::load(path, &LoadOptions::default())?.scene)
}

/// `--env`: the environment study's second map, with the name of its rows.
fn load_env(path: &Path) -> blinn::Result<(String, Environment)> {
    if !path.exists() {
        return Err(blinn::Error::bad_input(path, "no such file (give another with --env)"));
    }
    let (env, _) = blinn::scene::environment_files::load(path)?;
    let name = if path == Path::new(GARDEN) {
        "garden".to_string()
    } else {
        path.file_stem().map_or("env".into(), |s| s.to_string_lossy().to_lowercase())
    };
    Ok((name, env))
}
