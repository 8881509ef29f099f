//! `holodesign model`: evaluate one design and print a table, or one JSON object.

use std::fmt::Write as _;

use anyhow::bail;
use clap::Args;
use holodesign::display::metrics::{
    ERROR_FREE_DEFINITION, LayoutReport, Regime, ZoneStatus, layout_report,
};
use holodesign::display::{Report, WavelengthMetrics, evaluate};
use holodesign::format::fixed;

use super::Outcome;
use super::design_args::DesignArgs;

/// Arguments of `model`.
#[derive(Debug, Args)]
pub struct ModelArgs {
    #[command(flatten)]
    design: DesignArgs,
    /// Print one JSON object instead of the table (keys documented in the README).
    #[arg(long)]
    json: bool,
    /// Exit with status 1 when the design misses a requirement.
    #[arg(long)]
    check: bool,
    /// Also list every hogel's camera position and projection matrix (eqs. 12–14).
    #[arg(long)]
    layout: bool,
}

/// `--layout` lists at most this many hogels.
const MAX_LISTED_HOGELS: u64 = 100_000;

pub fn run(args: ModelArgs) -> anyhow::Result<Outcome> {
    let design = args.design.design()?;
    let mut report = evaluate(&design);
    if args.layout {
        let count = design.hogels.x as u64 * design.hogels.y as u64;
        if count > MAX_LISTED_HOGELS {
            bail!("layout: {count} hogels are too many to list (at most {MAX_LISTED_HOGELS})");
        }
        report.hogel_layout = Some(layout_report(&design));
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print!("{}", table(&report));
    }
    Ok(if args.check && !report.unmet.is_empty() {
        Outcome::CheckFailed
    } else {
        Outcome::Success
    })
}

fn opt(v: Option<f64>, decimals: usize) -> String {
    v.map_or_else(|| "-".into(), |v| fixed(v, decimals))
}

fn zone(v: Option<f64>, status: Option<ZoneStatus>) -> String {
    match status {
        Some(ZoneStatus::Bounded) => opt(v, 1),
        Some(ZoneStatus::Unbounded) => "unbounded".into(),
        Some(ZoneStatus::Undefined) => "none".into(),
        None => "-".into(),
    }
}

type Cell = fn(&WavelengthMetrics) -> String;

/// The readable table: a header on the design, then one row per metric and one column per
/// wavelength, then the unmet requirements.
pub fn table(r: &Report) -> String {
    let mut out = String::new();
    let e = &r.effective_slm;
    let _ = writeln!(out, "holodesign model: {}", r.design);
    let _ = writeln!(
        out,
        "  SLM            {} um pitch, {}x{} px ({}x{} panel{}), {:.2} x {:.2} mm",
        fixed(r.pitch_um, 2),
        r.resolution[0],
        r.resolution[1],
        r.tiles[0],
        r.tiles[1],
        if r.tiles == [1, 1] { "" } else { "s" },
        e.width_mm / e.magnification,
        e.height_mm / e.magnification
    );
    if let Some(behind) = e.behind_eyepiece_mm {
        let _ = writeln!(
            out,
            "  Seen as        virtual SLM {behind:.1} mm behind the eyepiece, x{:.2}: {} um pitch, {:.2} x {:.2} mm",
            e.magnification,
            fixed(e.pitch_um, 2),
            e.width_mm,
            e.height_mm
        );
    }
    let illumination = match (r.is_plane(), r.focal_length_source) {
        (true, _) => "plane wave".to_string(),
        (false, source) => format!(
            "converging at d_F = {:.1} mm from the {}SLM ({})",
            r.first.focal_length_mm.unwrap_or_default(),
            if e.behind_eyepiece_mm.is_some() {
                "virtual "
            } else {
                ""
            },
            match source {
                Some("eyepiece") => format!(
                    "eyepiece focus, {:.1} mm past the eyepiece",
                    e.eyepiece_eye_relief_mm.unwrap_or_default()
                ),
                Some("shortest-for-eye-box") => format!(
                    "the shortest that gives the eye box at every wavelength; {} nm binds",
                    opt(r.binding.focal_length_nm, 0)
                ),
                _ => "given".to_string(),
            }
        ),
    };
    let _ = writeln!(out, "  Illumination   {illumination}");
    let _ = writeln!(
        out,
        "  Requires       eye box >= {} mm, f/# >= {}; scene {}-{} mm from the SLM; {} px/deg",
        fixed(r.eye_box_required_mm, 2),
        r.f_number_min,
        fixed(r.depth_range_mm[0], 1),
        fixed(r.depth_range_mm[1], 1),
        r.angular_sampling_ppd
    );
    let _ = writeln!(
        out,
        "  Hogels         {}x{} of {}x{} px ({:.3} x {:.3} mm)",
        r.hogels_x,
        r.hogels_y,
        r.hogel_px[0],
        r.hogel_px[1],
        r.hogel_size_mm[0],
        r.hogel_size_mm[1]
    );
    out.push('\n');

    let plane = r.is_plane();
    let mut rows: Vec<(&str, &str, Cell)> =
        vec![("Max deflection, full angle (eq. 2)", "deg", |m| {
            fixed(m.max_deflection_deg, 3)
        })];
    if plane {
        rows.extend([
            (
                "FoV, horizontal (eq. 4)",
                "deg",
                (|m| fixed(m.fov_deg, 3)) as Cell,
            ),
            ("Min eye relief, diagonal (eq. 3)", "mm", |m| {
                fixed(m.eye_relief_min_mm, 1)
            }),
            ("Min eye relief, width (eq. 3)", "mm", |m| {
                opt(m.eye_relief_min_width_mm, 1)
            }),
            ("Min eye relief, height (eq. 3)", "mm", |m| {
                opt(m.eye_relief_min_height_mm, 1)
            }),
            ("Eye relief for the eye box (eq. 5)", "mm", |m| {
                opt(m.eye_relief_for_eye_box_mm, 1)
            }),
            ("Eye box at the eye relief (eq. 5)", "mm", |m| {
                opt(m.eye_box_mm, 2)
            }),
            ("Depth of field (eq. 22)", "mm", |m| opt(m.dof_mm, 1)),
        ]);
    } else {
        rows.extend([
            (
                "FoV at the focus, horizontal (eq. 9)",
                "deg",
                (|m| fixed(m.fov_deg, 2)) as Cell,
            ),
            ("FoV at the focus, vertical", "deg", |m| {
                fixed(m.fov_vert_deg, 2)
            }),
            ("FoV at the focus, diagonal", "deg", |m| {
                fixed(m.fov_diag_deg, 2)
            }),
            ("Eye box at the focus (eq. 9)", "mm", |m| {
                opt(m.eye_box_mm, 2)
            }),
            ("f-number d_F / w_s", "", |m| opt(m.f_number, 3)),
            ("Viewing zone, near side (eq. 8)", "mm", |m| {
                zone(m.viewing_zone_near_mm, m.viewing_zone_near_status)
            }),
            ("Viewing zone, far side (eq. 8)", "mm", |m| {
                zone(m.viewing_zone_far_mm, m.viewing_zone_far_status)
            }),
            ("Eye relief bound, pitch (eq. 38)", "mm", |m| {
                opt(m.eye_relief_pitch_mm, 1)
            }),
            ("Eye relief bound, lens at d_F (eq. 39)", "mm", |m| {
                opt(m.eye_relief_lens_mm, 1)
            }),
            ("Pitch-bound SLM width (eq. 31)", "mm", |m| {
                m.pitch_bound_width_mm
                    .map_or("unbounded".into(), |v| fixed(v, 1))
            }),
            ("Regime", "", |m| match m.regime {
                Some(Regime::Pitch) => "pitch".into(),
                Some(Regime::Lens) => "lens".into(),
                None => "-".into(),
            }),
            ("Fig. 16: shortest focal length", "mm", |m| {
                opt(m.focal_length_min_mm, 1)
            }),
            ("Fig. 16: min eye relief", "mm", |m| {
                fixed(m.eye_relief_min_mm, 1)
            }),
            ("Fig. 16: max FoV", "deg", |m| opt(m.fov_max_deg, 2)),
            ("Depth of field (eqs. 22, 27)", "mm", |m| {
                if m.dof_unlimited {
                    "unlimited".into()
                } else {
                    opt(m.dof_mm, 1)
                }
            }),
            ("Angular resolution, max (eq. 40)", "arcmin", |m| {
                opt(m.angular_resolution_arcmin, 3)
            }),
        ]);
    }
    if r.point_depth_mm.is_some() {
        rows.push(("Point resolution (eqs. 25-28, 36)", "um", |m| {
            m.point_resolution_um
                .map_or("not reproduced".into(), |v| fixed(v, 2))
        }));
        rows.push(("  case", "", |m| {
            m.point_resolution_case.map_or("-".into(), |c| {
                serde_json::to_value(c)
                    .ok()
                    .and_then(|v| v.as_str().map(String::from))
                    .unwrap_or_default()
            })
        }));
        if !plane {
            rows.push(("  plane-wave equivalent depth (App. C)", "mm", |m| {
                opt(m.point_plane_equivalent_depth_mm, 2)
            }));
            rows.push(("  angular resolution (eq. 40)", "arcmin", |m| {
                opt(m.point_angular_resolution_arcmin, 3)
            }));
        }
    }
    rows.extend([
        (
            "Camera offset d_cz (eqs. 10, 12)",
            "mm",
            (|m| fixed(m.camera_offset_z_mm, 3)) as Cell,
        ),
        ("Hogel viewing cone x, y (eq. 29)", "deg", |m| {
            format!("{:.2}, {:.2}", m.hogel_cone_deg, m.hogel_cone_y_deg)
        }),
        ("Elemental image P_w1 (eq. 30)", "px", |m| {
            format!("{}x{}", m.elemental_px, m.elemental_px_y)
        }),
        ("  most worth rendering (eq. 30)", "px", |m| {
            fixed(m.elemental_px_max, 0)
        }),
        ("Sliding window w2/w1 (eqs. 11, 15)", "", |m| {
            fixed(m.window_fraction, 3)
        }),
        ("Sliding window P_w2", "px", |m| {
            format!("{}x{}", m.window_px, m.window_px_y)
        }),
        ("Error-free fraction w3/w2 (eq. 16)", "", |m| {
            fixed(m.error_free_fraction, 4)
        }),
        ("  as a 2-D area, (w3/w2)^2", "", |m| {
            fixed(m.error_free_fraction_2d, 4)
        }),
        ("Rendered views", "", |m| m.rendered_views.to_string()),
        ("Light-field pixels", "", |m| sci(m.light_field_px)),
        ("Point-pixel pairs per hologram", "", |m| {
            sci(m.pairs_per_hologram)
        }),
    ]);

    let label_width = rows.iter().map(|r| r.0.chars().count()).max().unwrap_or(0);
    let cells: Vec<Vec<String>> = rows
        .iter()
        .map(|(_, _, f)| r.per_wavelength.iter().map(f).collect())
        .collect();
    let col = cells
        .iter()
        .flatten()
        .map(|c| c.len())
        .max()
        .unwrap_or(0)
        .max(9);
    let _ = write!(out, "  {:label_width$}  {:6}", "", "");
    for m in &r.per_wavelength {
        let _ = write!(
            out,
            "  {:>col$}",
            format!("{} nm", fixed(m.wavelength_nm, 0))
        );
    }
    out.push('\n');
    for ((label, unit, _), row) in rows.iter().zip(&cells) {
        let _ = write!(out, "  {label:label_width$}  {unit:6}");
        for c in row {
            let _ = write!(out, "  {c:>col$}");
        }
        out.push('\n');
    }
    let _ = writeln!(
        out,
        "\n  Pairs per frame (all wavelengths): {}",
        sci(r.pairs_per_frame)
    );
    let _ = writeln!(out, "  Error-free fraction: {ERROR_FREE_DEFINITION}.");
    let b = &r.binding;
    let mut binds = Vec::new();
    if let Some(l) = b.eye_box_nm {
        binds.push(format!("eye box {l:.0} nm"));
    }
    if let Some(l) = b.pitch_bound_width_nm {
        binds.push(format!("pitch-bound width {l:.0} nm"));
    }
    binds.push(format!("min eye relief {:.0} nm", b.eye_relief_min_nm));
    binds.push(format!("light-field layout {:.0} nm", b.layout_nm));
    let _ = writeln!(out, "  Binding wavelengths: {}.", binds.join(", "));
    if let Some(layout) = &r.hogel_layout {
        out.push_str(&layout_table(layout));
    }
    if r.unmet.is_empty() {
        let _ = writeln!(out, "  All requirements met.");
    } else {
        let _ = writeln!(out, "  Unmet requirements:");
        for u in &r.unmet {
            let _ = writeln!(out, "    - {}", u.message);
        }
    }
    out
}

fn sci(v: u64) -> String {
    if v < 100_000 {
        v.to_string()
    } else {
        format!("{:.3e}", v as f64)
    }
}

/// Every hogel's camera, one line each.
fn layout_table(l: &LayoutReport) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "\n  Hogel cameras at {:.0} nm (mm; SLM at z = 0, eye at +z; d_cz = {:.3} mm; clip planes {:.1}-{:.1} mm from the camera):",
        l.wavelength_nm, l.camera_offset_z_mm, l.clip_planes_mm[0], l.clip_planes_mm[1]
    );
    let _ = writeln!(
        out,
        "    {:>9}  {:>21}  {:>30}  {:>19}",
        "hogel", "centre x, y", "camera x, y, z", "offset d_cx, d_cy"
    );
    for h in &l.hogels {
        let _ = writeln!(
            out,
            "    {:>4},{:<4}  {:>10.4},{:>10.4}  {:>9.4},{:>9.4},{:>10.4}  {:>9.4},{:>9.4}",
            h.index[0],
            h.index[1],
            h.center_mm[0],
            h.center_mm[1],
            h.camera_mm[0],
            h.camera_mm[1],
            h.camera_mm[2],
            h.offset_mm[0],
            h.offset_mm[1]
        );
    }
    out
}
