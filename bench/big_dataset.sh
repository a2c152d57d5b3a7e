#!/bin/sh
# Datasets larger than memory: simulate N sequences with every frame (sequences.h5, written a part
# at a time), train the CAE on them for one epoch reading a window of frames at a time, encode
# them, and train under 2 MPI ranks; each step under /usr/bin/time -v (wall time and peak RSS; per
# rank under mpirun). bench/RESULTS.md, "Datasets larger than memory", quotes its output.
#
#   bench/big_dataset.sh [BUILD_DIR] [SEQUENCES] [OUT_DIR] [EPOCH_FRACTION]   (default build 3600 runs/big 1)
set -eu
build=${1:-build}
n=${2:-3600}
out=${3:-runs/big}
fraction=${4:-1}
cslens=$build/cli/cslens
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1  # as root, OpenMPI runs only with these
measure() {  # label, command...: the command's last line, then its wall time and peak RSS
  label=$1; shift
  /usr/bin/time -v "$@" > "$out/$label.log" 2> "$out/$label.time" || { cat "$out/$label.time"; exit 1; }
  tail -1 "$out/$label.log"
  printf '%s: %s, peak RSS %s kB\n' "$label" \
    "$(grep 'Elapsed (wall clock)' "$out/$label.time" | sed 's/.*: //')" \
    "$(grep 'Maximum resident' "$out/$label.time" | sed 's/.*: //')"
}
mkdir -p "$out"
[ -f "$out/sequences.h5" ] || measure simulate "$cslens" simulate --out "$out" --play 0 --sequences "$n" --quiet
ls -l "$out/sequences.h5"
measure train-cae "$cslens" train-cae --dataset "$out/world.h5" --extra "$out/sequences.h5" --out "$out/cae.h5" \
  --epochs 1 --epoch-fraction "$fraction" --threads 2 --quiet --json
measure encode "$cslens" encode --cae "$out/cae.h5" --dataset "$out/sequences.h5" --out "$out/sequences_features.h5" --json
# Two ranks of one thread, a tenth of an epoch: the peak of each rank (time -v under mpirun).
rm -f "$out/cae_mpi.h5"
mpirun --oversubscribe -np 2 /usr/bin/time -v "$cslens" train-cae --dataset "$out/world.h5" --extra "$out/sequences.h5" \
  --out "$out/cae_mpi.h5" --epochs 1 --epoch-fraction 0.1 --threads 1 --quiet --json > "$out/mpi.log" 2> "$out/mpi.time"
tail -1 "$out/mpi.log"
printf 'train-cae, 2 ranks: peak RSS per rank %s kB\n' "$(grep 'Maximum resident' "$out/mpi.time" | sed 's/.*: //' | tr '\n' ' ')"
