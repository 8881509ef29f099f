//! `holodesign study NAME`: run one of the paper's reconstruction studies (fig14, fig18,
//! fig10) or one of the failure studies (fig11, fig17, fresnel, precision, fig15, occlusion) and write `<DIR>/<NAME>/data.csv` and `<DIR>/<NAME>/chart.png`.

use std::path::PathBuf;

use anyhow::Context;
use clap::{Args, ValueEnum};
use holodesign::metrics::capped_db;
use holodesign::plot::{Curve, Figure, Lines, Marker, Panel, render_png};
use holodesign::studies::{self, EncodingRow, Fig14Config, SceneConfig, SpotRow};

use super::Outcome;
use super::output::{write_atomic, write_csv};

/// The studies.
#[derive(Debug, Clone, Copy, ValueEnum)]
enum Name {
    /// Fig. 14: a point's spot over depth for 1920×1080 at 8 um and 3840×2160 at 4 um.
    Fig14,
    /// Fig. 18: phase bits 1–8 against PSNR.
    Fig18,
    /// Fig. 10: complex, phase-only, and phase-only with a low-resolution amplitude.
    Fig10,
    /// Fig. 11: the centre camera against the offset camera over object depth (0.5–3·d_min): clipping and aliasing below d_min.
    Fig11,
    /// Fig. 17: sampling outside the diffraction cone (no window, no angle test) against the sliding window: aliased copies.
    Fig17,
    /// The Fresnel approximation against the exact distance over off-axis angle: where its error crosses the tolerance.
    Fresnel,
    /// f32 against f64 over distance: the naive single-precision phase against the one computed from a small difference.
    Precision,
    /// Fig. 15: elemental-image resolution (6, 18, 30, 45 px/deg): the sampling grid the eye sees.
    Fig15,
    /// Hogel size against occlusion error on the occluders scene (eq. 16).
    Occlusion,
}

impl Name {
    fn dir(self) -> &'static str {
        match self {
            Name::Fig14 => "fig14",
            Name::Fig18 => "fig18",
            Name::Fig10 => "fig10",
            Name::Fig11 => "fig11",
            Name::Fig17 => "fig17",
            Name::Fresnel => "fresnel",
            Name::Precision => "precision",
            Name::Fig15 => "fig15",
            Name::Occlusion => "occlusion",
        }
    }
}

/// Arguments of `study`.
#[derive(Debug, Args)]
pub struct StudyArgs {
    /// The study.
    #[arg(value_enum)]
    name: Name,
    /// Output folder; the study writes into its own subfolder.
    #[arg(short, long, default_value = "results", value_name = "DIR")]
    output: PathBuf,
}

/// Run `study`.
pub fn run(args: StudyArgs) -> anyhow::Result<Outcome> {
    let out = args.output.join(args.name.dir());
    std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
    let chart = match args.name {
        Name::Fig14 => {
            let rows = studies::fig14(&Fig14Config::default())?;
            write_csv(&out.join("data.csv"), &rows)?;
            fig14_chart(&rows)
        }
        Name::Fig18 => {
            let rows = studies::fig18(&SceneConfig::default())?;
            write_csv(&out.join("data.csv"), &rows)?;
            fig18_chart(&rows)
        }
        Name::Fig10 => {
            let rows = studies::fig10(&SceneConfig::default())?;
            write_csv(&out.join("data.csv"), &rows)?;
            fig10_chart(&rows)
        }
        Name::Fig11 => super::study_fig11::run(&out)?,
        Name::Fig17 => super::study_fig17::run(&out)?,
        Name::Fresnel => super::study_fresnel::run(&out)?,
        Name::Precision => super::study_precision::run(&out)?,
        Name::Fig15 => super::study_fig15::run(&out)?,
        Name::Occlusion => super::study_occlusion::run(&out)?,
    };
    write_atomic(&out.join("chart.png"), &render_png(&chart)?)?;
    println!(
        "wrote {} and {}",
        out.join("data.csv").display(),
        out.join("chart.png").display()
    );
    Ok(Outcome::Success)
}

fn fig14_chart(rows: &[SpotRow]) -> Figure {
    let mut curves = Vec::new();
    let mut vlines = Vec::new();
    let mut names: Vec<&str> = rows.iter().map(|r| r.slm.as_str()).collect();
    names.dedup();
    for name in names {
        let of: Vec<&SpotRow> = rows.iter().filter(|r| r.slm == name).collect();
        curves.push(Curve {
            label: format!("{name}, measured"),
            points: of.iter().map(|r| (r.depth_m, r.measured_x_um)).collect(),
            dashed: false,
        });
        curves.push(Curve {
            label: format!("{name}, eqs. 25/26"),
            points: of.iter().map(|r| (r.depth_m, r.formula_um)).collect(),
            dashed: true,
        });
        vlines.push(Marker {
            label: format!("DoF {:.0} mm ({} um)", of[0].dof_m * 1e3, of[0].pitch_um),
            x: of[0].dof_m,
            y: 0.0,
        });
    }
    let crop = rows
        .first()
        .map_or(1.0, |r| (r.depth_m / r.crop_depth_m).round());
    Figure {
        title: format!(
            "Fig. 14: a point's spot over depth, 532 nm, plane wave (SLMs and depths cropped ÷{crop:.0})"
        ),
        panels: vec![Panel::Lines(Lines {
            title: "main lobe, peak to first null, along x".into(),
            x_label: "point depth (m, paper scale)".into(),
            y_label: "spot size (um)".into(),
            log_x: true,
            log_y: true,
            curves,
            vlines,
            markers: vec![],
        })],
        panel_width: 900,
        height: 600,
    }
}

fn fig18_chart(rows: &[studies::BitsRow]) -> Figure {
    let bits = |f: fn(&studies::BitsRow) -> f64| -> Vec<(f64, f64)> {
        rows.iter().map(|r| (f64::from(r.bits), f(r))).collect()
    };
    Figure {
        title: "Fig. 18: phase quantization (256×256, 8 um, 20×20 points at 12/20/28 mm, 532 nm)"
            .into(),
        panels: vec![
            Panel::Lines(Lines {
                title: "PSNR of the focal stack".into(),
                x_label: "phase bits".into(),
                y_label: "PSNR (dB)".into(),
                log_x: false,
                log_y: false,
                curves: vec![
                    Curve {
                        label: "vs unquantized phase-only".into(),
                        points: bits(|r| r.psnr_vs_phase_only_db),
                        dashed: false,
                    },
                    Curve {
                        label: "vs complex".into(),
                        points: bits(|r| r.psnr_vs_complex_db),
                        dashed: true,
                    },
                ],
                vlines: vec![],
                markers: vec![],
            }),
            Panel::Lines(Lines {
                title: "SSIM of the focal stack".into(),
                x_label: "phase bits".into(),
                y_label: "SSIM".into(),
                log_x: false,
                log_y: false,
                curves: vec![
                    Curve {
                        label: "vs unquantized phase-only".into(),
                        points: bits(|r| r.ssim_vs_phase_only),
                        dashed: false,
                    },
                    Curve {
                        label: "vs complex".into(),
                        points: bits(|r| r.ssim_vs_complex),
                        dashed: true,
                    },
                ],
                vlines: vec![],
                markers: vec![],
            }),
        ],
        panel_width: 640,
        height: 520,
    }
}

fn fig10_chart(rows: &[EncodingRow]) -> Figure {
    // x: the amplitude's block side; the complex field is block 1 (PSNR inf, drawn capped),
    // phase-only has no amplitude and is drawn as a dashed level across.
    const CAP_DB: f64 = 60.0;
    let blocks: Vec<&EncodingRow> = rows.iter().filter(|r| r.amplitude_block_px > 0).collect();
    let phase_only = rows.iter().find(|r| r.amplitude_block_px == 0);
    let level = |v: f64| vec![(1.0, v), (8.0, v)];
    let panel = |title: &str, y_label: &str, value: fn(&EncodingRow) -> f64| {
        let mut curves = vec![Curve {
            label: "phase × block-averaged amplitude".into(),
            points: blocks
                .iter()
                .map(|r| (f64::from(r.amplitude_block_px), value(r)))
                .collect(),
            dashed: false,
        }];
        if let Some(p) = phase_only {
            curves.push(Curve {
                label: "phase-only".into(),
                points: level(value(p)),
                dashed: true,
            });
        }
        Panel::Lines(Lines {
            title: title.into(),
            x_label: "amplitude block (px; 1 = complex)".into(),
            y_label: y_label.into(),
            log_x: true,
            log_y: false,
            curves,
            vlines: vec![],
            markers: blocks
                .iter()
                .map(|r| Marker {
                    label: if r.amplitude_block_px == 1 {
                        "complex".into()
                    } else {
                        format!("{0}×{0}", r.amplitude_block_px)
                    },
                    x: f64::from(r.amplitude_block_px),
                    y: value(r),
                })
                .collect(),
        })
    };
    Figure {
        title: format!(
            "Fig. 10: encodings against the complex hologram (256×256, 8 um; PSNR capped at {CAP_DB:.0} dB)"
        ),
        panels: vec![
            panel("PSNR of the focal stack", "PSNR (dB)", |r| {
                capped_db(r.psnr_db, CAP_DB)
            }),
            panel("SSIM of the focal stack", "SSIM", |r| r.ssim),
        ],
        panel_width: 640,
        height: 520,
    }
}
