//! `thinmap study navigation [--out DIR]`: routes on every graph of every map, against grid A*
//! and Theta* (navigation.md, navigation.csv).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;
use thinmap::gen::{FloorPlan, GenSettings, GenSpec};
use thinmap::io::map_server::is_map_server_yaml;
use thinmap::navigation::PIONEER_RADIUS_M;
use thinmap::study::{
    log_case, map_server_case, navigation_csv, navigation_markdown, run_navigation_study,
    world_case, world_case_of, MapKind, NavigationCase, NavigationStudy,
};

use thinmap::ron_file::RonFile;
use thinmap::world::World;

use super::out_dir::OutDir;

/// The world files the study rasterizes without any --world.
const DEFAULT_WORLDS: [&str; 6] = [
    "office",
    "large_floor",
    "t_junction",
    "occlusion",
    "dynamic_door",
    "rect_room",
];

#[derive(Debug, clap::Args)]
pub struct NavigationArgs {
    /// Output folder for navigation.md and navigation.csv (default: out/study_navigation).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Start/goal pairs per map (default: 500).
    #[arg(long, default_value_t = 500, value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
    pairs: u64,
    /// The robot's radius, metres (default: 0.25, a Pioneer 2 DX).
    #[arg(long, value_name = "M", default_value_t = PIONEER_RADIUS_M, value_parser = super::study::positive_m)]
    robot_radius: f64,
    /// The pairs' seed (default: 1).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// A world file to rasterize at 0.1 m (repeatable; default: worlds/office.ron,
    /// large_floor, t_junction, occlusion, dynamic_door and rect_room).
    #[arg(long = "world", value_name = "FILE.ron")]
    worlds: Vec<PathBuf>,
    /// Seeds of `gen-world` floors at its default settings (default: 1,2; `none` for none).
    #[arg(long, value_delimiter = ',', default_value = "1,2")]
    generated: Vec<String>,
    /// A real map: a map_server YAML, or a CARMEN log mapped at its logged poses (repeatable;
    /// default: tb3_sandbox.yaml and the corrected Intel and fr079 logs under --shared).
    #[arg(long = "map", value_name = "FILE")]
    maps: Vec<PathBuf>,
    /// Where the shared data sits, for the default maps (default: ../shared).
    #[arg(long, value_name = "DIR", default_value = "../shared")]
    shared: PathBuf,
}

pub fn run(args: NavigationArgs) -> anyhow::Result<ExitCode> {
    let worlds = if args.worlds.is_empty() {
        (DEFAULT_WORLDS.iter())
            .map(|w| Path::new("worlds").join(format!("{w}.ron")))
            .collect()
    } else {
        args.worlds.clone()
    };
    let maps = if args.maps.is_empty() {
        let data = args.shared.join("data");
        vec![
            data.join("tb3_sandbox.yaml"),
            data.join("intel/intel-corrected.log.gz"),
            data.join("fr079/freiburg-079-corrected.log.gz"),
        ]
    } else {
        args.maps.clone()
    };
    let mut cases = Vec::new();
    for world in &worlds {
        cases.push(world_case(world, 0.1)?);
    }
    for seed in args.generated.iter().filter(|s| s.as_str() != "none") {
        let seed: u64 = (seed.trim().parse())
            .with_context(|| format!("--generated {seed:?}: expected seeds like 1,2 or none"))?;
        cases.push(generated_case(seed)?);
    }
    for map in &maps {
        cases.push(match is_map_server_yaml(map) {
            true => map_server_case(map)?,
            false => log_case(map)?,
        });
    }
    let study = NavigationStudy {
        cases,
        pairs: args.pairs as usize,
        radius_m: args.robot_radius,
        seed: args.seed,
    };
    let out = OutDir::prepare(
        &args
            .out
            .unwrap_or_else(|| PathBuf::from("out").join("study_navigation")),
    )?;
    let rows = run_navigation_study(&study).context("navigation study")?;
    let table = navigation_markdown(&rows, &study);
    out.write("navigation.md", table.as_bytes())?;
    out.write("navigation.csv", navigation_csv(&rows).as_bytes())?;
    print!("{table}");
    say!("wrote {}", out.path().display());
    Ok(ExitCode::SUCCESS)
}

/// `thinmap gen-world --seed SEED` at its default settings, rasterized at 0.1 m.
fn generated_case(seed: u64) -> anyhow::Result<NavigationCase> {
    let settings = GenSettings::try_from(&GenSpec::default()).context("gen-world")?;
    let plan = FloorPlan::generate(&settings, seed).context("gen-world")?;
    let path = PathBuf::from(format!("gen-world --seed {seed}"));
    let file = RonFile::from_text(&path, plan.world_ron(&[]));
    let world = World::from_spec(&file.parse(&ron::Options::default())?, &path)?;
    let name = format!("gen_seed{seed}");
    Ok(world_case_of(&name, MapKind::Generated, &world, 0.1))
}
