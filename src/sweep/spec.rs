//! Sweep specs (TOML, one per question in `sweeps/`): a base design, axes, the metrics to
//! record and the charts to draw; and their expansion into design points.
//!
//! Points are the Cartesian product of the axes, the first axis varying slowest; a point's
//! index in that order is its identity in CSV files, shards and resumed runs.

use serde::{Deserialize, Serialize};

use crate::catalogue::{self, Slm};
use crate::display::DesignSpec;
use crate::display::design::{divisors, gcd, parse_grid};
use crate::format;

/// A sweep spec as written.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// Output folder name under `results/` (default: the spec file's stem).
    pub name: Option<String>,
    /// What question the sweep answers, for chart titles and the README.
    pub title: String,
    /// A built-in design to start from (`prototype`); `base` overrides it field by field.
    pub base_design: Option<String>,
    /// Fixed design fields, as in a design file.
    #[serde(default)]
    pub base: DesignSpec,
    /// The axes, slowest first.
    pub axes: Vec<Axis>,
    /// The metrics to record, as report paths (`fov_deg`, `effective_slm.width_mm`,
    /// `per_wavelength.2.eye_box_mm`) or `{ column, path }`.
    pub record: Vec<Record>,
    /// The charts to draw.
    #[serde(default)]
    pub figures: Vec<FigureSpec>,
    /// Validate every design point on scenes with hologram methods (`holodesign validate`),
    /// one row per (point, scene, method), instead of one row per point.
    pub validate: Option<ValidateSpec>,
}

/// The `[validate]` table: what each design point is validated with.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ValidateSpec {
    /// Built-in scenes (`bunny`, `occluders`, ...).
    pub scenes: Vec<String>,
    /// Method labels (`light-field/f32`, `center-camera/f64`, `layer/16`, ...).
    pub methods: Vec<String>,
    /// Tiles of N×N hogels (default 1).
    pub tile_hogels: Option<u32>,
    /// Validate N×N pixels of each tile (default: the whole tile).
    pub reference_px: Option<u32>,
    /// Sites: `centre`, `right-edge`, `top-edge`, `corner` (default: all four).
    pub sites: Option<Vec<String>>,
    /// Pass threshold, dB (default 30).
    pub tolerance_db: Option<f64>,
    /// Scale and place each scene to fill the design's viewing volume.
    #[serde(default)]
    pub fit: bool,
    /// Seed of the initial phases (default 1).
    pub seed: Option<u64>,
    /// The eye's pupil diameter, mm (default 4); the compared crop is its footprint.
    pub pupil_mm: Option<f64>,
}

/// One axis: a field and its values.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Axis {
    /// What it sets: a numeric design field (`pitch_um`, `focal_length_mm`, `eye_box_mm`,
    /// `f_number_min`, `point_depth_mm`, `point_x_mm`, `eye_relief_mm`,
    /// `angular_sampling_ppd`, `wavelength_nm`), `depth_range_mm` (pairs), `width_mm` (the
    /// resolution for that width at the point's pitch, keeping the base aspect ratio), `slm`
    /// (catalogue names, or "all"), `hogel_px` (square hogels of that many pixels, or
    /// "divisors" for every common divisor of the resolution), `hogels` or `tiles` ("MxN").
    pub field: String,
    /// Explicit values.
    pub values: Option<toml::Value>,
    /// Range start (with `to` and `steps`).
    pub from: Option<f64>,
    /// Range end, inclusive.
    pub to: Option<f64>,
    /// Number of values in the range (≥ 2, or 1 for `from` alone).
    pub steps: Option<usize>,
    /// `linear` (default) or `log`.
    pub scale: Option<String>,
    /// With `hogel_px = "divisors"`: the smallest hogel, px.
    pub min: Option<u32>,
}

/// A recorded metric.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(untagged)]
pub enum Record {
    /// A report path, also the column name.
    Path(String),
    /// A column name for a report path.
    Named {
        /// CSV column (with its unit).
        column: String,
        /// Report path.
        path: String,
    },
}

impl Record {
    /// CSV column name.
    pub fn column(&self) -> &str {
        match self {
            Record::Path(p) => p,
            Record::Named { column, .. } => column,
        }
    }
    /// Report path.
    pub fn path(&self) -> &str {
        match self {
            Record::Path(p) => p,
            Record::Named { path, .. } => path,
        }
    }
}

/// One PNG of one or more panels side by side.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FigureSpec {
    /// File name in the results folder.
    pub file: String,
    /// Title above the panels.
    #[serde(default)]
    pub title: String,
    /// Pixel size of one panel.
    pub panel_width: Option<u32>,
    /// Pixel height.
    pub height: Option<u32>,
    /// The panels, left to right.
    pub panels: Vec<PanelSpec>,
}

/// One panel: which columns, drawn how.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PanelSpec {
    /// `heatmap` or `lines`.
    pub kind: String,
    /// Panel title.
    #[serde(default)]
    pub title: String,
    /// Column on x.
    pub x: String,
    /// Column on y.
    pub y: String,
    /// Heatmap: the column coloured.
    pub z: Option<String>,
    /// Axis labels (default: the column names).
    pub x_label: Option<String>,
    /// Axis labels.
    pub y_label: Option<String>,
    /// Colour bar label.
    pub z_label: Option<String>,
    /// Logarithmic axes.
    #[serde(default)]
    pub log_x: bool,
    /// Logarithmic axes.
    #[serde(default)]
    pub log_y: bool,
    /// Heatmap: logarithmic colour scale.
    #[serde(default)]
    pub log_z: bool,
    /// Lines: legend text before each vertical line's curve label (default: the column).
    pub vline_label: Option<String>,
    /// Heatmap: contour levels.
    #[serde(default)]
    pub contours: Vec<f64>,
    /// Heatmap: a column holding, per x, the y of a boundary to draw dashed (e.g. eq. 31's
    /// pitch-bound width), and its legend label.
    pub divider: Option<String>,
    /// Legend label of the divider.
    pub divider_label: Option<String>,
    /// Heatmap: mark catalogue SLMs at (pitch_um, width_mm).
    #[serde(default)]
    pub catalogue_markers: bool,
    /// Lines: columns whose values split the rows into curves.
    #[serde(default)]
    pub series: Vec<String>,
    /// Lines: a column whose value per curve is drawn as a labelled vertical line.
    pub vline: Option<String>,
    /// Lines: a horizontal reference at this y, and its label.
    pub hline: Option<f64>,
    /// Label of the horizontal reference.
    pub hline_label: Option<String>,
    /// Keep only rows whose column equals this value (as written in the CSV).
    #[serde(default)]
    pub filter: std::collections::BTreeMap<String, String>,
    /// Scatter: rows that differ only in these columns are one candidate, drawn at its worst
    /// x and worst y (e.g. `["scene"]`: the slowest time and the lowest PSNR over scenes).
    #[serde(default)]
    pub worst_over: Vec<String>,
    /// Scatter: whether a higher x is better (default: lower is, as for a time).
    #[serde(default)]
    pub higher_x_better: bool,
    /// Scatter: whether a lower y is better (default: higher is, as for a PSNR).
    #[serde(default)]
    pub lower_y_better: bool,
    /// Scatter: draw the Pareto front and label its members.
    #[serde(default)]
    pub pareto: bool,
    /// Scatter: columns whose values name a labelled point (default: the series columns).
    #[serde(default)]
    pub label_columns: Vec<String>,
    /// Scatter: the candidate to highlight (column = value, as written in the CSV).
    #[serde(default)]
    pub highlight: std::collections::BTreeMap<String, String>,
    /// Scatter: the highlighted candidate's label.
    pub highlight_label: Option<String>,
}

/// A spec error: the spec file is malformed; names the part.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{part}: {reason}")]
pub struct SpecError {
    /// Where in the spec (`axes[1].steps`).
    pub part: String,
    /// What is wrong.
    pub reason: String,
}

fn err(part: impl Into<String>, reason: impl Into<String>) -> SpecError {
    SpecError {
        part: part.into(),
        reason: reason.into(),
    }
}

/// One value of an axis, as written in the CSV and applied to a design.
#[derive(Debug, Clone, PartialEq)]
pub enum AxisValue {
    /// A number.
    Number(f64),
    /// A pair of numbers (`depth_range_mm`).
    Pair(f64, f64),
    /// A name or grid.
    Text(String),
}

impl AxisValue {
    /// As written in a CSV cell.
    pub fn cell(&self) -> String {
        match self {
            AxisValue::Number(v) => format::shortest(*v),
            AxisValue::Pair(a, b) => format!("{}-{}", format::shortest(*a), format::shortest(*b)),
            AxisValue::Text(t) => t.clone(),
        }
    }
}

/// A spec with every axis expanded into its values.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The spec.
    pub spec: SweepSpec,
    /// Base design before axis values.
    pub base: DesignSpec,
    /// Axis fields, slowest first.
    pub fields: Vec<String>,
    /// Values per axis.
    pub values: Vec<Vec<AxisValue>>,
    /// The catalogue the `slm` axis and markers use.
    pub catalogue: Vec<Slm>,
    /// What each point is validated with, if the spec has `[validate]`.
    pub validation: Option<Validation>,
}

/// A `[validate]` table, checked: scene names and the validation plan.
#[derive(Debug, Clone)]
pub struct Validation {
    /// Built-in scene names.
    pub scenes: Vec<String>,
    /// Scale and place each scene in the design's viewing volume.
    pub fit: bool,
    /// Methods, tiles, sites, tolerance.
    pub plan: crate::validate::Plan,
}

/// The columns a validation adds, from its report: the worst PSNR (dB) and SSIM over tiles,
/// wavelengths and depths, the time per RGB frame (s), the kernel's throughput (point-pixel
/// pairs per s), whether it passed, the seconds per stage summed over tiles, and whether the
/// frame time was measured on whole frames (the FFT methods) or extrapolated from the crop.
pub const VALIDATE_COLUMNS: &[&str] = &[
    "worst_psnr_db",
    "worst_ssim",
    "frame_s",
    "pairs_per_s",
    "passed",
    "render_s",
    "cgh_s",
    "reconstruct_s",
    "frame_measured",
];

fn validation_of(v: &ValidateSpec) -> Result<Validation, SpecError> {
    use crate::cgh::Method;
    use crate::validate::{Plan as VPlan, Site};
    if v.scenes.is_empty() {
        return Err(err("validate.scenes", "name at least one scene"));
    }
    for (i, s) in v.scenes.iter().enumerate() {
        if !crate::scene::BUILTIN_NAMES.contains(&s.as_str()) {
            return Err(err(
                format!("validate.scenes[{i}]"),
                format!(
                    "'{s}' is not a built-in scene ({})",
                    crate::scene::BUILTIN_NAMES.join(", ")
                ),
            ));
        }
    }
    if v.methods.is_empty() {
        return Err(err("validate.methods", "name at least one method"));
    }
    let mut methods = Vec::new();
    for (i, label) in v.methods.iter().enumerate() {
        let m: Method = label
            .parse()
            .map_err(|e: crate::cgh::method::MethodError| {
                err(format!("validate.methods[{i}] ('{label}')"), e.0)
            })?;
        if methods.iter().any(|o: &Method| o.label() == m.label()) {
            return Err(err(
                format!("validate.methods[{i}] ('{label}')"),
                "the method is listed twice",
            ));
        }
        methods.push(m);
    }
    let mut plan = VPlan {
        methods,
        ..VPlan::default()
    };
    if let Some(t) = v.tile_hogels {
        if t == 0 {
            return Err(err("validate.tile_hogels", "a tile has at least one hogel"));
        }
        plan.tile_hogels = t;
    }
    if let Some(px) = v.reference_px {
        if px == 0 {
            return Err(err("validate.reference_px", "validate at least one pixel"));
        }
        plan.reference_px = Some(px);
    }
    if let Some(db) = v.tolerance_db {
        if !db.is_finite() {
            return Err(err("validate.tolerance_db", "must be finite"));
        }
        plan.tolerance_psnr_db = db;
    }
    if let Some(seed) = v.seed {
        plan.seed = seed;
    }
    if let Some(mm) = v.pupil_mm {
        if !(mm.is_finite() && mm > 0.0 && mm <= 20.0) {
            return Err(err(
                "validate.pupil_mm",
                "must be a pupil diameter from 0 to 20 mm",
            ));
        }
        plan.pupil_diameter_m = mm * 1e-3;
    }
    if let Some(sites) = &v.sites {
        if sites.is_empty() {
            return Err(err("validate.sites", "name at least one site"));
        }
        plan.sites = sites
            .iter()
            .enumerate()
            .map(|(i, s)| {
                s.parse::<Site>()
                    .map_err(|why| err(format!("validate.sites[{i}]"), why))
            })
            .collect::<Result<_, _>>()?;
    }
    Ok(Validation {
        scenes: v.scenes.clone(),
        fit: v.fit,
        plan,
    })
}

const NUMERIC_FIELDS: &[&str] = &[
    "pitch_um",
    "focal_length_mm",
    "eye_box_mm",
    "f_number_min",
    "point_depth_mm",
    "point_x_mm",
    "eye_relief_mm",
    "angular_sampling_ppd",
    "wavelength_nm",
    "width_mm",
];

impl Plan {
    /// Expand a spec. `catalogue` is the SLM list for `slm` axes and markers.
    pub fn new(spec: SweepSpec, catalogue: Vec<Slm>) -> Result<Plan, SpecError> {
        let base = match spec.base_design.as_deref() {
            None => DesignSpec::default(),
            Some(name) => DesignSpec::builtin(name)
                .ok_or_else(|| err("base_design", format!("'{name}' is not a built-in design")))?,
        }
        .overlay(&spec.base);
        if spec.axes.is_empty() {
            return Err(err("axes", "a sweep needs at least one axis"));
        }
        if spec.record.is_empty() && spec.validate.is_none() {
            return Err(err("record", "name at least one metric to record"));
        }
        let validation = spec.validate.as_ref().map(validation_of).transpose()?;
        let mut fields = Vec::new();
        let mut values = Vec::new();
        for (i, axis) in spec.axes.iter().enumerate() {
            let part = format!("axes[{i}] ({})", axis.field);
            if fields.contains(&axis.field) {
                return Err(err(part, "the field has two axes"));
            }
            let v = expand(axis, &base, &catalogue).map_err(|r| err(part.clone(), r))?;
            if v.is_empty() {
                return Err(err(part, "has no values"));
            }
            fields.push(axis.field.clone());
            values.push(v);
        }
        let per_point = validation.as_ref().map_or(Some(1), |v| {
            v.scenes.len().checked_mul(v.plan.methods.len())
        });
        let rows = values
            .iter()
            .try_fold(per_point.unwrap_or(usize::MAX), |n, v| {
                n.checked_mul(v.len())
            });
        if rows.is_none_or(|n| n > MAX_SWEEP_ROWS) {
            return Err(err(
                "axes",
                format!(
                    "the product of the axes' values is above the limit of {MAX_SWEEP_ROWS} rows in a sweep"
                ),
            ));
        }
        for (i, r) in spec.record.iter().enumerate() {
            if fields.iter().any(|f| f == r.column())
                || ["point", "unmet", "error"].contains(&r.column())
                || (validation.is_some()
                    && (["row", "scene", "method"].contains(&r.column())
                        || VALIDATE_COLUMNS.contains(&r.column())))
            {
                return Err(err(
                    format!("record[{i}]"),
                    format!("column '{}' is taken", r.column()),
                ));
            }
        }
        let plan = Plan {
            spec,
            base,
            fields,
            values,
            catalogue,
            validation,
        };
        let columns = plan.columns();
        for (f, fig) in plan.spec.figures.iter().enumerate() {
            if fig.panels.is_empty() {
                return Err(err(format!("figures[{f}]"), "has no panels"));
            }
            // The size, before any point is computed (a figure too large to draw would
            // otherwise fail after the sweep has run).
            let (w, h) = (
                fig.panel_width.unwrap_or(super::charts::PANEL_PX.0),
                fig.height.unwrap_or(super::charts::PANEL_PX.1),
            );
            let (min, max) = (crate::plot::MIN_PANEL, crate::plot::MAX_SIDE);
            if w < min.0 || h < min.1 {
                return Err(err(
                    format!("figures[{f}]"),
                    format!(
                        "panels of {w} x {h} px are too small to label: use at least {} x {} px",
                        min.0, min.1
                    ),
                ));
            }
            if (fig.panels.len() as u64) * u64::from(w) > u64::from(max) || h > max {
                return Err(err(
                    format!("figures[{f}]"),
                    format!(
                        "{} panels of {w} x {h} px exceed the largest figure, {max} px a side",
                        fig.panels.len()
                    ),
                ));
            }
            for (p, panel) in fig.panels.iter().enumerate() {
                let part = format!("figures[{f}].panels[{p}]");
                let mut used = vec![&panel.x, &panel.y];
                used.extend(panel.z.iter());
                used.extend(panel.divider.iter());
                used.extend(panel.vline.iter());
                used.extend(panel.series.iter());
                used.extend(panel.filter.keys());
                used.extend(panel.worst_over.iter());
                used.extend(panel.label_columns.iter());
                used.extend(panel.highlight.keys());
                for c in used {
                    if !columns.contains(c) {
                        return Err(err(
                            part,
                            format!("column '{c}' is neither an axis nor recorded"),
                        ));
                    }
                }
                match panel.kind.as_str() {
                    "heatmap" if panel.z.is_none() => return Err(err(part, "a heatmap needs z")),
                    "heatmap" | "lines" | "scatter" => {}
                    other => {
                        return Err(err(
                            part,
                            format!("kind '{other}' is not heatmap, lines or scatter"),
                        ));
                    }
                }
            }
        }
        Ok(plan)
    }

    /// Number of design points.
    pub fn len(&self) -> usize {
        self.values.iter().map(Vec::len).product()
    }

    /// Rows per design point: one, or one per (scene, method) when validating.
    pub fn rows_per_point(&self) -> usize {
        self.validation
            .as_ref()
            .map_or(1, |v| v.scenes.len() * v.plan.methods.len())
    }

    /// Number of rows (the CSV's, and the index space of [`crate::sweep::Row::index`]).
    pub fn row_count(&self) -> usize {
        self.len() * self.rows_per_point()
    }

    /// Number of jobs: units computed together (a design point, or a design point on one
    /// scene when validating: its methods share a reference).
    pub fn job_count(&self) -> usize {
        self.len() * self.validation.as_ref().map_or(1, |v| v.scenes.len())
    }

    /// Rows per job.
    pub fn rows_per_job(&self) -> usize {
        self.validation.as_ref().map_or(1, |v| v.plan.methods.len())
    }

    /// The rows job `job` computes.
    pub fn job_rows(&self, job: usize) -> std::ops::Range<usize> {
        let n = self.rows_per_job();
        job * n..(job + 1) * n
    }

    /// The job that computes row `row`.
    pub fn job_of_row(&self, row: usize) -> usize {
        row / self.rows_per_job()
    }

    /// Whether the plan has no points (never, for a valid plan).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// CSV columns: `point`, the axes, the recorded metrics, `unmet`, `error`. When
    /// validating: `row`, `point`, the axes, `scene`, `method`, the recorded metrics, the
    /// validation's ([`VALIDATE_COLUMNS`]), `unmet`, `error`.
    pub fn columns(&self) -> Vec<String> {
        let mut c = Vec::new();
        if self.validation.is_some() {
            c.push("row".to_string());
        }
        c.push("point".to_string());
        c.extend(self.fields.iter().cloned());
        if self.validation.is_some() {
            c.push("scene".into());
            c.push("method".into());
        }
        c.extend(self.spec.record.iter().map(|r| r.column().to_string()));
        if self.validation.is_some() {
            c.extend(VALIDATE_COLUMNS.iter().map(|s| s.to_string()));
        }
        c.push("unmet".into());
        c.push("error".into());
        c
    }

    /// The axis values of point `index`.
    pub fn point(&self, index: usize) -> Vec<&AxisValue> {
        let mut rest = index;
        let mut out = vec![&self.values[0][0]; self.values.len()];
        for (k, vals) in self.values.iter().enumerate().rev() {
            out[k] = &vals[rest % vals.len()];
            rest /= vals.len();
        }
        out
    }

    /// The design spec of point `index`: the base with each axis value applied, slowest
    /// axis first, except that `width_mm` is applied last (it needs the point's pitch).
    pub fn design_spec(&self, index: usize) -> Result<DesignSpec, String> {
        let mut spec = self.base.clone();
        let point = self.point(index);
        let mut order: Vec<usize> = (0..point.len()).collect();
        order.sort_by_key(|&k| self.fields[k] == "width_mm");
        for k in order {
            apply(&mut spec, &self.fields[k], point[k], &self.catalogue)?;
        }
        Ok(spec)
    }
}

/// The most values one axis holds (they are expanded up front: at most some 24 MB).
pub const MAX_AXIS_VALUES: usize = 1_000_000;

/// The most rows a sweep has in all (points are computed from their index, so only this
/// bound keeps the index space and its products within a `usize`).
pub const MAX_SWEEP_ROWS: usize = 1_000_000_000_000;

fn expand(axis: &Axis, base: &DesignSpec, catalogue: &[Slm]) -> Result<Vec<AxisValue>, String> {
    let field = axis.field.as_str();
    let range = match (axis.from, axis.to, axis.steps) {
        (None, None, None) => None,
        (Some(a), Some(b), Some(n)) => Some((a, b, n)),
        (Some(a), None, None) => Some((a, a, 1)),
        _ => return Err("a range needs from, to and steps".into()),
    };
    if range.is_some() == axis.values.is_some() {
        return Err("give either values or from/to/steps".into());
    }
    if let Some((a, b, n)) = range {
        if !NUMERIC_FIELDS.contains(&field) {
            return Err(format!(
                "a range applies only to numeric fields ({})",
                NUMERIC_FIELDS.join(", ")
            ));
        }
        if !(a.is_finite() && b.is_finite()) {
            return Err("from and to must be finite".into());
        }
        if n == 0 || (n == 1 && a != b) {
            return Err("steps must be at least 2 for a range (1 with from alone)".into());
        }
        if n > MAX_AXIS_VALUES {
            return Err(format!(
                "steps {n} is above the limit of {MAX_AXIS_VALUES} values per axis (each is held in memory); split the range or use more axes"
            ));
        }
        let log = match axis.scale.as_deref().unwrap_or("linear") {
            "linear" => false,
            "log" => true,
            other => return Err(format!("scale '{other}' is not linear or log")),
        };
        if log && (a <= 0.0 || b <= 0.0) {
            return Err("a log range needs positive from and to".into());
        }
        return Ok((0..n)
            .map(|i| {
                let t = if n == 1 {
                    0.0
                } else {
                    i as f64 / (n - 1) as f64
                };
                AxisValue::Number(if log {
                    (a.ln() + t * (b.ln() - a.ln())).exp()
                } else {
                    a + t * (b - a)
                })
            })
            .collect());
    }
    let values = axis.values.as_ref().expect("checked above");
    let list = match values {
        toml::Value::Array(a) => a.clone(),
        other => vec![other.clone()],
    };
    match field {
        "slm" => {
            if values.as_str() == Some("all") {
                return Ok(catalogue
                    .iter()
                    .map(|s| AxisValue::Text(s.name.clone()))
                    .collect());
            }
            list.iter()
                .map(|v| {
                    let name = v.as_str().ok_or("slm values are catalogue names")?;
                    let s = catalogue::find(catalogue, name)
                        .ok_or_else(|| format!("'{name}' is not in the catalogue"))?;
                    Ok(AxisValue::Text(s.name.clone()))
                })
                .collect()
        }
        "hogel_px" => {
            if values.as_str() == Some("divisors") {
                let res = base
                    .resolution
                    .as_deref()
                    .ok_or("hogel_px = \"divisors\" needs a base resolution")?;
                let tiles = base.tiles.as_deref().unwrap_or("1x1");
                let g = parse_grid("resolution", res).map_err(|e| e.to_string())?;
                let t = parse_grid("tiles", tiles).map_err(|e| e.to_string())?;
                let (w, h) = (g.x.checked_mul(t.x), g.y.checked_mul(t.y));
                let (Some(w), Some(h)) = (w, h) else {
                    return Err(format!(
                        "the resolution {res} times the tiles {tiles} is beyond any SLM"
                    ));
                };
                let common = gcd(w, h);
                let min = axis.min.unwrap_or(1);
                return Ok(divisors(common)
                    .into_iter()
                    .filter(|&d| d >= min)
                    .map(|d| AxisValue::Number(d as f64))
                    .collect());
            }
            numbers(&list).map(|v| v.into_iter().map(AxisValue::Number).collect())
        }
        "hogels" | "tiles" => list
            .iter()
            .map(|v| {
                let t = v.as_str().ok_or("values are \"MxN\" strings")?;
                parse_grid("values", t).map_err(|e| e.to_string())?;
                Ok(AxisValue::Text(t.to_string()))
            })
            .collect(),
        "depth_range_mm" => list
            .iter()
            .map(
                |v| match numbers(v.as_array().map(Vec::as_slice).unwrap_or(&[]))?.as_slice() {
                    [a, b] => Ok(AxisValue::Pair(*a, *b)),
                    _ => Err("depth_range_mm values are [near, far] pairs".to_string()),
                },
            )
            .collect(),
        f if NUMERIC_FIELDS.contains(&f) => {
            numbers(&list).map(|v| v.into_iter().map(AxisValue::Number).collect())
        }
        other => Err(format!(
            "'{other}' is not a field a sweep can vary ({}, depth_range_mm, slm, hogel_px, hogels, tiles)",
            NUMERIC_FIELDS.join(", ")
        )),
    }
}

fn numbers(list: &[toml::Value]) -> Result<Vec<f64>, String> {
    list.iter()
        .map(|v| {
            v.as_float()
                .or_else(|| v.as_integer().map(|i| i as f64))
                .ok_or_else(|| format!("'{v}' is not a number"))
                .and_then(|x| {
                    if x.is_finite() {
                        Ok(x)
                    } else {
                        Err(format!("'{v}' is not a finite number"))
                    }
                })
        })
        .collect()
}

fn apply(
    spec: &mut DesignSpec,
    field: &str,
    value: &AxisValue,
    catalogue: &[Slm],
) -> Result<(), String> {
    let number = || match value {
        AxisValue::Number(v) => Ok(*v),
        _ => Err(format!("{field} takes a number")),
    };
    match field {
        "pitch_um" => spec.pitch_um = Some(number()?),
        "focal_length_mm" => spec.focal_length_mm = Some(number()?),
        "eye_box_mm" => spec.eye_box_mm = Some(number()?),
        "f_number_min" => spec.f_number_min = Some(number()?),
        "point_depth_mm" => spec.point_depth_mm = Some(number()?),
        "point_x_mm" => spec.point_x_mm = Some(number()?),
        "eye_relief_mm" => spec.eye_relief_mm = Some(number()?),
        "angular_sampling_ppd" => spec.angular_sampling_ppd = Some(number()?),
        "wavelength_nm" => spec.wavelength_nm = Some(vec![number()?]),
        "depth_range_mm" => match value {
            AxisValue::Pair(a, b) => spec.depth_range_mm = Some(vec![*a, *b]),
            _ => return Err("depth_range_mm takes a pair".into()),
        },
        "width_mm" => {
            let pitch = spec.pitch_um.ok_or("width_mm needs a pitch")?;
            let res = spec.resolution.as_deref().unwrap_or("16x9");
            let g = parse_grid("resolution", res).map_err(|e| e.to_string())?;
            let cols = (number()? * 1e3 / pitch).round().max(1.0);
            let rows = (cols * g.y as f64 / g.x as f64).round().max(1.0);
            spec.resolution = Some(format!("{cols}x{rows}"));
            spec.tiles = Some("1x1".into());
            spec.hogels = None;
        }
        "slm" => {
            let AxisValue::Text(name) = value else {
                return Err("slm takes a name".into());
            };
            let s = catalogue::find(catalogue, name)
                .ok_or_else(|| format!("'{name}' is not in the catalogue"))?;
            s.apply(spec);
            spec.hogels = None;
        }
        "hogel_px" => {
            let px = number()? as u32;
            let res = spec
                .resolution
                .as_deref()
                .ok_or("hogel_px needs a resolution")?;
            let g = parse_grid("resolution", res).map_err(|e| e.to_string())?;
            let t = parse_grid("tiles", spec.tiles.as_deref().unwrap_or("1x1"))
                .map_err(|e| e.to_string())?;
            let (Some(w), Some(h)) = (g.x.checked_mul(t.x), g.y.checked_mul(t.y)) else {
                return Err(format!(
                    "the resolution {res} times the tiles is beyond any SLM"
                ));
            };
            if px == 0 || !w.is_multiple_of(px) || !h.is_multiple_of(px) {
                return Err(format!("hogel_px {px} does not divide {w}x{h}"));
            }
            spec.hogels = Some(format!("{}x{}", w / px, h / px));
        }
        "hogels" | "tiles" => {
            let AxisValue::Text(t) = value else {
                return Err(format!("{field} takes MxN"));
            };
            if field == "hogels" {
                spec.hogels = Some(t.clone());
            } else {
                spec.tiles = Some(t.clone());
            }
        }
        other => return Err(format!("'{other}' cannot be swept")),
    }
    Ok(())
}
