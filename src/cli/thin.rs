use std::process::ExitCode;

#[derive(Debug, clap::Args)]
pub struct ThinArgs {}

pub fn run(_args: ThinArgs) -> anyhow::Result<ExitCode> {
    anyhow::bail!("`thinmap thin` is not built yet")
}
