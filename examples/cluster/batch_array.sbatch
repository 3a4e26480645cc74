#!/bin/bash
# A batch of bridges split over a Slurm job array: task i runs shard i of N (every N-th
# bridge); a dependent job joins the shards' tables into the unsharded batch.csv
# (docs/cluster.md).
#   sbatch --array=1-8 examples/cluster/batch_array.sbatch examples/batch/hslm_template.toml examples/batch/bridges.csv out/batch
#   sbatch --dependency=afterok:<array job id> --wrap "vbi batch examples/batch/hslm_template.toml examples/batch/bridges.csv --out out/batch --merge out/batch_shard_*"
#SBATCH --job-name=vbi-batch
#SBATCH --cpus-per-task=4
#SBATCH --time=04:00:00
set -euo pipefail
template="$1"
bridges="$2"
out="$3"
n="${SLURM_ARRAY_TASK_COUNT:?run as a job array: sbatch --array=1-N}"
i="${SLURM_ARRAY_TASK_ID:?}"
# each shard runs its bridges on the task's cores (rayon)
export RAYON_NUM_THREADS="${SLURM_CPUS_PER_TASK:-1}"
vbi batch "$template" "$bridges" --out "${out}_shard_${i}" --shard "${i}/${n}"
