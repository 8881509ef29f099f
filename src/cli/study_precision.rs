//! `holodesign study precision`: f32 against f64 over distance: the naive single-precision phase against the one computed from a small difference.

use std::path::Path;

use holodesign::plot::Figure;

/// Run the study, write `out/data.csv`, and return the chart.
pub fn run(_out: &Path) -> anyhow::Result<Figure> {
    anyhow::bail!("study precision: not built yet")
}
