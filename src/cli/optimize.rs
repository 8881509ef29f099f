//! `holodesign optimize`: search designs under constraints.

use clap::Args;

use super::Outcome;

/// Arguments of `optimize`.
#[derive(Debug, Args)]
pub struct OptimizeArgs {}

pub fn run(_args: OptimizeArgs) -> anyhow::Result<Outcome> {
    anyhow::bail!("optimize: not written yet")
}
