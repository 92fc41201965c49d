use std::process::ExitCode;

#[derive(Debug, clap::Args)]
pub struct GraphArgs {}

pub fn run(_args: GraphArgs) -> anyhow::Result<ExitCode> {
    anyhow::bail!("`thinmap graph` is not built yet")
}
