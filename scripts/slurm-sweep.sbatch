#!/bin/bash
# A sweep split over a Slurm job array: each task computes its shard, K and N from the
# array's variables (`--shard auto`); merge when all have finished:
#
#   sbatch scripts/slurm-sweep.sbatch sweeps/pitch_vs_width.toml
#   holodesign merge sweeps/pitch_vs_width.toml
#
# Without Slurm, the same by hand (what Slurm would set for tasks 0-2 of 3):
#
#   for k in 0 1 2; do
#     SLURM_ARRAY_TASK_ID=$k SLURM_ARRAY_TASK_COUNT=3 bash scripts/slurm-sweep.sbatch sweeps/pitch_vs_width.toml
#   done
#SBATCH --job-name=holodesign-sweep
#SBATCH --array=0-2
#SBATCH --cpus-per-task=2
#SBATCH --output=holodesign-sweep-%a.log
set -euo pipefail
spec=${1:?usage: sbatch scripts/slurm-sweep.sbatch SPEC.toml [RESULTS_DIR]}
results=${2:-results}
exec "${HOLODESIGN:-holodesign}" sweep "$spec" --results "$results" --shard auto --quiet --no-charts
