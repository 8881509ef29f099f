//! The method flags every command that computes holograms shares: `--method` takes labels in
//! the one grammar of [`holodesign::cgh::method`].

use anyhow::bail;
use clap::Args;
use holodesign::cgh::{Method, PhaseModel};

/// `--method LABEL[,LABEL...]`.
#[derive(Debug, Clone, Args)]
pub struct MethodArgs {
    /// Methods, comma-separated: a kernel (reference: one view per pixel, exact; light-field:
    /// the paper's offset cameras; center-camera: Zhang et al. 2015; single-hogel: Maimone et
    /// al. 2017; layer: the single view sliced into depth planes, each propagated by the
    /// angular spectrum method; stereogram: the holographic stereogram, each hogel the inverse
    /// FFT of its elemental image rendered from the hogel's centre, its band centred on the
    /// hogel's chief ray; olas: the overlap-add stereogram, views at every hop, Hann windows
    /// of one hogel overlap-added) with `/`-separated settings: f32 (the fast vectorised kernel, the
    /// default), f64 (the slow exact one; the reference's default), f32-naive (shows the
    /// failure), fresnel, no-window, no-angle-test, an encoding (complex, phase-only,
    /// quantized:BITS with 1 to 8 bits, double-phase), a sample's amplitude
    /// (amplitude:radiance, the default: |a|² is the radiance times the area the sample
    /// covers, so a surface is as bright at any depth; amplitude:colour: the colour itself, as
    /// Algorithm 1 prints it), a number of depth planes (layer, default 16), or compensated
    /// (stereogram: each sample gets the phase k·r its point has at the hogel centre and its
    /// exact direction, so points away from the hogel plane focus; the stereograms take only
    /// an encoding and an amplitude besides), or hop:N (olas: the hop in SLM pixels, dividing
    /// the hogel; default a quarter of it) and depth-scaled (olas: each sample's amplitude
    /// times w_h/√(λr), for phase:surface, where a point's overlapping windows add coherently
    /// and its brightness grows as λr/w_h²). E.g. light-field/f64/phase-only, layer/8,
    /// stereogram/compensated, olas/hop:24; and a phase model (phase:sample: independent per
    /// light-field sample, the paper's; phase:surface: one per surface cell of half a sample
    /// angle, shared by every view whose ray lands in it; phase:smooth; phase:zero; without
    /// one, --phases decides). Default: light-field/f32.
    #[arg(
        long = "method",
        visible_aliases = ["methods", "kernel"],
        value_name = "LABEL,...",
        value_delimiter = ','
    )]
    pub methods: Vec<Method>,
}

impl MethodArgs {
    /// The methods given, or the paper's when none is.
    pub fn methods(&self) -> Vec<Method> {
        if self.methods.is_empty() {
            vec![Method::paper()]
        } else {
            self.methods.clone()
        }
    }

    /// The one method a command that computes a single hologram takes.
    pub fn one(&self) -> anyhow::Result<Method> {
        match self.methods().as_slice() {
            [m] => Ok(*m),
            many => bail!(
                "method: this command computes one method; {} were given",
                many.len()
            ),
        }
    }
}

/// `--phases NAME` with `--seed`: random, smooth or zero.
pub fn parse_phases(text: &str, seed: u64) -> anyhow::Result<PhaseModel> {
    Ok(holodesign::inputs::phases(text, seed)?)
}
