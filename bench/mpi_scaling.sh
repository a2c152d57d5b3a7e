#!/bin/sh
# Strong scaling of the MPI trainers on this machine, 1 process (1 and 2 threads) against 2 ranks of
# 1 thread each, in turn, REPS times; prints one JSON line per run (the trainers' own --json:
# epoch_seconds or iterations_per_second, bytes_sent_per_step / _per_iteration, seconds_communicating)
# and checks that the models are the same bits. bench/RESULTS.md, "Over MPI ranks", quotes its medians.
#
#   bench/mpi_scaling.sh [BUILD_DIR] [REPS]      (default build, 3)
set -eu
build=${1:-build}
reps=${2:-3}
cslens=$build/cli/cslens
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1  # as root, OpenMPI runs only with these
mpi="mpirun --oversubscribe -np 2"
"$cslens" simulate --out "$tmp/world" --play 0 --quiet > /dev/null
# CAE: the default architecture, batch 64 in 2 parts, half the 5,184 frames of the world per epoch.
cae="train-cae --dataset $tmp/world/world.h5 --epochs 2 --epoch-fraction 0.5 --quiet --json"
"$cslens" train-cae --dataset "$tmp/world/world.h5" --epochs 1 --epoch-fraction 0.2 --quiet --threads 2 --out "$tmp/cae.h5"
"$cslens" encode --cae "$tmp/cae.h5" --dataset "$tmp/world/world.h5" --out "$tmp/features.h5" > /dev/null
# MTRNN: the default network (20 + 14 IO, Cf 50, Cs 6) on the 36 sequences x 144 steps, 4 parts.
mtrnn="train-mtrnn --features $tmp/features.h5 --iterations 1000 --checkpoint-every 0 --quiet --json"
for r in $(seq "$reps"); do
  for what in cae mtrnn; do
    eval "args=\$$what"
    printf '{"run": %s, "model": "%s", "setup": "1 thread", "result": ' "$r" "$what"
    "$cslens" $args --threads 1 --out "$tmp/$what-t1.h5" | tail -1 | tr -d '\n'; echo '}'
    printf '{"run": %s, "model": "%s", "setup": "2 threads", "result": ' "$r" "$what"
    "$cslens" $args --threads 2 --out "$tmp/$what-t2.h5" | tail -1 | tr -d '\n'; echo '}'
    printf '{"run": %s, "model": "%s", "setup": "2 ranks x 1 thread", "result": ' "$r" "$what"
    $mpi "$cslens" $args --threads 1 --out "$tmp/$what-r2.h5" | tail -1 | tr -d '\n'; echo '}'
  done
done
cmp "$tmp/mtrnn-t1.h5" "$tmp/mtrnn-r2.h5" && cmp "$tmp/mtrnn-t2.h5" "$tmp/mtrnn-r2.h5" && echo "MTRNN: the same model for 1 thread, 2 threads and 2 ranks"
/usr/bin/python3 - "$tmp" <<'EOF'
import sys, h5py, numpy as np
d = sys.argv[1]
a, b, c = (h5py.File(f"{d}/cae-{s}.h5") for s in ("t1", "t2", "r2"))
same = all(np.array_equal(a[n][()], x[n][()]) for x in (b, c) for n in ("encoder/conv0/weight", "decoder/deconv2/weight", "training/adam_m"))
print("CAE: the same weights and Adam state for 1 thread, 2 threads and 2 ranks" if same else "CAE: the models DIFFER")
EOF
