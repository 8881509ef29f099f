//! Computing one sweep point: the design at that point, evaluated, its recorded metrics as CSV
//! cells. Pure: no files, no printing.

use serde_json::Value;

use super::spec::{Plan, format_number};
use super::table::Row;
use crate::display::{Design, evaluate};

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
        Some(Value::Number(n)) => Ok(n.as_f64().map(format_number).unwrap_or_default()),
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
                    Some(l) => format!("{}@{}nm", u.requirement, format_number(l)),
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
