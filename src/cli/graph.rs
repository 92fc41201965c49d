use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use thinmap::geom::{CellState, RasterFrame};
use thinmap::grid::prepare_for_thinning;
use thinmap::io::graph_geojson::graph_geojson;
use thinmap::io::graph_json::GraphJson;
use thinmap::io::map_server::{is_map_server_yaml, load_map_server};
use thinmap::io::{pgm, write_atomically};
use thinmap::render::{graph_figure, graph_svg, FigureLimits};
use thinmap::thinning::BitGrid;
use thinmap::topology::{graph_of_free_space, NodeKind};

#[derive(Debug, clap::Args)]
pub struct GraphArgs {
    /// The map: a PGM image (cells ≥ 128 are free, the rest occupied; origin 0, 0) or a
    /// map_server YAML (its resolution, origin and thresholds; only free cells are thinned,
    /// only occupied cells limit clearance).
    map: PathBuf,
    /// Where to write the graph (graph.json format).
    #[arg(long)]
    json: PathBuf,
    /// Also write the graph as a nav2 Route Server graph (GeoJSON) here.
    #[arg(long)]
    geojson: Option<PathBuf>,
    /// Also draw the map and the graph as SVG here.
    #[arg(long)]
    svg: Option<PathBuf>,
    /// Also draw the map and the graph as PNG here.
    #[arg(long)]
    png: Option<PathBuf>,
    /// Cell size of a PGM map in metres (default: 1). A YAML map has its own.
    #[arg(long, value_name = "M")]
    resolution: Option<f64>,
    /// Thin a map_server map's free space as it is: no stage. By default its holes are
    /// closed as a run's are (`mapping.holes` defaults), so a run's map.yaml gives the run's
    /// batch graph. A PGM image is always thinned as it is.
    #[arg(long)]
    raw: bool,
    /// Also run the optional `open_free_space` stage first: free space narrower than M metres
    /// is taken out (0.3 takes out gaps of one and two 10 cm cells), as a run with
    /// `mapping: (holes: (open_free_space_m: Some(M)))` does, whose map.yaml then gives its
    /// batch graph.
    #[arg(long, value_name = "M", value_parser = super::thin::opening_m, conflicts_with = "raw")]
    open_free_space: Option<f64>,
}

pub fn run(args: GraphArgs) -> anyhow::Result<ExitCode> {
    if args.open_free_space.is_some() && !is_map_server_yaml(&args.map) {
        anyhow::bail!(
            "{}: --open-free-space is a stage of a map_server map's free space; a PGM image is \
             thinned as it is",
            args.map.display()
        );
    }
    let (frame, cells) = read_map(&args)?;
    let grid = |state: CellState| {
        BitGrid::from_fn(frame.width, frame.height, |c, r| {
            cells[r * frame.width + c] == state
        })
    };
    let (mut free, occupied) = (grid(CellState::Free), grid(CellState::Occupied));
    if is_map_server_yaml(&args.map) && !args.raw {
        let limits = super::thin::stage_limits(args.open_free_space, frame.resolution_m)?;
        prepare_for_thinning(&mut free, &occupied, limits);
    }
    let result = graph_of_free_space(&free, &occupied, &frame);
    let graph = &result.graph;
    let json = GraphJson::from_graph(graph).to_json_string();
    write_atomically(&args.json, json.as_bytes())
        .with_context(|| format!("cannot write {}", args.json.display()))?;
    if let Some(path) = &args.geojson {
        let text = graph_geojson(&GraphJson::from_graph(graph));
        write_atomically(path, text.as_bytes())
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    if let Some(svg_path) = &args.svg {
        let svg = graph_svg(&frame, &cells, graph)?;
        write_atomically(svg_path, svg.as_bytes())
            .with_context(|| format!("cannot write {}", svg_path.display()))?;
    }
    if let Some(png_path) = &args.png {
        let png = graph_figure(&frame, &cells, graph).to_png(&FigureLimits::default())?;
        write_atomically(png_path, &png)
            .with_context(|| format!("cannot write {}", png_path.display()))?;
    }
    say!(
        "{} nodes ({} junctions, {} ends, {} isolated, {} rings), {} edges, cycle rank {}",
        graph.nodes.len(),
        graph.count_kind(NodeKind::Junction),
        graph.count_kind(NodeKind::End),
        graph.count_kind(NodeKind::Isolated),
        graph.count_kind(NodeKind::Ring),
        graph.edges.len(),
        graph.cycle_rank()
    );
    Ok(ExitCode::SUCCESS)
}

/// The map's frame and cell states, from a map_server YAML or a PGM.
fn read_map(args: &GraphArgs) -> anyhow::Result<(RasterFrame, Vec<CellState>)> {
    if is_map_server_yaml(&args.map) {
        if args.resolution.is_some() {
            anyhow::bail!(
                "{}: --resolution is for PGM maps; a map_server YAML sets its own",
                args.map.display()
            );
        }
        let map = load_map_server(&args.map)?;
        return Ok((map.frame, map.cells));
    }
    let resolution_m = args.resolution.unwrap_or(1.0);
    if !(resolution_m > 0.0 && resolution_m.is_finite()) {
        anyhow::bail!("--resolution {resolution_m}: expected a positive number of metres");
    }
    let free = pgm::read_pgm(&args.map)?.threshold(128);
    let frame = RasterFrame {
        width: free.width(),
        height: free.height(),
        resolution_m,
        origin_m: [0.0, 0.0],
    };
    let cells = (0..frame.height)
        .flat_map(|r| (0..frame.width).map(move |c| (c, r)))
        .map(|(c, r)| match free.get(c, r) {
            true => CellState::Free,
            false => CellState::Occupied,
        })
        .collect();
    Ok((frame, cells))
}
