#!/bin/bash
# A speed sweep split over a Slurm job array: task i runs shard i of N; a dependent job
# merges the shards into the folder of the unsharded run (docs/cluster.md).
#   sbatch --array=1-8 examples/cluster/sweep_array.sbatch examples/decks/hslm_32m.toml out/hslm
#   sbatch --dependency=afterok:<array job id> --wrap "vbi merge examples/decks/hslm_32m.toml --out out/hslm out/hslm_shard_*"
#SBATCH --job-name=vbi-sweep
#SBATCH --cpus-per-task=4
#SBATCH --time=02:00:00
set -euo pipefail
deck="$1"
out="$2"
n="${SLURM_ARRAY_TASK_COUNT:?run as a job array: sbatch --array=1-N}"
i="${SLURM_ARRAY_TASK_ID:?}"
# each shard runs its every N-th speed on the task's cores (rayon)
export RAYON_NUM_THREADS="${SLURM_CPUS_PER_TASK:-1}"
vbi run "$deck" --out "${out}_shard_${i}" --shard "${i}/${n}"
