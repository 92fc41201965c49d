//! `thinmap gen-world --seed N [--size WxH] [--rooms K] [...] --out FILE.ron`: a procedural
//! office floor as a world file, with `FILE.scenario.ron` (a tour through every room, runnable
//! with `thinmap run`) and `FILE.plan.json` (the generator's truth) next to it.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{bail, Context};
use thinmap::gen::{FloorPlan, GenSettings, GenSpec};

#[derive(Debug, clap::Args)]
pub struct GenWorldArgs {
    /// Seed of the floor: the same seed and options give the same files, byte for byte.
    #[arg(long)]
    seed: u64,
    /// Floor size in metres, WIDTHxHEIGHT, each in [12, 500].
    #[arg(long, default_value = "40x30", value_parser = parse_size)]
    size: (f64, f64),
    /// Number of rooms (default: as many as fit at about 5 m wide).
    #[arg(long)]
    rooms: Option<usize>,
    /// Corridor width between wall centre lines, metres, in [1.5, 5].
    #[arg(long, default_value_t = 2.0)]
    corridor_width: f64,
    /// Door width, metres, in [0.8, 2].
    #[arg(long, default_value_t = 1.0)]
    door_width: f64,
    /// Depths the indents are drawn from, metres, comma-separated, each in [0.05, 1];
    /// `none` for no indents.
    #[arg(long, default_value = "0.1,0.2,0.3,0.5,0.8", value_parser = parse_depths)]
    indent_depths: Depths,
    /// Mean spacing of indents along a room's corridor wall, metres, in [1, 1000].
    #[arg(long, default_value_t = 6.0)]
    indent_spacing: f64,
    /// Leave the rooms empty: no furniture, no pillars.
    #[arg(long)]
    no_furniture: bool,
    /// The world file to write (.ron); never overwritten, nor are its companions.
    #[arg(long)]
    out: PathBuf,
}

/// A list of depths as clap hands it over (a `Vec` would be read as repeated values).
#[derive(Clone, Debug)]
struct Depths(Vec<f64>);

fn parse_size(text: &str) -> Result<(f64, f64), String> {
    let bad = || format!("`{text}` is not a size, expected WIDTHxHEIGHT in metres, e.g. 40x30");
    let (w, h) = text.split_once(['x', 'X']).ok_or_else(bad)?;
    let w: f64 = w.trim().parse().map_err(|_| bad())?;
    let h: f64 = h.trim().parse().map_err(|_| bad())?;
    Ok((w, h))
}

fn parse_depths(text: &str) -> Result<Depths, String> {
    if text.trim() == "none" {
        return Ok(Depths(Vec::new()));
    }
    text.split(',')
        .map(|d| {
            d.trim().parse::<f64>().map_err(|_| {
                format!("`{d}` is not a depth, expected metres, e.g. 0.1,0.3,0.5, or `none`")
            })
        })
        .collect::<Result<Vec<f64>, String>>()
        .map(Depths)
}

/// `FILE.ron` → `FILE.<suffix>`.
fn companion(out: &Path, suffix: &str) -> PathBuf {
    let stem = out
        .file_stem()
        .map_or_else(|| "world".to_owned(), |s| s.to_string_lossy().into_owned());
    out.with_file_name(format!("{stem}.{suffix}"))
}

/// Writes through a temporary file and a hard link, which fails if `path` exists: a file
/// appearing meanwhile is not overwritten, and no half-written file is ever seen.
fn write_new(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let name = path
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    let tmp = path.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
    let result = (|| -> std::io::Result<()> {
        let mut file = fs::File::create(&tmp)?;
        file.write_all(bytes)?;
        file.sync_all()?;
        fs::hard_link(&tmp, path)
    })();
    let _ = fs::remove_file(&tmp);
    result.with_context(|| format!("{}: cannot write", path.display()))
}

pub fn run(args: GenWorldArgs) -> anyhow::Result<ExitCode> {
    if args.out.extension().and_then(|e| e.to_str()) != Some("ron") {
        bail!(
            "{}: `--out` must name a .ron world file",
            args.out.display()
        );
    }
    let scenario_path = companion(&args.out, "scenario.ron");
    let plan_path = companion(&args.out, "plan.json");
    for path in [&args.out, &scenario_path, &plan_path] {
        if path.exists() {
            bail!(
                "{}: already exists, expected a new file (nothing was written)",
                path.display()
            );
        }
    }
    let spec = GenSpec {
        size_m: args.size,
        rooms: args.rooms,
        corridor_width_m: args.corridor_width,
        door_width_m: args.door_width,
        indent_depths_m: args.indent_depths.0.clone(),
        indent_spacing_m: args.indent_spacing,
        furniture: !args.no_furniture,
    };
    let settings = GenSettings::try_from(&spec).context("gen-world")?;
    let plan = FloorPlan::generate(&settings, args.seed).context("gen-world")?;
    let depths: Vec<String> = spec.indent_depths_m.iter().map(|d| d.to_string()).collect();
    let header = vec![format!(
        "thinmap gen-world --seed {} --size {}x{}{} --corridor-width {} --door-width {} \
         --indent-depths {} --indent-spacing {}{}",
        args.seed,
        spec.size_m.0,
        spec.size_m.1,
        spec.rooms.map_or_else(String::new, |k| format!(" --rooms {k}")),
        spec.corridor_width_m,
        spec.door_width_m,
        if depths.is_empty() { "none".into() } else { depths.join(",") },
        spec.indent_spacing_m,
        if spec.furniture { "" } else { " --no-furniture" }
    ), format!(
        "{} rooms, {} doors, {} indents, {} corridors, {} junctions, {} pieces of furniture, {} pillars; truth in {}",
        plan.rooms.len(),
        plan.doors.len(),
        plan.indents.len(),
        plan.corridors.len(),
        plan.junctions.len(),
        plan.furniture.len(),
        plan.pillars.len(),
        plan_path.file_name().map_or_else(String::new, |n| n.to_string_lossy().into_owned()),
    )];
    let world_name = args
        .out
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    let plan_json = serde_json::to_string_pretty(&plan).context("gen-world: plan as JSON")?;
    write_new(&args.out, plan.world_ron(&header).as_bytes())?;
    write_new(
        &scenario_path,
        plan.scenario_ron(&world_name, &header).as_bytes(),
    )?;
    write_new(&plan_path, (plan_json + "\n").as_bytes())?;
    say!(
        "wrote {} ({}), {} ({} waypoints, {:.0} m, {} s) and {}",
        args.out.display(),
        header[1].split(';').next().unwrap_or(""),
        scenario_path.display(),
        plan.tour_m.len(),
        plan.tour_length_m(),
        plan.tour_duration_s(),
        plan_path.display()
    );
    Ok(ExitCode::SUCCESS)
}
