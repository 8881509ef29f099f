//! `holodesign study fig11`: Fig. 11: the centre camera against the offset camera over object depth (0.5–3·d_min): clipping and aliasing below d_min.

use std::path::Path;

use holodesign::plot::Figure;

/// Run the study, write `out/data.csv`, and return the chart.
pub fn run(_out: &Path) -> anyhow::Result<Figure> {
    anyhow::bail!("study fig11: not built yet")
}
