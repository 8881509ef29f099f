"""holodesign: design near-eye holographic displays from Python.

The same library as the ``holodesign`` command, called directly: a design is given as a
built-in name (``"prototype"``), a TOML design file, a dict of design-file keys, or keyword
arguments with those names, each overriding the one before::

    import holodesign as hd
    hd.model({"pitch_um": 8, "resolution": "1920x1080", "wavelength_nm": [532]})
    hd.model("prototype", pitch_um=6.4)

Results are what the command writes: ``model`` the dict of ``model --json``, ``validate``
the dict of ``validate --json``, ``sweep`` the columns of ``data.csv`` as NumPy arrays,
``hologram``/``propagate``/``reconstruct`` complex and intensity arrays. Bad input raises
:class:`HolodesignError` (a ``ValueError``) whose ``field`` names the input. Long work runs
without the GIL, so other Python threads go on meanwhile.
"""

from __future__ import annotations

import json
import os
from typing import Any, Mapping, Optional, Sequence, Union

import numpy as np

from . import _native
from ._native import HolodesignError

__all__ = [
    "HolodesignError",
    "design_spec",
    "model",
    "sweep",
    "hologram",
    "propagate",
    "reconstruct",
    "validate",
]

# Errors raised here rather than by the library carry a field too.
HolodesignError.field = None


def _refuse(field: str, message: str) -> HolodesignError:
    err = HolodesignError(message)
    err.field = field
    return err


Design = Union[str, "os.PathLike[str]", Mapping[str, Any], None]


def _design(design: Design, keys: Mapping[str, Any]) -> tuple[Optional[str], str]:
    """The native call's (base, keys_json) for a design and keyword overrides."""
    if design is None or isinstance(design, Mapping):
        merged = dict(design or {})
        merged.update(keys)
        return None, json.dumps(merged)
    if isinstance(design, (str, os.PathLike)):
        return os.fspath(design), json.dumps(dict(keys))
    raise _refuse(
        "design",
        "design: give a built-in name, a TOML design file, a dict of design keys or None, "
        f"not {type(design).__name__}"
    )


def design_spec(design: Design = None, **keys: Any) -> dict:
    """The design spec ``design`` and ``keys`` name, resolved: the keys of a design file."""
    return json.loads(_native.design_spec(*_design(design, keys)))


def model(design: Design = None, **keys: Any) -> dict:
    """Evaluate a design with the analytic model: the dict ``holodesign model --json`` prints.

    ``model()`` is the built-in prototype; ``model({"pitch_um": 8, ...})`` fills the keys not
    given with plain defaults, as the command's flags do.
    """
    return json.loads(_native.model(*_design(design, keys)))


def _column(cells: Sequence[str]) -> np.ndarray:
    """A CSV column as a float64 array (empty cells NaN), or as strings when not numeric."""
    try:
        return np.array([float(c) if c != "" else np.nan for c in cells], dtype=np.float64)
    except ValueError:
        return np.array(cells, dtype=object)


def sweep(spec: Union[str, "os.PathLike[str]", Mapping[str, Any]], *, dataframe: Optional[bool] = None):
    """Run a sweep spec whole (a TOML file such as ``sweeps/pitch_vs_width.toml``, or a dict of
    the same keys): its ``data.csv`` columns as NumPy arrays, numeric columns float64 (an
    empty cell NaN), the others strings. With pandas installed (or ``dataframe=True``) a
    DataFrame of those columns; ``dataframe=False`` always gives the dict. No file is written.

    The whole spec runs in one call, on all cores, without a progress bar or a journal: for a
    spec that validates (minutes to hours), the command ``holodesign sweep SPEC`` shows its
    progress, resumes when interrupted and shards over a cluster.
    """
    if isinstance(spec, Mapping):
        columns, rows = _native.sweep(json.dumps(dict(spec)), True)
    elif isinstance(spec, (str, os.PathLike)):
        with open(os.fspath(spec), encoding="utf-8") as f:
            columns, rows = _native.sweep(f.read(), False)
    else:
        raise _refuse("sweep", f"sweep: give a sweep spec file or a dict, not {type(spec).__name__}")
    table = {name: _column([row[k] for row in rows]) for k, name in enumerate(columns)}
    if dataframe is False:
        return table
    try:
        import pandas
    except ImportError:
        if dataframe:
            raise
        return table
    return pandas.DataFrame(table)


def hologram(
    design: Design = None,
    scene: str = "bunny",
    method: Optional[str] = None,
    *,
    phases: str = "random",
    seed: int = 1,
    fit: bool = False,
    complex64: bool = False,
    **keys: Any,
) -> dict:
    """The whole SLM's hologram of ``scene`` by ``method`` (a label such as ``"stereogram"``,
    ``"olas/hop:w/4"``; default the paper's ``light-field/f32``), per wavelength: a dict from
    the wavelength in nm to a rows × columns complex128 array (complex64 with ``complex64``),
    equal to the ``.npy`` files ``holodesign hologram`` writes for the same inputs.
    """
    base, keys_json = _design(design, keys)
    return dict(_native.hologram(base, keys_json, scene, method, phases, seed, fit, complex64))


def propagate(
    field: np.ndarray,
    distance_mm: float,
    pitch_um: float,
    wavelength_nm: float,
    *,
    padding: str = "double",
) -> np.ndarray:
    """Band-limited angular-spectrum propagation of a 2-D complex field (rows along y) by
    ``distance_mm`` (negative: back toward −z), zero-padded to twice each side against
    wrap-around (``padding="none"`` does not pad). The result has the input's dtype
    (complex64 or complex128) and equals what ``holodesign propagate`` writes. Any byte
    order and memory order is taken.
    """
    field = np.asarray(field)
    if field.dtype.kind == "c" and not field.dtype.isnative:
        field = field.astype(field.dtype.newbyteorder("="))
    return _native.propagate(field, float(distance_mm), float(pitch_um), float(wavelength_nm), padding)


def reconstruct(
    design: Design = None,
    holograms: Union[None, Mapping[float, np.ndarray], Sequence[np.ndarray]] = None,
    *,
    focus_mm: Sequence[float],
    scene: Optional[str] = None,
    method: Optional[str] = None,
    phases: str = "random",
    seed: int = 1,
    fit: bool = False,
    pupil_mm: float = 4.0,
    pupil_at_mm: tuple[float, float] = (0.0, 0.0),
    oversample: int = 1,
    **keys: Any,
) -> list[dict]:
    """What an eye sees focused at ``focus_mm`` (mm behind the SLM), through a pupil of
    ``pupil_mm`` at ``pupil_at_mm`` in the eye box: one dict per wavelength (in the design's
    order) and depth (in the order given), the entries of ``reconstruct``'s ``index.json``:
    ``image`` (|E|², rows × columns, row 0 at the top), ``wavelength_nm``, ``focus_mm``,
    ``pitch_um``, ``x0_mm``/``y0_mm`` (the first pixel's centre; the pitch changes with the
    depth on the Fresnel route), ``to_pupil``/``to_focus`` (the propagation methods) and
    ``pupil_clipped``. The holograms are given (the dict ``hologram`` returns, or one array per
    wavelength in the design's order) or computed from ``scene`` by ``method``.
    """
    base, keys_json = _design(design, keys)
    if isinstance(holograms, Mapping):
        arrays: Optional[list] = [np.asarray(holograms[k]) for k in holograms]
    elif holograms is not None:
        arrays = [np.asarray(h) for h in holograms]
    else:
        arrays = None
    return _native.reconstruct(
        base,
        keys_json,
        arrays,
        scene,
        method,
        phases,
        seed,
        fit,
        [float(d) for d in focus_mm],
        float(pupil_mm),
        (float(pupil_at_mm[0]), float(pupil_at_mm[1])),
        int(oversample),
    )


def validate(
    design: Design = None,
    scene: str = "bunny",
    methods: Union[None, str, Sequence[str]] = None,
    *,
    fit: bool = False,
    design_keys: Optional[Mapping[str, Any]] = None,
    **options: Any,
) -> dict:
    """Validate methods (labels; default the paper's) on ``scene`` against the reference made
    from the scene alone: the dict ``holodesign validate --json`` prints. ``options`` are the
    command's flags with underscores (``tolerance_db``, ``sites``, ``tile_hogels``,
    ``focus_mm``, ``pupil_mm``, ``seed``, ``reference_px``, ``phases``, ``acuity_arcmin``,
    ``pupil_samples``, ``budget``, ``draws``, ``timing_s``, ``reference_hologram``); design
    keys go in ``design_keys``.
    """
    base, keys_json = _design(design, design_keys or {})
    if isinstance(methods, str):
        methods = [m for m in methods.split(",") if m]
    if methods is not None:
        options["methods"] = list(methods)
    return json.loads(_native.validate(base, keys_json, scene, fit, json.dumps(options)))
