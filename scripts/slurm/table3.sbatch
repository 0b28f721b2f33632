#!/bin/bash
# One shard of ppide's benchmarks per Slurm array task (docs/cluster.md).
#
# Task K runs line K of the plan file PPIDE_PLAN: one `ppide bench ... --shard k/n --out FILE`
# command a line, as `cargo xtask tables --plan DIR` writes them for the full tables (or
# written by hand for one batch). A task whose FILE already exists is done and exits at once,
# so resubmitting the whole array resumes after failures (or name the failed tasks:
# --array=17,42). Submit from the directory the plan's paths are relative to:
#
#   cargo xtask tables --plan records > plan.txt
#   sbatch --array=1-$(wc -l < plan.txt) --export=ALL,PPIDE_PLAN=plan.txt scripts/slurm/table3.sbatch
#
# PPIDE_BIN replaces the plan's `ppide` with a path (default: `ppide` on PATH).
#SBATCH --job-name=ppide-bench
#SBATCH --cpus-per-task=2
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
plan=${PPIDE_PLAN:?set PPIDE_PLAN to the plan file (one ppide bench command a line)}
task=${SLURM_ARRAY_TASK_ID:?submit as an array: sbatch --array=1-N}
line=$(sed -n "${task}p" "$plan")
if [ -z "$line" ]; then
  echo "task $task: $plan has no line $task" >&2
  exit 2
fi
out=$(sed -n 's/.* --out \([^ ]*\).*/\1/p' <<< "$line")
if [ -n "$out" ] && [ -e "$out" ]; then
  echo "task $task: $out is there already"
  exit 0
fi
read -r -a words <<< "$line"
if [ "${words[0]}" = ppide ] && [ -n "${PPIDE_BIN:-}" ]; then
  words[0]=$PPIDE_BIN
fi
# Each shard uses every CPU Slurm gives it (rayon, one thread per CPU).
export RAYON_NUM_THREADS=${SLURM_CPUS_PER_TASK:-${RAYON_NUM_THREADS:-0}}
echo "task $task on $(hostname): ${words[*]}"
exec "${words[@]}"
