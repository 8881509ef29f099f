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

/// One metric row of the table: a label, a unit and how to print the metric at one wavelength.
struct Row {
    label: &'static str,
    unit: &'static str,
    cell: fn(&WavelengthMetrics) -> String,
}

/// The first row, for every design.
const DEFLECTION_ROWS: &[Row] = &[Row {
    label: "Max deflection, full angle (eq. 2)",
    unit: "deg",
    cell: |m| fixed(m.max_deflection_deg, 3),
}];

/// Under a plane wave.
const PLANE_ROWS: &[Row] = &[
    Row {
        label: "FoV, horizontal (eq. 4)",
        unit: "deg",
        cell: |m| fixed(m.fov_deg, 3),
    },
    Row {
        label: "Min eye relief, diagonal (eq. 3)",
        unit: "mm",
        cell: |m| fixed(m.eye_relief_min_mm, 1),
    },
    Row {
        label: "Min eye relief, width (eq. 3)",
        unit: "mm",
        cell: |m| opt(m.eye_relief_min_width_mm, 1),
    },
    Row {
        label: "Min eye relief, height (eq. 3)",
        unit: "mm",
        cell: |m| opt(m.eye_relief_min_height_mm, 1),
    },
    Row {
        label: "Eye relief for the eye box (eq. 5)",
        unit: "mm",
        cell: |m| opt(m.eye_relief_for_eye_box_mm, 1),
    },
    Row {
        label: "Eye box at the eye relief (eq. 5)",
        unit: "mm",
        cell: |m| opt(m.eye_box_mm, 2),
    },
    Row {
        label: "Depth of field (eq. 22)",
        unit: "mm",
        cell: |m| opt(m.dof_mm, 1),
    },
];

/// Under a converging wave.
const SPHERICAL_ROWS: &[Row] = &[
    Row {
        label: "FoV at the focus, horizontal (eq. 9)",
        unit: "deg",
        cell: |m| fixed(m.fov_deg, 2),
    },
    Row {
        label: "FoV at the focus, vertical",
        unit: "deg",
        cell: |m| fixed(m.fov_vert_deg, 2),
    },
    Row {
        label: "FoV at the focus, diagonal",
        unit: "deg",
        cell: |m| fixed(m.fov_diag_deg, 2),
    },
    Row {
        label: "Eye box at the focus (eq. 9)",
        unit: "mm",
        cell: |m| opt(m.eye_box_mm, 2),
    },
    Row {
        label: "f-number d_F / w_s",
        unit: "",
        cell: |m| opt(m.f_number, 3),
    },
    Row {
        label: "Viewing zone, near side (eq. 8)",
        unit: "mm",
        cell: |m| zone(m.viewing_zone_near_mm, m.viewing_zone_near_status),
    },
    Row {
        label: "Viewing zone, far side (eq. 8)",
        unit: "mm",
        cell: |m| zone(m.viewing_zone_far_mm, m.viewing_zone_far_status),
    },
    Row {
        label: "Eye relief bound, pitch (eq. 38)",
        unit: "mm",
        cell: |m| opt(m.eye_relief_pitch_mm, 1),
    },
    Row {
        label: "Eye relief bound, lens at d_F (eq. 39)",
        unit: "mm",
        cell: |m| opt(m.eye_relief_lens_mm, 1),
    },
    Row {
        label: "Pitch-bound SLM width (eq. 31)",
        unit: "mm",
        cell: |m| {
            m.pitch_bound_width_mm
                .map_or("unbounded".into(), |v| fixed(v, 1))
        },
    },
    Row {
        label: "Regime",
        unit: "",
        cell: |m| match m.regime {
            Some(Regime::Pitch) => "pitch".into(),
            Some(Regime::Lens) => "lens".into(),
            None => "-".into(),
        },
    },
    Row {
        label: "Fig. 16: shortest focal length",
        unit: "mm",
        cell: |m| opt(m.focal_length_min_mm, 1),
    },
    Row {
        label: "Fig. 16: min eye relief",
        unit: "mm",
        cell: |m| fixed(m.eye_relief_min_mm, 1),
    },
    Row {
        label: "Fig. 16: max FoV",
        unit: "deg",
        cell: |m| opt(m.fov_max_deg, 2),
    },
    Row {
        label: "Depth of field (eqs. 22, 27)",
        unit: "mm",
        cell: |m| {
            if m.dof_unlimited {
                "unlimited".into()
            } else {
                opt(m.dof_mm, 1)
            }
        },
    },
    Row {
        label: "Angular resolution, max (eq. 40)",
        unit: "arcmin",
        cell: |m| opt(m.angular_resolution_arcmin, 3),
    },
];

/// With a point given.
const POINT_ROWS: &[Row] = &[
    Row {
        label: "Point resolution (eqs. 25-28, 36)",
        unit: "um",
        cell: |m| {
            m.point_resolution_um
                .map_or("not reproduced".into(), |v| fixed(v, 2))
        },
    },
    Row {
        label: "  case",
        unit: "",
        cell: |m| {
            m.point_resolution_case.map_or("-".into(), |c| {
                serde_json::to_value(c)
                    .ok()
                    .and_then(|v| v.as_str().map(String::from))
                    .unwrap_or_default()
            })
        },
    },
];

/// With a point given, under a converging wave.
const SPHERICAL_POINT_ROWS: &[Row] = &[
    Row {
        label: "  plane-wave equivalent depth (App. C)",
        unit: "mm",
        cell: |m| opt(m.point_plane_equivalent_depth_mm, 2),
    },
    Row {
        label: "  angular resolution (eq. 40)",
        unit: "arcmin",
        cell: |m| opt(m.point_angular_resolution_arcmin, 3),
    },
];

/// The light-field layout and its cost, for every design.
const LAYOUT_ROWS: &[Row] = &[
    Row {
        label: "Camera offset d_cz (eqs. 10, 12)",
        unit: "mm",
        cell: |m| fixed(m.camera_offset_z_mm, 3),
    },
    Row {
        label: "Hogel viewing cone x, y (eq. 29)",
        unit: "deg",
        cell: |m| format!("{:.2}, {:.2}", m.hogel_cone_deg, m.hogel_cone_y_deg),
    },
    Row {
        label: "Elemental image P_w1 (eq. 30)",
        unit: "px",
        cell: |m| format!("{}x{}", m.elemental_px, m.elemental_px_y),
    },
    Row {
        label: "  most worth rendering (eq. 30)",
        unit: "px",
        cell: |m| fixed(m.elemental_px_max, 0),
    },
    Row {
        label: "Sliding window w2/w1 (eqs. 11, 15)",
        unit: "",
        cell: |m| fixed(m.window_fraction, 3),
    },
    Row {
        label: "Sliding window P_w2",
        unit: "px",
        cell: |m| format!("{}x{}", m.window_px, m.window_px_y),
    },
    Row {
        label: "Error-free fraction w3/w2 (eq. 16)",
        unit: "",
        cell: |m| fixed(m.error_free_fraction, 4),
    },
    Row {
        label: "  as a 2-D area, (w3/w2)^2",
        unit: "",
        cell: |m| fixed(m.error_free_fraction_2d, 4),
    },
    Row {
        label: "Rendered views",
        unit: "",
        cell: |m| m.rendered_views.to_string(),
    },
    Row {
        label: "Light-field pixels",
        unit: "",
        cell: |m| sci(m.light_field_px),
    },
    Row {
        label: "Point-pixel pairs per hologram",
        unit: "",
        cell: |m| sci(m.pairs_per_hologram),
    },
];

/// The readable table: a header on the design, then one row per metric and one column per
/// wavelength, then the unmet requirements.
pub fn table(r: &Report) -> String {
    let mut out = header(r);
    out.push('\n');
    out.push_str(&metric_table(r, &rows(r)));
    out.push_str(&summary(r));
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

/// The design in a few lines: SLM (and its virtual image), illumination, requirements, hogels.
fn header(r: &Report) -> String {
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
    let _ = writeln!(out, "  Illumination   {}", illumination(r));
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
    out
}

/// The illumination in words: a plane wave, or where the converging wave focuses and why there.
fn illumination(r: &Report) -> String {
    if r.is_plane() {
        return "plane wave".to_string();
    }
    let e = &r.effective_slm;
    format!(
        "converging at d_F = {:.1} mm from the {}SLM ({})",
        r.first.focal_length_mm.unwrap_or_default(),
        if e.behind_eyepiece_mm.is_some() {
            "virtual "
        } else {
            ""
        },
        match r.focal_length_source {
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
    )
}

/// The metric rows that apply to this design, in the order printed.
fn rows(r: &Report) -> Vec<&'static Row> {
    let plane = r.is_plane();
    let mut groups = vec![
        DEFLECTION_ROWS,
        if plane { PLANE_ROWS } else { SPHERICAL_ROWS },
    ];
    if r.point_depth_mm.is_some() {
        groups.push(POINT_ROWS);
        if !plane {
            groups.push(SPHERICAL_POINT_ROWS);
        }
    }
    groups.push(LAYOUT_ROWS);
    groups.into_iter().flatten().collect()
}

/// One line per row and one column per wavelength, labels and cells padded to the widest.
fn metric_table(r: &Report, rows: &[&Row]) -> String {
    let mut out = String::new();
    let label_width = rows
        .iter()
        .map(|row| row.label.chars().count())
        .max()
        .unwrap_or(0);
    let cells: Vec<Vec<String>> = rows
        .iter()
        .map(|row| r.per_wavelength.iter().map(row.cell).collect())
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
    for (row, cells) in rows.iter().zip(&cells) {
        let _ = write!(out, "  {:label_width$}  {:6}", row.label, row.unit);
        for c in cells {
            let _ = write!(out, "  {c:>col$}");
        }
        out.push('\n');
    }
    out
}

/// The frame's cost, the error-free definition and the binding wavelengths.
fn summary(r: &Report) -> String {
    let mut out = String::new();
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
