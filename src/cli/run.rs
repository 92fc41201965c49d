use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use thinmap::scenario::Scenario;

use super::sim::simulate_to_log;

#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// The scenario file (RON).
    pub scenario: PathBuf,
    /// Output folder (default: out/<scenario name>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Overrides the scenario's seed.
    #[arg(long)]
    pub seed: Option<u64>,
}

pub fn run(args: RunArgs) -> anyhow::Result<ExitCode> {
    let mut scenario = Scenario::load(&args.scenario)?;
    if let Some(seed) = args.seed {
        scenario.config.seed = seed;
    }
    let out = args.out.unwrap_or_else(|| {
        let stem = args
            .scenario
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "run".into());
        PathBuf::from("out").join(stem)
    });
    std::fs::create_dir_all(&out)
        .with_context(|| format!("{}: cannot create the output folder", out.display()))?;
    let log = out.join("run.log");
    let summary = simulate_to_log(&scenario, &log)?;
    summary.print(&log);
    println!("mapping is not built yet: `run` simulates and writes the sensor log only");
    Ok(ExitCode::SUCCESS)
}
