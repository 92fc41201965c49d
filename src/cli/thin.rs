//! `thinmap thin IN OUT.pgm [--bench N]`: the free space of an image or a map_server map thinned
//! to its skeleton.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use anyhow::Context;
use thinmap::geom::{CellState, RasterFrame};
use thinmap::grid::prepare_for_thinning;
use thinmap::io::graph_geojson::graph_geojson;
use thinmap::io::graph_json::GraphJson;
use thinmap::io::map_server::{is_map_server_yaml, load_map_server};
use thinmap::io::{pgm, write_atomically};
use thinmap::mapping::HoleSettings;
use thinmap::thinning::Thinner;
use thinmap::topology::{extract_graph, ClearanceMap};

/// Cells at or above this grey level (0-255 scale) are free, the foreground that is thinned.
const FREE_THRESHOLD: u8 = 128;

#[derive(Debug, clap::Args)]
pub struct ThinArgs {
    /// Input: a PGM image (P5 or P2; cells ≥ 128 are free) or a map_server YAML (its free
    /// cells, by its thresholds, e.g. the `map.yaml` a run or replay writes).
    input: PathBuf,
    /// Output image, P5: 255 for skeleton cells, 0 else.
    output: PathBuf,
    /// Thin a map_server map's free space as it is: no stage. By default its holes are
    /// closed as a run's are (`mapping.holes` defaults), so a run's map.yaml gives the run's
    /// batch skeleton. A PGM image is always thinned as it is.
    #[arg(long)]
    raw: bool,
    /// Also run the optional `open_free_space` stage first: free space narrower than M metres
    /// is taken out (0.3 takes out gaps of one and two 10 cm cells), as a run with
    /// `mapping: (holes: (open_free_space_m: Some(M)))` does, whose map.yaml then gives its
    /// batch skeleton.
    #[arg(long, value_name = "M", value_parser = opening_m, conflicts_with = "raw")]
    open_free_space: Option<f64>,
    /// Also write the skeleton's graph as a nav2 Route Server graph (GeoJSON) here, clearance
    /// measured to the cells that are not free (a map_server map: to its occupied cells).
    #[arg(long, value_name = "FILE")]
    geojson: Option<PathBuf>,
    /// Also thin N times in-process and print `thinning_median_ms=X`, the median time of the
    /// thinning alone (no file I/O).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
    bench: Option<u32>,
}

/// `--open-free-space`: a width in (0, 10] metres; that it is three cells of the map or more
/// is checked once the map is read ([`stage_limits`]).
pub(super) fn opening_m(text: &str) -> Result<f64, String> {
    let most = HoleSettings::OPEN_FREE_SPACE_MAX_M;
    (text.trim().parse::<f64>().ok())
        .filter(|m| *m > 0.0 && *m <= most)
        .ok_or_else(|| format!("{text:?}: expected a width in (0, {most}] metres"))
}

/// The stages a run's defaults give a map of `cell_m` cells, with `--open-free-space` where
/// given: at least three cells, else the square is one cell and would open nothing.
pub(super) fn stage_limits(
    open_free_space: Option<f64>,
    cell_m: f64,
) -> anyhow::Result<thinmap::grid::HoleLimits> {
    if let Some(width) = open_free_space {
        anyhow::ensure!(
            HoleSettings::open_free_space_range(cell_m).contains(&width),
            "--open-free-space {width}: expected at least three cells of this map ({} m)",
            (3.0 * cell_m * 1e6).round() / 1e6
        );
    }
    let settings = HoleSettings {
        open_free_space_m: open_free_space,
        ..HoleSettings::default()
    };
    Ok(settings.limits(cell_m))
}

pub fn run(args: ThinArgs) -> anyhow::Result<ExitCode> {
    if args.open_free_space.is_some() && !is_map_server_yaml(&args.input) {
        anyhow::bail!(
            "{}: --open-free-space is a stage of a map_server map's free space; a PGM image is \
             thinned as it is",
            args.input.display()
        );
    }
    let (free, frame, occupied) = if is_map_server_yaml(&args.input) {
        let map = load_map_server(&args.input)?;
        let mut free = map.grid_of(CellState::Free);
        let occupied = map.grid_of(CellState::Occupied);
        if !args.raw {
            let limits = stage_limits(args.open_free_space, map.frame.resolution_m)?;
            prepare_for_thinning(&mut free, &occupied, limits);
        }
        (free, map.frame, occupied)
    } else {
        let free = pgm::read_pgm(&args.input)?.threshold(FREE_THRESHOLD);
        let mut occupied = free.clone();
        occupied.invert();
        let frame = RasterFrame {
            width: free.width(),
            height: free.height(),
            resolution_m: 1.0,
            origin_m: [0.0, 0.0],
        };
        (free, frame, occupied)
    };
    let mut thinner = Thinner::new();
    let mut skeleton = free.clone();
    thinner.thin_in_place(&mut skeleton);

    if let Some(runs) = args.bench {
        let mut grid = free.clone();
        let mut times_ms: Vec<f64> = (0..runs)
            .map(|_| {
                grid.clone_from(&free);
                let start = Instant::now();
                thinner.thin_in_place(&mut grid);
                start.elapsed().as_secs_f64() * 1e3
            })
            .collect();
        times_ms.sort_by(f64::total_cmp);
        let median_ms = times_ms[times_ms.len() / 2];
        say!("thinning_median_ms={median_ms:.3}");
    }

    write_atomically(&args.output, &pgm::encode_bitgrid(&skeleton))
        .with_context(|| format!("{}: cannot write the skeleton", args.output.display()))?;
    if let Some(path) = &args.geojson {
        let clearance = ClearanceMap::from_obstacles(&occupied, frame.resolution_m);
        let graph = extract_graph(&skeleton, &frame, &clearance);
        write_atomically(
            path,
            graph_geojson(&GraphJson::from_graph(&graph)).as_bytes(),
        )
        .with_context(|| format!("{}: cannot write the graph", path.display()))?;
    }
    Ok(ExitCode::SUCCESS)
}
