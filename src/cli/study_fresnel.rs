//! `holodesign study fresnel`: The Fresnel approximation against the exact distance over off-axis angle: where its error crosses the tolerance.

use std::path::Path;

use holodesign::plot::Figure;

/// Run the study, write `out/data.csv`, and return the chart.
pub fn run(_out: &Path) -> anyhow::Result<Figure> {
    anyhow::bail!("study fresnel: not built yet")
}
