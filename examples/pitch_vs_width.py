"""Pitch against SLM width from Python, as a notebook would do it (the paper's Fig. 16).

Sweeps the maximum field of view and the minimum eye relief of a spherical-wave display over
pixel pitch and SLM width for a 10 mm eye box at 532 nm with f/# >= 1, prints a few rows and
the pitch-bound width, and, when matplotlib is installed, draws both maps.

    python examples/pitch_vs_width.py [--output pitch_vs_width_py.png] [--steps 60]
"""

import argparse

import numpy as np

import holodesign as hd

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--output", default="pitch_vs_width_py.png", help="where to draw the chart (needs matplotlib)")
parser.add_argument("--steps", type=int, default=60, help="samples along each axis")
args = parser.parse_args()

spec = {
    "title": "maximum FoV and minimum eye relief over pitch and SLM width",
    "record": ["fov_max_deg", "eye_relief_min_mm", "pitch_bound_width_mm", "regime"],
    "base": {
        "illumination": "spherical",
        "wavelength_nm": [532.0],
        "eye_box_mm": 10.0,
        "f_number_min": 1.0,
        "resolution": "1920x1080",
        "hogels": "1x1",
    },
    "axes": [
        {"field": "pitch_um", "from": 1.0, "to": 10.0, "steps": args.steps},
        {"field": "width_mm", "from": 5.0, "to": 100.0, "steps": args.steps},
    ],
}
table = hd.sweep(spec, dataframe=False)
pitch, width = table["pitch_um"], table["width_mm"]
n = args.steps
fov = table["fov_max_deg"].reshape(n, n)  # rows: pitch, columns: width (the last axis varies fastest)
relief = table["eye_relief_min_mm"].reshape(n, n)

print(f"{len(pitch)} designs, pitch {pitch.min():g}-{pitch.max():g} um, width {width.min():g}-{width.max():g} mm")
print(f"{'pitch_um':>9} {'width_mm':>9} {'fov_max_deg':>12} {'eye_relief_min_mm':>18}  regime")
for k in np.linspace(0, len(pitch) - 1, 6).astype(int):
    print(f"{pitch[k]:9.3f} {width[k]:9.3f} {table['fov_max_deg'][k]:12.2f} {table['eye_relief_min_mm'][k]:18.2f}  {table['regime'][k]}")
bound = table["pitch_bound_width_mm"].reshape(n, n)[:, 0]
print("pitch-bound width (mm) at pitch 1, 4, 8 um:", np.interp([1, 4, 8], pitch.reshape(n, n)[:, 0], bound).round(2))

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib is not installed: no chart drawn")
else:
    p = pitch.reshape(n, n)[:, 0]
    w = width.reshape(n, n)[0, :]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    for ax, data, title in ((axes[0], fov, "maximum FoV (deg)"), (axes[1], relief, "minimum eye relief (mm)")):
        mesh = ax.pcolormesh(w, p, data, shading="auto")
        fig.colorbar(mesh, ax=ax)
        inside = bound <= w[-1]  # beyond the widest SLM swept the line leaves the map
        ax.plot(bound[inside], p[inside], "w--", label="pitch-bound width")
        ax.set_xlabel("SLM width (mm)")
        ax.set_ylabel("pixel pitch (um)")
        ax.set_title(title)
        ax.legend(loc="upper right")
    fig.savefig(args.output, dpi=110)
    print("chart ->", args.output)
