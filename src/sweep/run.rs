//! Computing one sweep point: the design at that point, evaluated, its recorded metrics as CSV
//! cells. Pure: no files, no printing.

use serde_json::Value;

use super::spec::Plan;
use super::table::Row;
use crate::display::{Design, evaluate};
use crate::format;

/// Follow a dotted report path (`effective_slm.width_mm`, `per_wavelength.2.eye_box_mm`).
pub fn lookup<'a>(value: &'a Value, path: &str) -> Option<&'a Value> {
    path.split('.').try_fold(value, |v, key| match v {
        Value::Object(map) => map.get(key),
        Value::Array(items) => key.parse::<usize>().ok().and_then(|i| items.get(i)),
        _ => None,
    })
}

fn cell(value: Option<&Value>) -> Result<String, String> {
    match value {
        None => Err("no such key".into()),
        Some(Value::Null) => Ok(String::new()),
        Some(Value::Bool(b)) => Ok(b.to_string()),
        Some(Value::Number(n)) => Ok(n.as_f64().map(format::shortest).unwrap_or_default()),
        Some(Value::String(s)) => Ok(s.clone()),
        Some(other) => Ok(other.to_string()),
    }
}

/// Compute point `index` of a plan. A design the model refuses (say a pitch below λ/2 at that
/// point) becomes a row with empty metrics and the reason in `error`.
pub fn compute(plan: &Plan, index: usize) -> Row {
    let mut cells = vec![index.to_string()];
    cells.extend(plan.point(index).iter().map(|v| v.cell()));
    let n_record = plan.spec.record.len();
    let outcome = plan
        .design_spec(index)
        .and_then(|spec| Design::from_spec(&spec).map_err(|e| e.to_string()))
        .and_then(|design| {
            let report = evaluate(&design);
            let value = serde_json::to_value(&report).map_err(|e| e.to_string())?;
            let mut out = Vec::with_capacity(n_record);
            for r in &plan.spec.record {
                out.push(
                    cell(lookup(&value, r.path()))
                        .map_err(|e| format!("record '{}': {e}", r.path()))?,
                );
            }
            let unmet = report
                .unmet
                .iter()
                .map(|u| match u.wavelength_nm {
                    Some(l) => format!("{}@{}nm", u.requirement, format::shortest(l)),
                    None => u.requirement.to_string(),
                })
                .collect::<Vec<_>>()
                .join(";");
            Ok((out, unmet))
        });
    match outcome {
        Ok((metrics, unmet)) => {
            cells.extend(metrics);
            cells.push(unmet);
            cells.push(String::new());
        }
        Err(reason) => {
            cells.extend(std::iter::repeat_n(String::new(), n_record + 1));
            cells.push(reason);
        }
    }
    Row { index, cells }
}

/// Compute job `job` of a plan (see [`Plan::job_count`]): the point's row, or, when the plan
/// validates, the point validated on one scene, one row per method. `progress` gets a short
/// note after each validation step. A design or scene the tool refuses becomes rows with
/// empty figures and the reason in `error`.
pub fn compute_job(plan: &Plan, job: usize, progress: &mut dyn FnMut(&str)) -> Vec<Row> {
    let Some(validation) = &plan.validation else {
        return vec![compute(plan, job)];
    };
    let n_scenes = validation.scenes.len();
    let (point, scene_index) = (job / n_scenes, job % n_scenes);
    let scene_name = &validation.scenes[scene_index];
    let analytic = compute(plan, point);
    // The analytic row: point, axes, recorded metrics, unmet, error.
    let n_axes = plan.fields.len();
    let n_record = plan.spec.record.len();
    let axes = &analytic.cells[1..1 + n_axes];
    let record = &analytic.cells[1 + n_axes..1 + n_axes + n_record];
    let unmet = &analytic.cells[1 + n_axes + n_record];
    let analytic_error = analytic.cells.last().cloned().unwrap_or_default();
    let outcome: Result<Vec<Vec<String>>, String> = if !analytic_error.is_empty() {
        Err(analytic_error)
    } else {
        validated(plan, validation, point, scene_name, progress)
    };
    let n_methods = validation.plan.methods.len();
    plan.job_rows(job)
        .zip(0..n_methods)
        .map(|(row, m)| {
            let mut cells = vec![row.to_string(), point.to_string()];
            cells.extend(axes.iter().cloned());
            cells.push(scene_name.clone());
            cells.push(validation.plan.methods[m].label());
            cells.extend(record.iter().cloned());
            match &outcome {
                Ok(figures) => {
                    cells.extend(figures[m].iter().cloned());
                    cells.push(unmet.clone());
                    cells.push(String::new());
                }
                Err(reason) => {
                    cells.extend(std::iter::repeat_n(
                        String::new(),
                        super::spec::VALIDATE_COLUMNS.len(),
                    ));
                    cells.push(unmet.clone());
                    cells.push(reason.clone());
                }
            }
            Row { index: row, cells }
        })
        .collect()
}

/// The period (SLM pixels) of the hogel corners that every point of the sweep with `design`'s
/// SLM shares: the validation then compares those points on the same pixels (a sweep over
/// hogel grids would otherwise compare each grid where its own corner nearest the centre
/// lies: 16x9 and 32x18 on the prototype 120 px apart, one crop on the occluders' depth step
/// and one beside it). `None` when no other point shares the SLM.
fn shared_corners(plan: &Plan, design: &Design) -> Option<(u32, u32)> {
    let pixels = |d: &Design| d.effective().ok().map(|e| e.pixels);
    let own = pixels(design)?;
    // A validated sweep is small; a huge one is not scanned.
    if plan.len() > 10_000 {
        return None;
    }
    let mut period = (1, 1);
    let mut others = 0;
    for p in 0..plan.len() {
        let Some(d) = plan
            .design_spec(p)
            .ok()
            .and_then(|s| Design::from_spec(&s).ok())
        else {
            continue;
        };
        if pixels(&d) != Some(own) || d.hogels.x == 0 || d.hogels.y == 0 {
            continue;
        }
        others += 1;
        period = (
            crate::validate::lcm(period.0, own.x / d.hogels.x),
            crate::validate::lcm(period.1, own.y / d.hogels.y),
        );
    }
    (others > 1).then_some(period)
}

/// The validation figures of each method at `point` on `scene_name`, in
/// [`super::spec::VALIDATE_COLUMNS`] order.
fn validated(
    plan: &Plan,
    validation: &super::spec::Validation,
    point: usize,
    scene_name: &str,
    progress: &mut dyn FnMut(&str),
) -> Result<Vec<Vec<String>>, String> {
    let spec = plan.design_spec(point)?;
    let design = Design::from_spec(&spec).map_err(|e| e.to_string())?;
    let params = crate::scene::SceneParams::for_design(&design);
    let scene = crate::scene::builtin(scene_name, &params).map_err(|e| e.to_string())?;
    let scene = if validation.fit {
        crate::scene::fit(&scene, &params)
    } else {
        scene
    };
    let vplan = crate::validate::Plan {
        align_px: shared_corners(plan, &design).or(validation.plan.align_px),
        ..validation.plan.clone()
    };
    let report = crate::validate::validate(&design, &scene, &vplan, |note| progress(note))
        .map_err(|e| e.to_string())?;
    Ok(report
        .methods
        .iter()
        .map(|m| {
            let sum = |f: fn(&crate::validate::Times) -> f64| {
                format::shortest(m.tiles.iter().map(|t| f(&t.times)).sum::<f64>())
            };
            vec![
                format::shortest(m.worst_psnr_db),
                format::shortest(m.worst_ssim),
                format::shortest(m.frame_s),
                format::shortest(m.pairs_per_s),
                m.passed.to_string(),
                sum(|t| t.render_s),
                sum(|t| t.cgh_s),
                sum(|t| t.reconstruct_s),
                m.frame_measured.to_string(),
            ]
        })
        .collect())
}
