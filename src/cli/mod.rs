//! Subcommands, one file each.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// `println!` that ignores a closed stdout: `thinmap run … | head` must not panic.
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
}

mod gen_world;
mod graph;
mod out_dir;
mod replay;
mod rooms;
mod route;
mod run;
mod score;
mod sim;
mod study;
mod study_navigation;
mod sweep;
mod thin;

/// A test bench for thinning-based topological robot maps.
#[derive(Debug, Parser)]
#[command(name = "thinmap", version, about)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Simulate a scenario and map it.
    Run(run::RunArgs),
    /// Map a CARMEN log (real robots' or `thinmap sim`'s) as `run` maps a simulation.
    Replay(replay::ReplayArgs),
    /// Simulate a scenario and write its sensor stream as a CARMEN log.
    Sim(sim::SimArgs),
    /// Thin the free space of a PGM image with Zhang-Suen.
    Thin(thin::ThinArgs),
    /// Generate an office floor: a world file, a scenario touring it and its truth.
    GenWorld(gen_world::GenWorldArgs),
    /// Turn a map's skeleton into a topological graph (JSON, SVG).
    Graph(graph::GraphArgs),
    /// Plan a route on a map's topological graph (route.json, route.png).
    Route(route::RouteArgs),
    /// Find a map's rooms and doors (rooms.png, rooms.json, rooms_overlay.png).
    Rooms(rooms::RoomsArgs),
    /// Score a graph made elsewhere (graph.json or nav2 GeoJSON) against a scenario's truth.
    Score(score::ScoreArgs),
    /// Run a study: a family of worlds built in code, measured side by side.
    Study(study::StudyArgs),
    /// Run a sweep: worlds × parameter values × seeds, a results row per run.
    Sweep(sweep::SweepArgs),
    /// Merge sweeps' (shards') results and rank their parameter sets.
    SweepReport(sweep::SweepReportArgs),
}

pub fn run(cli: Cli) -> anyhow::Result<ExitCode> {
    match cli.command {
        Command::Run(args) => run::run(args),
        Command::Replay(args) => replay::run(args),
        Command::Sim(args) => sim::run(args),
        Command::Thin(args) => thin::run(args),
        Command::Graph(args) => graph::run(args),
        Command::GenWorld(args) => gen_world::run(args),
        Command::Route(args) => route::run(args),
        Command::Rooms(args) => rooms::run(args),
        Command::Score(args) => score::run(args),
        Command::Study(args) => study::run(args),
        Command::Sweep(args) => sweep::run(args),
        Command::SweepReport(args) => sweep::report(args),
    }
}
