//! `holodesign study occlusion`: Hogel size against occlusion error on the occluders scene (eq. 16).

use std::path::Path;

use holodesign::plot::Figure;

/// Run the study, write `out/data.csv`, and return the chart.
pub fn run(_out: &Path) -> anyhow::Result<Figure> {
    anyhow::bail!("study occlusion: not built yet")
}
