#!/bin/bash
# A SLURM batch script for one softgrains case on several MPI processes (issue #23). Copy it,
# set the case and the resources, then: sbatch scripts/slurm_job.sh
#
# The processes share the scene; each does the finite-element work of its own deformable grains
# (docs/design.md, "MPI") and, with the subdomain ordering set below, sweeps its block of the
# SUBDOMAINS parts of the contact graph. The results are those of a serial run with the same
# settings, bit for bit, at any process count up to SUBDOMAINS (keep it fixed across a study;
# SUBDOMAINS=0 keeps the detection ordering, every process doing the whole contact solve).
#
# A time limit: SLURM sends SIGTERM, softgrains writes its checkpoint within the step (at most
# 5 s more inside a huge contact solve) and exits with code 130; resubmit with RESUME=1 (any
# process count continues the checkpoint exactly). KillWait (default 30 s) must exceed that.
#SBATCH --job-name=softgrains
#SBATCH --ntasks=4
#SBATCH --cpus-per-task=1
#SBATCH --time=02:00:00
#SBATCH --output=softgrains-%j.out
set -euo pipefail

CASE="${CASE:-cases/cantor2020/reduced.prm}"      # the .prm to run
BUILD="${BUILD:-build}"                            # the build folder of scripts/setup.sh
EXTRA=()                                           # e.g. (--set "Materials/Grain friction=0.4")
SUBDOMAINS="${SUBDOMAINS:-8}"                      # parts of the contact graph (>= ntasks), 0: off
if [ "$SUBDOMAINS" != 0 ]; then
  EXTRA+=(--set "Contact solver/Ordering=subdomains" --set "Contact solver/Subdomains=$SUBDOMAINS")
fi
[ "${RESUME:-0}" = 1 ] && EXTRA+=(--resume)

# One OpenMP thread per process unless more CPUs were asked for each task.
export OMP_NUM_THREADS="${SLURM_CPUS_PER_TASK:-1}"
# srun starts the tasks under SLURM's PMI/PMIx; outside SLURM use
#   mpirun -np 4 "$BUILD/softgrains" "$CASE"
srun --kill-on-bad-exit=1 "$BUILD/softgrains" "$CASE" --set "Threads=$OMP_NUM_THREADS" "${EXTRA[@]}"
