//! `holodesign._native`: the library's entry points for the Python package. Each function
//! takes what the command line takes (a design by name, file or keys; a scene by name; method
//! labels) and returns what the command writes, as NumPy arrays or as the same JSON text
//! (`holodesign/__init__.py` turns it into dicts). Long work runs without the GIL. Errors are
//! `holodesign.HolodesignError` (a `ValueError`) carrying the field they are about.

use holodesign::cgh::{Hologram, Method, SlmGrid};
use holodesign::display::metrics::to_nm as nm;
use holodesign::display::{Design, DesignSpec, InputError, evaluate};
use holodesign::propagation::{AngularSpectrum, Padding, Propagation};
use holodesign::reconstruct::{Eye, Setup, view_stack};
use holodesign::sweep::{Plan, SweepSpec, run};
use holodesign::validate::options::Options;
use holodesign::{catalogue, inputs, pipeline};
use num_complex::{Complex32, Complex64};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

pyo3::create_exception!(
    holodesign,
    HolodesignError,
    PyValueError,
    "An input holodesign refuses. `field` names the input (a design key such as `pitch_um`, \
     or `scene`, `method`, `focus_mm`, ...); the message says what is wrong and what to give."
);

/// The field an error message is about: the text before its first colon when that is a
/// name (or a comma-separated list of names), else `None`.
fn field_of(message: &str) -> Option<&str> {
    let head = message.split(':').next()?;
    let is_name = |s: &str| {
        !s.is_empty()
            && s.chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_' || c == '.')
    };
    (head.split(", ").all(is_name)).then_some(head)
}

/// A `HolodesignError` with `field` set.
fn refuse(py: Python<'_>, field: Option<&str>, message: String) -> PyErr {
    let err = HolodesignError::new_err(message);
    // Setting an attribute on a fresh exception instance cannot fail but for memory.
    let _ = err.value(py).setattr("field", field);
    err
}

/// Any library error as a `HolodesignError`, its field read from the message.
fn error(py: Python<'_>, e: impl std::fmt::Display) -> PyErr {
    let message = e.to_string();
    let field = field_of(&message).map(str::to_owned);
    refuse(py, field.as_deref(), message)
}

fn input_error(py: Python<'_>, e: InputError) -> PyErr {
    refuse(py, Some(e.field), e.to_string())
}

/// Keys that do not deserialize: the unknown or missing key named as the field, else `whole`.
fn json_error(py: Python<'_>, e: &serde_json::Error, whole: &str) -> PyErr {
    let message = e.to_string();
    let field = ["unknown field `", "missing field `"]
        .iter()
        .find_map(|p| message.strip_prefix(p))
        .and_then(|rest| rest.split('`').next())
        .unwrap_or(whole)
        .to_owned();
    refuse(py, Some(&field), format!("{field}: {message}"))
}

/// The design spec a call names: `base` (a built-in name or a TOML file) overlaid with the
/// keys of `keys_json` (a design file's keys as JSON; `"eyepiece": null` removes the base's). Without a base: the prototype when no
/// key is given, else plain defaults under the keys, as the command line's flags do.
fn spec_of(py: Python<'_>, base: Option<&str>, keys_json: &str) -> PyResult<DesignSpec> {
    let keys: DesignSpec =
        serde_json::from_str(keys_json).map_err(|e| json_error(py, &e, "design"))?;
    // `eyepiece: None` removes the base's eyepiece, as `--no-eyepiece` does.
    let no_eyepiece = serde_json::from_str::<serde_json::Value>(keys_json)
        .ok()
        .and_then(|v| v.get("eyepiece").map(serde_json::Value::is_null))
        .unwrap_or(false);
    let base = match base {
        Some(name_or_path) => inputs::design_spec(name_or_path).map_err(|e| input_error(py, e))?,
        None if keys == DesignSpec::default() && !no_eyepiece => DesignSpec::prototype(),
        None => DesignSpec::default(),
    };
    let mut spec = base.overlay(&keys);
    if no_eyepiece {
        spec.eyepiece = None;
    }
    Ok(spec)
}

fn design_of(py: Python<'_>, base: Option<&str>, keys_json: &str) -> PyResult<Design> {
    Design::from_spec(&spec_of(py, base, keys_json)?).map_err(|e| input_error(py, e))
}

/// The design spec as JSON (the keys of a design file, resolved).
#[pyfunction]
#[pyo3(signature = (base, keys_json))]
fn design_spec(py: Python<'_>, base: Option<&str>, keys_json: &str) -> PyResult<String> {
    let spec = spec_of(py, base, keys_json)?;
    serde_json::to_string(&spec).map_err(|e| error(py, e))
}

/// `model --json` of a design, as JSON text.
#[pyfunction]
#[pyo3(signature = (base, keys_json))]
fn model(py: Python<'_>, base: Option<&str>, keys_json: &str) -> PyResult<String> {
    let design = design_of(py, base, keys_json)?;
    serde_json::to_string_pretty(&evaluate(&design)).map_err(|e| error(py, e))
}

/// A sweep spec (TOML text, or JSON text when `is_json`) run whole: the column names and
/// every row's cells, as `sweep` writes them to `data.csv`, in point order.
#[pyfunction]
#[pyo3(signature = (spec_text, is_json))]
fn sweep(
    py: Python<'_>,
    spec_text: &str,
    is_json: bool,
) -> PyResult<(Vec<String>, Vec<Vec<String>>)> {
    let spec: SweepSpec = if is_json {
        serde_json::from_str(spec_text).map_err(|e| json_error(py, &e, "sweep"))?
    } else {
        toml::from_str(spec_text)
            .map_err(|e| refuse(py, Some("sweep"), format!("sweep spec: {e}")))?
    };
    let plan = Plan::new(spec, catalogue::builtin()).map_err(|e| error(py, e))?;
    let columns = plan.columns();
    let rows = py.detach(|| {
        (0..plan.job_count())
            .into_par_iter()
            .flat_map_iter(|job| run::compute_job(&plan, job, &mut |_| {}))
            .map(|row| row.cells)
            .collect::<Vec<_>>()
    });
    Ok((columns, rows))
}

/// One field as a 2-D array: complex64 or complex128.
fn field_array(py: Python<'_>, h: &Hologram, complex64: bool) -> PyResult<Py<PyAny>> {
    let shape = (h.height as usize, h.width as usize);
    Ok(if complex64 {
        let v: Vec<Complex32> = h
            .field
            .iter()
            .map(|z| Complex32::new(z.re as f32, z.im as f32))
            .collect();
        let a = Array2::from_shape_vec(shape, v).map_err(|e| error(py, e))?;
        a.into_pyarray(py).into_any().unbind()
    } else {
        let a = Array2::from_shape_vec(shape, h.field.clone()).map_err(|e| error(py, e))?;
        a.into_pyarray(py).into_any().unbind()
    })
}

/// The whole SLM's holograms of a scene by one method, per wavelength in the design's order:
/// `(wavelength_nm, field)` with the field rows × columns.
#[pyfunction]
#[pyo3(signature = (base, keys_json, scene, method, phases, seed, fit, complex64))]
#[allow(clippy::too_many_arguments)]
fn hologram(
    py: Python<'_>,
    base: Option<&str>,
    keys_json: &str,
    scene: &str,
    method: Option<&str>,
    phases: &str,
    seed: u64,
    fit: bool,
    complex64: bool,
) -> PyResult<Vec<(f64, Py<PyAny>)>> {
    let design = design_of(py, base, keys_json)?;
    let holograms = computed(py, &design, scene, method, phases, seed, fit)?;
    holograms
        .iter()
        .map(|h| Ok((nm(h.wavelength_m), field_array(py, h, complex64)?)))
        .collect()
}

/// The holograms `hologram` computes, without the GIL.
fn computed(
    py: Python<'_>,
    design: &Design,
    scene: &str,
    method: Option<&str>,
    phases: &str,
    seed: u64,
    fit: bool,
) -> PyResult<Vec<Hologram>> {
    let method = match method {
        None => Method::paper(),
        Some(label) => label.parse::<Method>().map_err(|e| error(py, e))?,
    };
    let phases = inputs::phases(phases, seed).map_err(|e| input_error(py, e))?;
    let scene = inputs::scene(scene, fit, design).map_err(|e| error(py, e))?;
    py.detach(|| pipeline::holograms(design, &scene, &method, phases, None))
        .map(|c| c.holograms)
        .map_err(|e| error(py, e))
}

/// A 2-D complex array read as complex128 samples, row-major; whether it was complex64.
fn read_field(
    py: Python<'_>,
    field: &Bound<'_, PyAny>,
) -> PyResult<(Vec<Complex64>, usize, usize, bool)> {
    if let Ok(a) = field.extract::<PyReadonlyArray2<'_, Complex64>>() {
        let [rows, columns] = [a.shape()[0], a.shape()[1]];
        return Ok((a.as_array().iter().copied().collect(), rows, columns, false));
    }
    if let Ok(a) = field.extract::<PyReadonlyArray2<'_, Complex32>>() {
        let [rows, columns] = [a.shape()[0], a.shape()[1]];
        let v = a
            .as_array()
            .iter()
            .map(|z| Complex64::new(z.re as f64, z.im as f64))
            .collect();
        return Ok((v, rows, columns, true));
    }
    Err(refuse(
        py,
        Some("field"),
        "field: give a 2-D complex128 or complex64 NumPy array (rows along y, columns along x)"
            .into(),
    ))
}

/// Band-limited angular-spectrum propagation of `field` by `distance_mm`: the propagated
/// field, in the input's dtype, as `holodesign propagate` computes it.
#[pyfunction]
#[pyo3(signature = (field, distance_mm, pitch_um, wavelength_nm, padding))]
fn propagate(
    py: Python<'_>,
    field: &Bound<'_, PyAny>,
    distance_mm: f64,
    pitch_um: f64,
    wavelength_nm: f64,
    padding: &str,
) -> PyResult<Py<PyAny>> {
    let padding = match padding {
        "double" => Padding::Double,
        "none" => Padding::None,
        other => {
            return Err(refuse(
                py,
                Some("padding"),
                format!("padding: '{other}' is not double or none"),
            ));
        }
    };
    let (mut values, rows, columns, was32) = read_field(py, field)?;
    let setup = Propagation::in_user_units(columns, rows, pitch_um, wavelength_nm, distance_mm)
        .map_err(|e| input_error(py, e))?;
    let plan = AngularSpectrum::new(&setup, padding).map_err(|e| error(py, e))?;
    py.detach(|| plan.propagate_with_scratch(&mut values, &mut plan.scratch()))
        .map_err(|e| error(py, e))?;
    if let Some(k) = values
        .iter()
        .position(|z| !(z.re.is_finite() && z.im.is_finite()))
    {
        return Err(refuse(
            py,
            Some("field"),
            format!(
                "field: the propagated field overflowed at sample {k} (row {}, column {}); scale the field down",
                k / columns,
                k % columns
            ),
        ));
    }
    let h = Hologram {
        x0: 0,
        y0: 0,
        width: columns as u32,
        height: rows as u32,
        wavelength_m: setup.wavelength_m,
        field: values,
    };
    field_array(py, &h, was32)
}

/// What the eye sees: one dict per wavelength (in the design's order) and focus depth (in
/// the order given), as `reconstruct` lists them in `index.json`: the intensity (`image`,
/// |E|² in the focus plane, rows × columns, row 0 at the top), where it is (`pitch_um`,
/// `x0_mm`, `y0_mm`: the first pixel's centre; the pitch changes with the depth on the
/// Fresnel route) and how it was made. The holograms are `holograms` (one 2-D complex array per wavelength, the SLM's
/// size) or computed from `scene`.
#[pyfunction]
#[pyo3(signature = (base, keys_json, holograms, scene, method, phases, seed, fit, focus_mm, pupil_mm, pupil_at_mm, oversample))]
#[allow(clippy::too_many_arguments)]
fn reconstruct<'py>(
    py: Python<'py>,
    base: Option<&str>,
    keys_json: &str,
    holograms: Option<Vec<Bound<'py, PyAny>>>,
    scene: Option<&str>,
    method: Option<&str>,
    phases: &str,
    seed: u64,
    fit: bool,
    focus_mm: Vec<f64>,
    pupil_mm: f64,
    pupil_at_mm: (f64, f64),
    oversample: usize,
) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let design = design_of(py, base, keys_json)?;
    if focus_mm.is_empty() {
        return Err(refuse(
            py,
            Some("focus_mm"),
            "focus_mm: give at least one focus depth, mm behind the SLM".into(),
        ));
    }
    let holograms = match (holograms, scene) {
        (Some(arrays), None) => read_holograms(py, &design, &arrays)?,
        (None, Some(scene)) => computed(py, &design, scene, method, phases, seed, fit)?,
        _ => {
            return Err(refuse(
                py,
                Some("holograms, scene"),
                "holograms, scene: give one of them: the holograms, or a scene to compute them from".into(),
            ));
        }
    };
    let setup = Setup::of_design(&design, oversample);
    let eye = Eye {
        pupil_diameter_m: pupil_mm * 1e-3,
        pupil_centre_m: (pupil_at_mm.0 * 1e-3, pupil_at_mm.1 * 1e-3),
        focus_depth_m: focus_mm[0] * 1e-3,
    };
    let depths_m: Vec<f64> = focus_mm.iter().map(|d| d * 1e-3).collect();
    let stacks = py
        .detach(|| {
            holograms
                .iter()
                .map(|h| view_stack(h, &setup, &eye, &depths_m))
                .collect::<Result<Vec<_>, _>>()
        })
        .map_err(|e| error(py, e))?;
    let mut out = Vec::new();
    for s in &stacks {
        for v in &s.views {
            let (w, h) = (v.image.width(), v.image.height());
            let image = Array2::from_shape_vec((h, w), v.image.data().to_vec())
                .map_err(|e| error(py, e))?;
            let d = PyDict::new(py);
            d.set_item("wavelength_nm", nm(s.wavelength_m))?;
            d.set_item("focus_mm", v.focus_depth_m * 1e3)?;
            d.set_item("image", image.into_pyarray(py))?;
            d.set_item("pitch_um", v.geometry.pitch_m * 1e6)?;
            d.set_item("x0_mm", v.geometry.x0_m * 1e3)?;
            d.set_item("y0_mm", v.geometry.y0_m * 1e3)?;
            d.set_item("to_pupil", v.to_pupil.key())?;
            d.set_item("to_focus", v.to_focus.key())?;
            d.set_item("pupil_clipped", v.pupil_clipped)?;
            out.push(d);
        }
    }
    Ok(out)
}

/// The given holograms, one per wavelength, each the SLM's size.
fn read_holograms(
    py: Python<'_>,
    design: &Design,
    arrays: &[Bound<'_, PyAny>],
) -> PyResult<Vec<Hologram>> {
    let wavelengths = &design.wavelengths_m;
    if arrays.len() != wavelengths.len() {
        return Err(refuse(
            py,
            Some("holograms"),
            format!(
                "holograms: {} array(s) for {} wavelength(s); give one per wavelength, in the design's order",
                arrays.len(),
                wavelengths.len()
            ),
        ));
    }
    let slm = SlmGrid::of(design).pixels;
    arrays
        .iter()
        .zip(wavelengths)
        .map(|(a, &l)| {
            let (field, rows, columns, _) = read_field(py, a)?;
            if (rows, columns) != (slm.y as usize, slm.x as usize) {
                return Err(refuse(
                    py,
                    Some("holograms"),
                    format!(
                        "holograms: an array of {rows} rows × {columns} columns, but the design's SLM is {} × {}",
                        slm.y, slm.x
                    ),
                ));
            }
            Ok(Hologram {
                x0: 0,
                y0: 0,
                width: slm.x,
                height: slm.y,
                wavelength_m: l,
                field,
            })
        })
        .collect()
}

/// `validate --json` of a design, a scene and the options (JSON of
/// [`holodesign::validate::options::Options`]), as JSON text.
#[pyfunction]
#[pyo3(signature = (base, keys_json, scene, fit, options_json))]
fn validate(
    py: Python<'_>,
    base: Option<&str>,
    keys_json: &str,
    scene: &str,
    fit: bool,
    options_json: &str,
) -> PyResult<String> {
    let design = design_of(py, base, keys_json)?;
    let options: Options =
        serde_json::from_str(options_json).map_err(|e| json_error(py, &e, "options"))?;
    let plan = options.plan().map_err(|e| input_error(py, e))?;
    let scene = inputs::scene(scene, fit, &design).map_err(|e| error(py, e))?;
    let report = py
        .detach(|| holodesign::validate::validate(&design, &scene, &plan, |_| {}))
        .map_err(|e| error(py, e))?;
    serde_json::to_string_pretty(&report).map_err(|e| error(py, e))
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("HolodesignError", m.py().get_type::<HolodesignError>())?;
    m.add_function(wrap_pyfunction!(design_spec, m)?)?;
    m.add_function(wrap_pyfunction!(model, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(hologram, m)?)?;
    m.add_function(wrap_pyfunction!(propagate, m)?)?;
    m.add_function(wrap_pyfunction!(reconstruct, m)?)?;
    m.add_function(wrap_pyfunction!(validate, m)?)?;
    Ok(())
}
