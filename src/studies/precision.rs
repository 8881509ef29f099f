//! f32 against f64 over distance: the naive single-precision phase against the ones computed
//! from a small difference (issue 7, a failure study; NOTES.md, "f32 phase").
//!
//! One unit point at distance r from the centre of a small SLM tile, on the axis or at a
//! fraction of the diffraction cone's half-angle off it (along x), is summed over the tile by
//! three single-precision paths and by the f64 direct sum ([`cgh::direct`], the naive twin
//! the tests check against closed forms), no cone test (the study is about arithmetic, and the
//! paths then sum the same pairs):
//! - **naive f32** ([`Precision::F32Naive`]): r from f32 coordinate differences and the phase
//!   2π·r/λ in f32, the textbook way;
//! - **slow f32** ([`Precision::F32`], the slow kernel's `term_f32`): the distance r_c to the
//!   hogel's centre pixel in f64, reduced to a fraction of a turn, plus the small difference
//!   r − r_c = (ρ² − ρ_c²)/(r + r_c) in f32;
//! - **fast f32** ([`crate::cgh::fast::light_field_fast`]): the depth Δz/λ reduced in f64, plus
//!   the expansion of r − Δz in ρ²/Δz² in f32.
//!
//! Per path: max |E − E₆₄| / rms |E₆₄| over the tile (the relative field error) and
//! max |arg(E·E₆₄*)|/2π (the phase error in turns).
//!
//! **Closed form.** An f32 value v carries a rounding of about u·|v| (u = 2⁻²⁴ ≈ 6·10⁻⁸, half
//! an ulp at 1), so a path that holds T turns of phase in f32 errs by about u·T turns, and
//! its field by 2π·u·T (at most 2, the error of a random phase). The naive path holds
//! T = r/λ (1.9·10⁶ turns at 1 m for 532 nm: 0.11 turn); the slow f32 path holds under a turn
//! plus |r − r_c|/λ (at most the tile's extent times sin θ, over λ); the fast path holds
//! ρ²/(2λΔz) with ρ the largest lateral distance from the point to a pixel (≈ r·tan²θ/(2λ)
//! off the axis: it grows with r at a fixed angle). A path crosses a field tolerance τ where
//! 2π·u·T = τ: the naive one at r* = τ·λ/(2π·u), 14 mm for τ = 10⁻² and 532 nm. u·T is one
//! rounding of the phase; the naive chain rounds several times to first order (the cast of
//! Δz, u; its square and the sum, u/2 each through the root; the root, u; 2π's and λ's f32
//! values, 0.47u and 0.04u; the product and the quotient, u each), so its error lies below
//! 5.5·u·T, and its crossing between r*/5.5 and about r*.
//!
//! **Tolerances.** 10⁻² on the maximum relative field error (a per-pixel bound; the RMS error
//! is no larger, so the field's signal-to-error ratio is then above 40 dB, beyond the 30 dB
//! `validate` asks of a PSNR) marks the failure; 10⁻⁴ marks a careful path, which should be
//! limited by the f32 sine and amplitude (10⁻⁷ to 10⁻⁶), not by the size of the phase.
//!
//! **Measured**: `results/precision/README.md`, written by `holodesign study precision` from
//! the rows ([`Study::findings`]). The fast kernel keeps Δz/λ out of f32 but not the lateral
//! term, which an expansion about the distance to the hogel's centre (as `term_f32` does)
//! would also remove.

use nalgebra::Point3;
use num_complex::Complex64;
use serde::{Deserialize, Serialize};

use super::chart::{dashed, level, marker, runs, solid, vline};
use super::fresnel::points_light_field;
use super::readme::{and_list, depth, max, num, sig};
use super::{Scale, Study, StudyError, WAVELENGTH_M, config, crossing, span, whole};
use super::{Tile, check_field_error};
use crate::cgh::{self, Distance, Hologram, KernelOptions, PhaseModel, Precision, SlmGrid, fast};
use crate::display::optics;
use crate::lightfield::LightField;
use crate::plot::{Curve, Figure, Lines, Marker, Panel, PanelAxes};

/// u = 2⁻²⁴: half an ulp of f32 at 1, the bound on its relative rounding.
pub const F32_UNIT_ROUNDOFF: f64 = f32::EPSILON as f64 / 2.0;

/// The precision study's configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct PrecisionConfig {
    /// The tile.
    pub tile: Tile,
    /// Distances from the point to the tile's centre (m).
    pub distances_m: Vec<f64>,
    /// Off-axis angles as fractions of the cone's half-angle asin(λ/2Δp), in [0, 1].
    pub cone_fractions: Vec<f64>,
    /// The maximum relative field error that marks a failure.
    pub fail_tolerance: f64,
    /// The maximum relative field error a careful path stays below.
    pub careful_tolerance: f64,
}

impl Default for PrecisionConfig {
    /// 8 um pitch (the paper's SLM), a 16×16 tile, distances 1 mm to 10 m at four per decade
    /// (from 1 mm so that the naive path's crossing, 14 mm, lies inside the sweep), on the axis
    /// and at 0.9 of the cone, tolerances 10⁻² and 10⁻⁴.
    fn default() -> Self {
        PrecisionConfig {
            tile: Tile {
                pitch_m: 8e-6,
                side_px: 16,
            },
            distances_m: super::log_space(1e-3, 10.0, 17),
            cone_fractions: vec![0.0, 0.9],
            fail_tolerance: 1e-2,
            careful_tolerance: 1e-4,
        }
    }
}

impl PrecisionConfig {
    fn check(&self) -> Result<(), StudyError> {
        self.tile.check()?;
        let extent = self.tile.width_m();
        if self.distances_m.is_empty()
            || self
                .distances_m
                .iter()
                .any(|d| !d.is_finite() || *d < 2.0 * extent || *d > 1e3)
        {
            return Err(config(
                "distances_m",
                format!("needs finite distances from twice the tile's extent ({extent} m) to 1 km"),
            ));
        }
        if self.cone_fractions.is_empty()
            || self.cone_fractions.iter().any(|f| !(0.0..=1.0).contains(f))
        {
            return Err(config("cone_fractions", "needs fractions in [0, 1]"));
        }
        check_field_error("fail_tolerance", self.fail_tolerance)?;
        check_field_error("careful_tolerance", self.careful_tolerance)
    }
}

/// The closed form's crossing distance of the naive path: 2π·u·r/λ = τ.
pub fn naive_crossing_m(tolerance: f64) -> f64 {
    tolerance * WAVELENGTH_M / (std::f64::consts::TAU * F32_UNIT_ROUNDOFF)
}

/// A single-precision path.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Path {
    /// 2π·r/λ in f32.
    Naive,
    /// The slow kernel's f32 (`term_f32`).
    SlowF32,
    /// The fast f32 kernel.
    FastF32,
}

impl Path {
    /// All, in the order of the rows.
    pub const ALL: [Path; 3] = [Path::Naive, Path::SlowF32, Path::FastF32];

    /// The name in the rows.
    pub fn name(self) -> &'static str {
        match self {
            Path::Naive => "naive f32",
            Path::SlowF32 => "slow kernel f32",
            Path::FastF32 => "fast kernel f32",
        }
    }

    /// The path's hologram of the light field `lf` on `slm` (no window, no cone test).
    fn hologram(self, lf: &LightField, slm: &SlmGrid) -> Hologram {
        let options = KernelOptions {
            window: false,
            angle_test: false,
            distance: Distance::Exact,
            precision: match self {
                Path::Naive => Precision::F32Naive,
                Path::SlowF32 | Path::FastF32 => Precision::F32,
            },
        };
        match self {
            Path::FastF32 => fast::light_field_fast(
                lf,
                slm,
                WAVELENGTH_M,
                PhaseModel::Zero,
                options,
                fast::simd(),
            ),
            Path::Naive | Path::SlowF32 => {
                cgh::light_field(lf, slm, WAVELENGTH_M, PhaseModel::Zero, options)
            }
        }
    }
}

/// One (distance, angle, path) of the study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PrecisionRow {
    /// "naive f32", "slow kernel f32" or "fast kernel f32".
    pub path: String,
    /// The point's distance from the tile's centre (m).
    pub distance_m: f64,
    /// Its off-axis angle as a fraction of the cone's half-angle.
    pub cone_fraction: f64,
    /// Its off-axis angle (deg).
    pub angle_deg: f64,
    /// max |E − E₆₄| / rms |E₆₄| over the tile.
    pub max_field_error: f64,
    /// max |arg(E·E₆₄*)| / 2π over the tile (turns).
    pub max_phase_error_turns: f64,
    /// The turns of phase this path holds in f32, T (see the module's closed form).
    pub f32_turns: f64,
    /// The closed form's phase error u·T (turns).
    pub closed_form_phase_turns: f64,
    /// The closed form's field error min(2π·u·T, 2).
    pub closed_form_field_error: f64,
    /// The failure tolerance on the field error.
    pub fail_tolerance: f64,
    /// The careful paths' tolerance on the field error.
    pub careful_tolerance: f64,
    /// The naive path's closed-form crossing distance r* = τ·λ/(2π·u) (m).
    pub naive_crossing_m: f64,
    /// This path's measured crossing of the failure tolerance at this angle (m; empty if
    /// none): the first distance where the field error rises through it, log-log
    /// interpolated.
    pub fail_crossing_m: Option<f64>,
    /// This path's measured crossing of the careful tolerance at this angle (m; empty if none).
    pub careful_crossing_m: Option<f64>,
}

/// A distance for a label: mm below 1 m.
fn distance(m: f64) -> String {
    if m < 1.0 {
        format!("{:.1} mm", m * 1e3)
    } else {
        format!("{m:.2} m")
    }
}

impl Study for PrecisionConfig {
    type Row = PrecisionRow;
    const NAME: &'static str = "precision";
    const ABOUT: &'static str = "f32 against f64 over distance (a failure study of issue 7). One \
        unit point from 1 mm to 10 m from a 16×16 tile of 8 um pixels, on the axis and at 0.9 \
        of the diffraction cone, summed by three single-precision paths: the naive phase \
        2π·r/λ in f32; the slow kernel's f32, the distance to the hogel's centre reduced in f64 \
        plus the small difference in f32; and the fast kernel's, the depth Δz/λ reduced in f64 \
        plus the lateral expansion in f32. Each is compared with the f64 direct sum: \
        max |E − E64| / rms |E64| over the tile, against a failure tolerance of 10⁻² and a \
        careful one of 10⁻⁴. A path that holds T turns of phase in f32 errs by about \
        2π·u·T (u = 2⁻²⁴), so the naive one crosses τ at r* = τ·λ/(2π·u).";

    /// Per angle and distance, each f32 path's field and phase error against the f64 direct
    /// sum, with the closed form; a note after each distance.
    fn run(&self, progress: &mut dyn FnMut(&str)) -> Result<Vec<PrecisionRow>, StudyError> {
        self.check()?;
        let slm = self.tile.slm();
        let rect = whole(&slm);
        let cone = optics::max_deflection_half_angle(WAVELENGTH_M, self.tile.pitch_m);
        let pixels: Vec<Point3<f64>> = self
            .tile
            .pixels()
            .map(|(i, j)| slm.pixel_center(i, j))
            .collect();
        // The slow kernel's reference pixel: its hogel's centre pixel.
        let centre = slm.pixel_center(self.tile.side_px / 2, self.tile.side_px / 2);
        let mut rows = Vec::new();
        for &fraction in &self.cone_fractions {
            let theta = fraction * cone;
            for &r in &self.distances_m {
                let q = Point3::new(r * theta.sin(), 0.0, -r * theta.cos());
                let unit = cgh::Emitter {
                    position: q,
                    amplitude: 1.0,
                    phase: 0.0,
                };
                let reference = cgh::direct(&[unit], &slm, rect, WAVELENGTH_M, false);
                let lf = points_light_field(&slm, &[q]);
                for path in Path::ALL {
                    let h = path.hologram(&lf, &slm);
                    let turns = match path {
                        Path::Naive => {
                            pixels.iter().map(|p| (q - p).norm()).fold(0.0, f64::max) / WAVELENGTH_M
                        }
                        Path::SlowF32 => {
                            let r_c = (q - centre).norm();
                            1.0 + pixels
                                .iter()
                                .map(|p| ((q - p).norm() - r_c).abs())
                                .fold(0.0, f64::max)
                                / WAVELENGTH_M
                        }
                        Path::FastF32 => {
                            let dz = (q.z - centre.z).abs();
                            1.0 + pixels
                                .iter()
                                .map(|p| (q.x - p.x).powi(2) + (q.y - p.y).powi(2))
                                .fold(0.0, f64::max)
                                / (2.0 * WAVELENGTH_M * dz)
                        }
                    };
                    let (field, phase) = errors(&h.field, &reference.field);
                    let closed = F32_UNIT_ROUNDOFF * turns;
                    rows.push(PrecisionRow {
                        path: path.name().into(),
                        distance_m: r,
                        cone_fraction: fraction,
                        angle_deg: theta.to_degrees(),
                        max_field_error: field,
                        max_phase_error_turns: phase,
                        f32_turns: turns,
                        closed_form_phase_turns: closed,
                        closed_form_field_error: (std::f64::consts::TAU * closed).min(2.0),
                        fail_tolerance: self.fail_tolerance,
                        careful_tolerance: self.careful_tolerance,
                        naive_crossing_m: naive_crossing_m(self.fail_tolerance),
                        fail_crossing_m: None,
                        careful_crossing_m: None,
                    });
                }
                progress(&format!("point at {r} m, {fraction} of the cone"));
            }
            for path in Path::ALL {
                let of =
                    |r: &&mut PrecisionRow| r.cone_fraction == fraction && r.path == path.name();
                let series: Vec<(f64, f64)> = rows
                    .iter_mut()
                    .filter(of)
                    .map(|r| (r.distance_m, r.max_field_error))
                    .collect();
                let fail = crossing(&series, self.fail_tolerance, Scale::Log);
                let careful = crossing(&series, self.careful_tolerance, Scale::Log);
                for r in rows.iter_mut().filter(of) {
                    r.fail_crossing_m = fail;
                    r.careful_crossing_m = careful;
                }
            }
        }
        Ok(rows)
    }

    /// One panel per angle: each path's measured field error and closed form over distance
    /// (log-log), its crossings marked, the two tolerances across.
    fn chart(&self, rows: &[PrecisionRow]) -> Figure {
        let distances = span(rows.iter().map(|r| r.distance_m));
        let crossing = naive_crossing_m(self.fail_tolerance);
        let panels = self
            .cone_fractions
            .iter()
            .map(|&fraction| {
                let of: Vec<&PrecisionRow> = rows
                    .iter()
                    .filter(|r| r.cone_fraction == fraction)
                    .collect();
                let angle = of.first().map_or(0.0, |r| r.angle_deg);
                let (mut curves, mut markers) = (Vec::new(), Vec::new());
                for path in Path::ALL {
                    let (curve, crossings) = self.path_chart(&of, path, distances.0);
                    curves.extend(curve);
                    markers.extend(crossings);
                }
                for (name, t) in [
                    ("failure", self.fail_tolerance),
                    ("careful", self.careful_tolerance),
                ] {
                    curves.push(level(format!("{name} tolerance {t:.0e}"), t, distances));
                }
                let title = if fraction == 0.0 {
                    "point on the axis".into()
                } else {
                    format!("point {angle:.2}° off axis ({fraction} of the cone)")
                };
                Panel::Lines(Lines {
                    axes: PanelAxes::new(
                        title,
                        "distance of the point from the tile (m)",
                        "max |E − E64| / rms |E64|",
                    )
                    .log_x(true)
                    .log_y(true),
                    curves,
                    vlines: vec![vline(
                        format!("naive closed form r* = {}", distance(crossing)),
                        crossing,
                    )],
                    markers,
                })
            })
            .collect();
        Figure {
            title: format!(
                "f32 vs f64 phase over distance: one point, {}, 532 nm; u = 2⁻²⁴, T = turns held in f32",
                self.tile
            ),
            panels,
            panel_width: 760,
            height: 640,
        }
    }

    /// The naive path's crossing against r*, the slow and the fast kernels' largest errors
    /// per angle and the fast kernel's crossing of the careful tolerance off the axis.
    fn findings(&self, rows: &[PrecisionRow]) -> Vec<String> {
        let Some(first) = rows.first() else {
            return Vec::new();
        };
        let fractions = runs(rows, |r| r.cone_fraction);
        let of = |path: Path, fraction: f64| -> Vec<&PrecisionRow> {
            rows.iter()
                .filter(|r| r.path == path.name() && r.cone_fraction == fraction)
                .collect()
        };
        let at = |r: &PrecisionRow| {
            if r.cone_fraction == 0.0 {
                "on the axis".to_string()
            } else {
                format!(
                    "at {} of the cone ({}°)",
                    r.cone_fraction,
                    sig(r.angle_deg, 3)
                )
            }
        };
        let mut out = Vec::new();
        let naive: Vec<String> = fractions
            .iter()
            .filter_map(|&f| {
                let r = *of(Path::Naive, f).first()?;
                let from = r
                    .fail_crossing_m
                    .map_or_else(|| "never".into(), |m| format!("from {}", depth(m)));
                Some(format!("{from} {}", at(r)))
            })
            .collect();
        out.push(format!(
            "The naive f32 phase's field error exceeds {} {}; its closed form predicts \
             r* = {}.",
            num(first.fail_tolerance, 2),
            and_list(&naive),
            depth(first.naive_crossing_m)
        ));
        let slow = rows.iter().filter(|r| r.path == Path::SlowF32.name());
        if let Some(slow) = max(slow.map(|r| r.max_field_error)) {
            out.push(format!(
                "The slow kernel's f32 (phase about the hogel's centre) stays at or below {} at \
                 every distance and angle.",
                sig(slow, 2)
            ));
        }
        for &f in &fractions {
            let fast = of(Path::FastF32, f);
            let (Some(worst), Some(far)) = (
                max(fast.iter().map(|r| r.max_field_error)),
                fast.iter()
                    .max_by(|a, b| a.distance_m.total_cmp(&b.distance_m)),
            ) else {
                continue;
            };
            let careful = num(far.careful_tolerance, 2);
            out.push(match far.careful_crossing_m {
                None => format!(
                    "The fast kernel's error {} stays at or below {}, under {careful}.",
                    at(far),
                    sig(worst, 2),
                ),
                Some(m) => format!(
                    "The fast kernel's error {} is above {careful} from {} and reaches {} at {}: \
                     it keeps the lateral term ρ²/(2λΔz) in f32.",
                    at(far),
                    depth(m),
                    sig(far.max_field_error, 2),
                    depth(far.distance_m)
                ),
            });
        }
        out
    }
}

impl PrecisionConfig {
    /// One path's curves (measured and closed form) over the rows `of` of one angle, and
    /// markers at its crossings of the two tolerances past the first distance `first_m`.
    fn path_chart(
        &self,
        of: &[&PrecisionRow],
        path: Path,
        first_m: f64,
    ) -> ([Curve; 2], Vec<Marker>) {
        let by: Vec<&&PrecisionRow> = of.iter().filter(|r| r.path == path.name()).collect();
        let first = by.first();
        let crossings = [
            (first.and_then(|r| r.fail_crossing_m), self.fail_tolerance),
            (
                first.and_then(|r| r.careful_crossing_m),
                self.careful_tolerance,
            ),
        ];
        // A crossing at the first distance means "above from the start": no marker.
        let markers = crossings
            .into_iter()
            .filter_map(|(x, t)| {
                let x = x.filter(|&x| x > first_m)?;
                let label = format!("{} > {t:.0e} from {}", path.name(), distance(x));
                Some(marker(label, (x, t)))
            })
            .collect();
        let curves = [
            solid(
                format!("{}, measured", path.name()),
                by.iter()
                    .map(|r| (r.distance_m, r.max_field_error))
                    .collect(),
            ),
            dashed(
                format!("{}, closed form 2π·u·T", path.name()),
                by.iter()
                    .map(|r| (r.distance_m, r.closed_form_field_error))
                    .collect(),
            ),
        ];
        (curves, markers)
    }
}

/// max |a − b| / rms |b|, and max |arg(a·b*)| / 2π.
fn errors(a: &[Complex64], b: &[Complex64]) -> (f64, f64) {
    let rms = (b.iter().map(|z| z.norm_sqr()).sum::<f64>() / b.len() as f64).sqrt();
    let field = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).norm())
        .fold(0.0, f64::max);
    let phase = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x * y.conj()).arg().abs())
        .fold(0.0, f64::max);
    (field / rms, phase / std::f64::consts::TAU)
}
