#!/usr/bin/env bash
# Shows that two builds of holodesign write the same outputs: explore, validate --json, every
# study and the shipped sweeps, run by both binaries into their own folders and compared file
# by file. Timing fields (seconds, pairs per second and what is extrapolated from them) are
# blanked first in JSON, CSV and markdown; a chart whose data holds a timing (explore's
# hogels.png, the speed-against-error chart) is compared through its CSV only.
#
# Usage: scripts/same-outputs.sh OLD_BINARY NEW_BINARY [WORK_DIR] [--full]
# Without --full, the speed-against-error sweep runs trimmed (one hogel grid, one sampling,
# one scene) so that the whole comparison takes minutes; --full runs it as shipped.
set -euo pipefail
old=$(realpath "$1")
new=$(realpath "$2")
work=${3:-$(mktemp -d)}
full=${4:-}
repo=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$work"
cd "$repo"

# The speed-against-error sweep, trimmed unless --full.
sweeps=(sweeps/eye_box_vs_fov.toml sweeps/hogel_size.toml sweeps/pitch_vs_width.toml
  sweeps/resolution_vs_depth.toml)
if [ "$full" = "--full" ]; then
  sweeps+=(sweeps/speed_vs_error.toml)
else
  python3 - "$work/speed_vs_error.toml" <<'PY'
import re, sys
text = open("sweeps/speed_vs_error.toml").read()
text = text.replace('values = ["16x9", "32x18", "64x36"]', 'values = ["16x9"]')
text = text.replace("values = [18, 30, 45]", "values = [18]")
text = text.replace('scenes = ["bunny", "occluders"]', 'scenes = ["bunny"]')
open(sys.argv[1], "w").write(text)
PY
  sweeps+=("$work/speed_vs_error.toml")
fi

run_all() {
  local bin=$1 out=$2
  rm -rf "$out"
  mkdir -p "$out/validate"
  "$bin" explore -q -o "$out/explore" > "$out.stdout.txt"  # printed timings: not compared
  for study in fig14 fig18 fig10 fig11 fig17 fresnel precision fig15 occlusion; do
    "$bin" study "$study" -o "$out/studies" > /dev/null
  done
  "$bin" sweep -q --results "$out/sweeps" "${sweeps[@]}" > /dev/null
  # validate --json: plane and converging illumination, every kernel, encodings, sites (the
  # slow f64 kernels on the small design only: on the prototype's 240-px tiles they take an
  # hour).
  "$bin" validate --json -q --reference-px 16 \
    --methods light-field/f32,center-camera/f32,light-field/f32/phase-only,light-field/f32/quantized:4 \
    > "$out/validate/prototype.json" || true
  "$bin" validate --json -q --design prototype --resolution 256x144 --hogels 8x4 --reference-px 16 --scene occluders --fit \
    --methods light-field/f32,single-hogel/f64,layer/8,light-field/f32/double-phase,light-field/f64/no-window,center-camera/f64/no-angle-test \
    > "$out/validate/small.json" || true
  "$bin" validate --json -q --design prototype --resolution 256x144 --hogels 8x4 --illumination plane --scene plane --fit \
    --methods light-field/f32,layer/4 --tile-hogels 2 --focus-mm 40,60 \
    > "$out/validate/plane.json" || true
}

# The old binary's outputs are kept between runs (marked done) so that a change can be
# compared again without recomputing them.
if [ ! -f "$work/old/.done" ]; then
  echo "old: $old -> $work/old"
  run_all "$old" "$work/old"
  touch "$work/old/.done"
fi
# The new binary's too, so that the comparison alone can be run again; remove DIR/new to
# compare another build.
if [ ! -f "$work/new/.done" ]; then
  echo "new: $new -> $work/new"
  run_all "$new" "$work/new"
  touch "$work/new/.done"
fi

python3 - "$work/old" "$work/new" <<'PY'
import csv, io, json, re, sys
from pathlib import Path

TIMING = re.compile(r"(^|_)(s|render_s|cgh_s|reconstruct_s|frame_s|pairs_per_s|seconds|elapsed_s)$")

def timing(key):
    return bool(TIMING.search(key)) or key.endswith("_s") or key == "pairs_per_s"

def blank_json(v):
    if isinstance(v, dict):
        return {k: (None if timing(k) else blank_json(x)) for k, x in v.items()}
    if isinstance(v, list):
        return [blank_json(x) for x in v]
    return v

def blank_csv(text):
    rows = list(csv.reader(io.StringIO(text)))
    if not rows:
        return rows
    cols = [i for i, h in enumerate(rows[0]) if timing(h)]
    return [[("" if i in cols else c) for i, c in enumerate(r)] for r in rows]

def blank_text(text):
    # Seconds and rates printed in prose; in markdown tables, the columns of seconds.
    out, timed = [], []
    for line in text.split("\n"):
        if line.startswith("|"):
            cells = line.split("|")
            if not timed and not set(line) <= set("|-: "):
                timed = [i for i, c in enumerate(cells) if re.search(r"(^|\W)s(/|\W|$)|seconds", c.strip())]
            line = "|".join("<t>" if i in timed and not set(c) <= set("-: ") else c for i, c in enumerate(cells))
        else:
            timed = []
        out.append(line)
    text = "\n".join(out)
    # Each build writes into its own folder, which the text names.
    text = re.sub(r"[^\s`'\"]*/(old|new)/", "<out>/", text)
    text = re.sub(r"[-+0-9.e]+\s*(s|ms|min)\b", "<t>", text)
    return re.sub(r"[0-9.]+e[+-]?[0-9]+ pairs/s", "<rate>", text)

old, new = Path(sys.argv[1]), Path(sys.argv[2])
files = sorted(p.relative_to(old) for p in old.rglob("*") if p.is_file() and p.name != ".done")
new_files = sorted(p.relative_to(new) for p in new.rglob("*") if p.is_file() and p.name != ".done")
bad = 0
for extra in sorted(set(new_files) ^ set(files)):
    print(f"only in one: {extra}")
    bad += 1
timed_charts = {"explore/search.png", "sweeps/speed_vs_error/chart.png"}
files = [f for f in files if str(f) != "explore.txt"]  # stdout of older runs
for rel in files:
    a, b = old / rel, new / rel
    if not b.exists():
        continue
    s = str(rel)
    if s in timed_charts:
        same = True  # its CSV is compared
    elif s.endswith(".json"):
        same = blank_json(json.loads(a.read_text())) == blank_json(json.loads(b.read_text()))
    elif s.endswith(".csv"):
        same = blank_csv(a.read_text()) == blank_csv(b.read_text())
    elif s.endswith(".md") or s.endswith(".txt"):
        same = blank_text(a.read_text()) == blank_text(b.read_text())
    else:
        same = a.read_bytes() == b.read_bytes()
    print(f"{'same' if same else 'DIFFERENT'}  {s}")
    bad += not same
print(f"{len(files) - bad} same, {bad} different")
sys.exit(1 if bad else 0)
PY
