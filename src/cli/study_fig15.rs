//! `holodesign study fig15`: Fig. 15: elemental-image resolution (6, 18, 30, 45 px/deg): the sampling grid the eye sees.

use std::path::Path;

use holodesign::plot::Figure;

/// Run the study, write `out/data.csv`, and return the chart.
pub fn run(_out: &Path) -> anyhow::Result<Figure> {
    anyhow::bail!("study fig15: not built yet")
}
