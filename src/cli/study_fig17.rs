//! `holodesign study fig17`: Fig. 17: sampling outside the diffraction cone (no window, no angle test) against the sliding window: aliased copies.

use std::path::Path;

use holodesign::plot::Figure;

/// Run the study, write `out/data.csv`, and return the chart.
pub fn run(_out: &Path) -> anyhow::Result<Figure> {
    anyhow::bail!("study fig17: not built yet")
}
