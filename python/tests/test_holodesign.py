"""The Python package against the command line on the same inputs (equal JSON, `.npy` equal
bit for bit, the same sweep cells) and `propagate` against NumPy's own FFT.

The command is `$HOLODESIGN_BIN`, else the newest `target/{release,debug}/holodesign` of the
checkout. Heavy cases run on the 160x120-pixel design the Rust tests share (8 um, 2x2
hogels, 5 px/deg): the same physics as the prototype's, a few hundred times fewer pixels.
"""

from __future__ import annotations

import csv
import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import holodesign as hd

ROOT = Path(__file__).resolve().parents[2]

# The small design of tests/it/util.rs (SMALL_DESIGN), as flags and as keys.
SMALL = {
    "pitch_um": 8,
    "resolution": "160x120",
    "hogels": "2x2",
    "angular_sampling_ppd": 5,
}
SMALL_FLAGS = ["--pitch-um", "8", "--resolution", "160x120", "--hogels", "2x2", "--angular-sampling-ppd", "5"]


def holodesign_bin() -> str:
    given = os.environ.get("HOLODESIGN_BIN")
    if given:
        return given
    built = [p for p in (ROOT / "target" / k / "holodesign" for k in ("release", "debug")) if p.exists()]
    if not built:
        pytest.skip("no holodesign binary: build it (cargo build) or set HOLODESIGN_BIN")
    return str(max(built, key=lambda p: p.stat().st_mtime))


def cli(*args: str, cwd: Path | None = None) -> str:
    run = subprocess.run([holodesign_bin(), *args], capture_output=True, text=True, cwd=cwd)
    assert run.returncode == 0, f"holodesign {' '.join(args)}: {run.stderr}"
    return run.stdout


def same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()


# --- model ---------------------------------------------------------------------------------


def test_the_readme_line_prints_the_deflection():
    # The README's check: sin θ = λ/2p, 532 nm at 8 um: asin(0.03325) = 1.9055°, ×2.
    value = hd.model({"pitch_um": 8, "resolution": "1920x1080", "wavelength_nm": [532]})["max_deflection_deg"]
    assert value == pytest.approx(2 * np.degrees(np.arcsin(532e-9 / (2 * 8e-6))), rel=1e-12)
    assert f"{value:.2f}" == "3.81"


@pytest.mark.parametrize(
    "design, keys, flags",
    [
        (None, {}, []),
        ("prototype", {"pitch_um": 6.4}, ["--design", "prototype", "--pitch-um", "6.4"]),
        ({"pitch_um": 8, "resolution": "1920x1080", "wavelength_nm": [532]}, {}, ["--pitch-um", "8", "--resolution", "1920x1080", "--wavelength-nm", "532"]),
        ("prototype", {"illumination": "spherical", "eyepiece": None, "wavelength_nm": [532]}, ["--design", "prototype", "--illumination", "spherical", "--no-eyepiece", "--wavelength-nm", "532"]),
        (str(ROOT / "designs" / "pluto_plane.toml"), {}, ["--design", str(ROOT / "designs" / "pluto_plane.toml")]),
    ],
)
def test_model_equals_model_json(design, keys, flags):
    if isinstance(design, str) and design.endswith(".toml") and not Path(design).exists():
        pytest.skip("no designs/pluto_plane.toml")
    assert hd.model(design, **keys) == json.loads(cli("model", "--json", *flags))


def test_bad_input_is_an_exception_naming_the_field():
    cases = [
        (lambda: hd.model({"pitch_um": -1, "resolution": "1920x1080"}), "pitch_um"),
        (lambda: hd.model({"pitch": 8}), "pitch"),
        (lambda: hd.model("no-such-design"), "design"),
        (lambda: hd.model(42), "design"),
        (lambda: hd.hologram(SMALL, scene="no-such-scene"), "scene"),
        (lambda: hd.hologram(SMALL, method="kernel-of-dreams"), "method"),
        (lambda: hd.hologram(SMALL, phases="speckle"), "phases"),
        (lambda: hd.propagate(np.zeros((4, 4), complex), 1.0, -8.0, 532.0), "pitch_um"),
        (lambda: hd.propagate(np.zeros((4, 4), complex), 1.0, 8.0, 0.0), "wavelength_nm"),
        (lambda: hd.propagate(np.zeros((4, 4), complex), float("nan"), 8.0, 532.0), "distance_mm"),
        (lambda: hd.propagate(np.zeros((4, 4)), 1.0, 8.0, 532.0), "field"),
        (lambda: hd.propagate(np.zeros((4, 4), complex), 1.0, 8.0, 532.0, padding="triple"), "padding"),
        (lambda: hd.reconstruct(SMALL, focus_mm=[]), "focus_mm"),
        (lambda: hd.reconstruct(SMALL, focus_mm=[100]), "holograms, scene"),
        (lambda: hd.reconstruct(SMALL, [np.zeros((3, 3), complex)] * 3, focus_mm=[100]), "holograms"),
        (lambda: hd.validate(SMALL, pupil_mm=-4), "pupil_mm"),
        (lambda: hd.validate(SMALL, pupil_size=4), "pupil_size"),
        (lambda: hd.validate(SMALL, sites=["middle"]), "sites"),
    ]
    for call, field in cases:
        with pytest.raises(hd.HolodesignError) as caught:
            call()
        assert caught.value.field == field, f"{caught.value!r}: field {caught.value.field!r}, expected {field!r}"
        assert isinstance(caught.value, ValueError)
        assert str(caught.value).startswith(field), str(caught.value)


# --- sweep ---------------------------------------------------------------------------------


def test_sweep_equals_the_command_s_data_csv(tmp_path):
    spec = ROOT / "sweeps" / "pitch_vs_width.toml"
    cli("sweep", str(spec), "--results", str(tmp_path), "--quiet", "--no-charts")
    (data,) = list(tmp_path.glob("*/data.csv"))
    with open(data, newline="") as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    header, cells = rows[0], rows[1:]
    columns, native = hd._native.sweep(spec.read_text(), False)
    assert columns == header
    assert native == cells, "the same cells, as text, in the same order"
    table = hd.sweep(spec, dataframe=False)
    assert list(table) == header
    k = header.index("pitch_um")
    assert table["pitch_um"].dtype == np.float64
    assert np.array_equal(table["pitch_um"], np.array([float(r[k]) for r in cells]))
    # The same spec as a dict gives the same table.
    import tomllib

    again = hd.sweep(tomllib.loads(spec.read_text()), dataframe=False)
    for name in header:
        a, b = table[name], again[name]
        assert a.dtype == b.dtype and (np.array_equal(a, b, equal_nan=True) if a.dtype == np.float64 else list(a) == list(b)), name


# --- hologram ------------------------------------------------------------------------------


@pytest.mark.parametrize("method, complex64", [("stereogram", False), ("light-field/f32", True), ("olas/hop:w/4", False)])
def test_hologram_equals_the_npy_bit_for_bit(tmp_path, method, complex64):
    # Three wavelengths, as the prototype's.
    flags = ["hologram", *SMALL_FLAGS, "--wavelength-nm", "642,515,442", "--scene", "bunny", "--method", method, "-o", str(tmp_path)]
    cli(*flags, *(["--complex64"] if complex64 else []))
    got = hd.hologram(SMALL, scene="bunny", method=method, complex64=complex64, wavelength_nm=[642, 515, 442])
    assert list(got) == [642.0, 515.0, 442.0], "the design's wavelengths, in its order"
    for nm, field in got.items():
        written = np.load(tmp_path / f"hologram_{round(nm)}nm.npy")
        assert field.shape == (120, 160)
        assert same_bits(field, written), f"{method} at {nm} nm"
        assert np.abs(field).max() > 0


# --- propagate -----------------------------------------------------------------------------


def numpy_angular_spectrum(u: np.ndarray, z: float, dx: float, lam: float, pad: bool) -> np.ndarray:
    """Band-limited angular spectrum (Matsushima and Shimobaba 2009) in NumPy: zero-pad to
    twice each side, H = exp(i2πz·sqrt(1/λ² − fx² − fy²)) inside |f| < 1/(λ·sqrt((2Δf·z)²+1))
    per axis, evanescent waves dropped, cropped back."""
    ny, nx = u.shape
    my, mx = (2 * ny, 2 * nx) if pad else (ny, nx)
    padded = np.zeros((my, mx), complex)
    padded[:ny, :nx] = u
    fx = np.fft.fftfreq(mx, dx)[None, :]
    fy = np.fft.fftfreq(my, dx)[:, None]
    limit = lambda m: 1.0 / (lam * np.sqrt((2.0 * z / (m * dx)) ** 2 + 1.0))
    arg = 1.0 / lam**2 - fx**2 - fy**2
    keep = (np.abs(fx) < limit(mx)) & (np.abs(fy) < limit(my)) & (arg > 0)
    h = np.where(keep, np.exp(2j * np.pi * z * np.sqrt(np.where(arg > 0, arg, 0.0))), 0)
    return np.fft.ifft2(np.fft.fft2(padded) * h)[:ny, :nx]


@pytest.mark.parametrize("pad", [True, False])
def test_propagate_matches_numpy_s_fft(pad):
    rng = np.random.default_rng(7)
    u = rng.normal(size=(48, 64)) + 1j * rng.normal(size=(48, 64))
    for z_mm in (0.5, 5.0, -2.0):
        got = hd.propagate(u, z_mm, 8.0, 532.0, padding="double" if pad else "none")
        want = numpy_angular_spectrum(u, z_mm * 1e-3, 8e-6, 532e-9, pad)
        # Two FFT libraries, each with rounding of order 1e-16 per butterfly stage.
        assert np.max(np.abs(got - want)) / np.max(np.abs(want)) < 1e-12, z_mm
    # And it can fail: another distance is far off.
    other = numpy_angular_spectrum(u, 5.1e-3, 8e-6, 532e-9, pad)
    assert np.max(np.abs(hd.propagate(u, 5.0, 8.0, 532.0, padding="double" if pad else "none") - other)) > 1e-3


@pytest.mark.parametrize("dtype", [np.complex128, np.complex64])
def test_propagate_equals_the_command_bit_for_bit(tmp_path, dtype):
    rng = np.random.default_rng(3)
    u = (rng.normal(size=(40, 56)) + 1j * rng.normal(size=(40, 56))).astype(dtype)
    np.save(tmp_path / "in.npy", u)
    cli("propagate", str(tmp_path / "in.npy"), "--distance-mm", "3", "--pitch-um", "6", "--wavelength-nm", "515", "-o", str(tmp_path / "out.npy"))
    got = hd.propagate(u, 3.0, 6.0, 515.0)
    assert got.dtype == dtype
    assert same_bits(got, np.load(tmp_path / "out.npy"))


def test_the_command_reads_what_other_tools_write(tmp_path):
    # A big-endian, Fortran-ordered complex128 field, and a float32 phase map (exp(iφ)).
    rng = np.random.default_rng(11)
    u = rng.normal(size=(40, 56)) + 1j * rng.normal(size=(40, 56))
    np.save(tmp_path / "fortran_be.npy", np.asfortranarray(u.astype(">c16")))
    assert np.load(tmp_path / "fortran_be.npy").flags.f_contiguous
    phi = rng.uniform(-np.pi, np.pi, size=(40, 56)).astype(np.float32)
    np.save(tmp_path / "phase.npy", phi)
    flags = ["--distance-mm", "3", "--pitch-um", "6", "--wavelength-nm", "515"]
    cli("propagate", str(tmp_path / "fortran_be.npy"), *flags, "-o", str(tmp_path / "a.npy"))
    cli("propagate", str(tmp_path / "phase.npy"), *flags, "-o", str(tmp_path / "b.npy"))
    a = np.load(tmp_path / "a.npy")
    assert a.dtype == np.complex128 and a.flags.c_contiguous
    assert same_bits(a, hd.propagate(u, 3.0, 6.0, 515.0)), "the same field in C order"
    assert same_bits(hd.propagate(np.asfortranarray(u.astype(">c16")), 3.0, 6.0, 515.0), a), "and from Python"
    b = np.load(tmp_path / "b.npy")
    assert b.dtype == np.complex64, "a float32 phase map is written back as complex64"
    want = hd.propagate(np.exp(1j * phi.astype(np.float64)), 3.0, 6.0, 515.0)
    # complex64 output: within its rounding (2^-24 relative) of the peak.
    assert np.max(np.abs(b - want)) / np.max(np.abs(want)) < 1e-6
    assert np.max(np.abs(b - hd.propagate(np.exp(1j * phi.astype(np.float64)), 3.1, 6.0, 515.0))) > 1e-3


# --- reconstruct ---------------------------------------------------------------------------


def test_reconstruct_equals_the_command_s_index(tmp_path):
    holograms = hd.hologram(SMALL, scene="bunny", method="stereogram")
    views = hd.reconstruct(SMALL, holograms, focus_mm=[200, 500])
    paths = []
    for nm, field in holograms.items():
        np.save(tmp_path / f"h{round(nm)}.npy", field)
        paths.append(str(tmp_path / f"h{round(nm)}.npy"))
    cli("reconstruct", *SMALL_FLAGS, "--hologram", ",".join(paths), "--focus-mm", "200,500", "-o", str(tmp_path / "r"))
    index = json.loads((tmp_path / "r" / "index.json").read_text())
    assert len(views) == len(index["images"]) == 2
    for v, image in zip(views, index["images"]):
        assert (v["wavelength_nm"], v["focus_mm"]) == (image["wavelength_nm"], image["focus_mm"])
        assert v["image"].shape == (image["height_px"], image["width_px"])
        assert v["image"].max() == image["peak"], "the same intensities, to the last bit of the peak"
        for key in ("pitch_um", "x0_mm", "y0_mm", "to_pupil", "to_focus"):
            assert v[key] == image[key], key
    # From a scene directly: the same as from its holograms.
    direct = hd.reconstruct(SMALL, scene="bunny", method="stereogram", focus_mm=[200, 500])
    for a, b in zip(views, direct):
        assert same_bits(a["image"], b["image"])


# --- validate ------------------------------------------------------------------------------


def without_times(value):
    """A validation record without its timings (they differ between any two runs)."""
    if isinstance(value, dict):
        return {k: without_times(v) for k, v in value.items() if not (k.endswith("_s") or k in ("seconds", "pairs_per_s", "timing"))}
    if isinstance(value, list):
        return [without_times(v) for v in value]
    return value


def test_validate_equals_validate_json():
    flags = ["validate", *SMALL_FLAGS, "--scene", "bunny", "--method", "stereogram", "--sites", "centre", "--timing-s", "0", "--reference-px", "64", "--json", "--quiet"]
    run = subprocess.run([holodesign_bin(), *flags], capture_output=True, text=True)
    assert run.returncode in (0, 1), run.stderr
    want = json.loads(run.stdout)
    got = hd.validate(SMALL, "bunny", "stereogram", sites=["centre"], timing_s=0, reference_px=64)
    assert without_times(got) == without_times(want)
    assert got["methods"][0]["label"] == "stereogram"
    assert np.isfinite(got["methods"][0]["worst_psnr_db"])


# --- the example ---------------------------------------------------------------------------


def test_the_example_runs(tmp_path):
    example = ROOT / "examples" / "pitch_vs_width.py"
    run = subprocess.run(["python", str(example), "--output", str(tmp_path / "chart.png")], capture_output=True, text=True, cwd=tmp_path, env={**os.environ, "PATH": os.path.dirname(os.sys.executable) + os.pathsep + os.environ.get("PATH", "")})
    assert run.returncode == 0, run.stderr
    assert "pitch" in run.stdout


def test_a_sweep_spec_without_a_key_it_needs_names_it():
    with pytest.raises(hd.HolodesignError) as caught:
        hd.sweep({"record": ["fov_max_deg"], "axes": []})
    assert caught.value.field == "title"


def test_the_bundle_loads_in_numpy_with_every_wavelength(tmp_path):
    cli("hologram", *SMALL_FLAGS, "--wavelength-nm", "642,515,442", "--scene", "bunny", "--method", "stereogram", "--npz", "-o", str(tmp_path))
    bundle = np.load(tmp_path / "hologram.npz")
    assert sorted(bundle.files) == ["hologram_442nm", "hologram_515nm", "hologram_642nm", "pitch_um", "wavelength_nm"]
    assert list(bundle["wavelength_nm"]) == [642.0, 515.0, 442.0] and list(bundle["pitch_um"]) == [8.0]
    got = hd.hologram(SMALL, scene="bunny", method="stereogram", wavelength_nm=[642, 515, 442])
    for nm, field in got.items():
        assert same_bits(bundle[f"hologram_{round(nm)}nm"], field)
    # A bundle numpy wrote itself (savez_compressed: deflated) reads in reconstruct too.
    np.savez_compressed(tmp_path / "mine.npz", **{f"hologram_{round(nm)}nm": f for nm, f in got.items()}, pitch_um=np.array([8.0]))
    flags = [*SMALL_FLAGS, "--wavelength-nm", "642,515,442", "--focus-mm", "300"]
    cli("reconstruct", *flags, "--hologram", str(tmp_path / "mine.npz"), "-o", str(tmp_path / "a"))
    cli("reconstruct", *flags, "--hologram", str(tmp_path / "hologram.npz"), "-o", str(tmp_path / "b"))
    a = json.loads((tmp_path / "a" / "index.json").read_text())["images"]
    b = json.loads((tmp_path / "b" / "index.json").read_text())["images"]
    assert a == b
