#!/usr/bin/env bash
# MTRNN training speed side by side with the PyTorch reference, both on the same thread count (1 by
# default), same machine:
#   bash bench/bench_mtrnn.sh [build-dir] [cslens-iterations] [torch-iterations] [rounds] [threads]
# With rounds > 1 (default 3) the two run alternately that many times and the summary gives every
# round's wall-time ratio and the ratio of the medians, so one noisy call does not decide.
# Prints both JSON lines, the wall-clock ratio, and a CPU-time ratio (robust when other processes
# share the cores): cslens' own process CPU time per iteration against PyTorch's, the latter from
# two runs of different length under /usr/bin/time (the difference cancels start-up and import).
# Peak memory of the cslens run via /usr/bin/time -v.
# BASELINE_BUILD=dir also runs that build's bench_mtrnn in every round, just before this build's,
# and prints its times and ratios beside them: a change to the kernels measured under the same load.
set -euo pipefail
build=${1:-build}
iters=${2:-1000}
titers=${3:-200}
rounds=${4:-3}
threads=${5:-1}
here=$(cd "$(dirname "$0")" && pwd)
torch_script=${TORCH_MTRNN:-$here/../../shared/bench/torch_mtrnn.py}
py=${PYTHON:-/usr/bin/python3}
if ! "$py" -c "import torch" 2>/dev/null; then
  echo "no torch for $py: install python3-torch (see ../shared/bench/README.md)" >&2
  exit 1
fi
tmp=$(mktemp -d)
torch_run() {  # $1 iterations, $2 round -> JSON on stdout, CPU seconds (user + sys) in $tmp/cpu_$1_$2
  env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE OMP_NUM_THREADS=$threads /usr/bin/time -f "%U %S" -o "$tmp/t_$1_$2" \
    "$py" "$torch_script" --threads "$threads" --iterations "$1" --json-only | tail -1
  awk '{print $1 + $2}' "$tmp/t_$1_$2" > "$tmp/cpu_$1_$2"
}
short=$((titers / 4))
base=${BASELINE_BUILD:-}
for r in $(seq 1 "$rounds"); do
  if [ -n "$base" ]; then
    "$base/bench/bench_mtrnn" --iterations "$iters" --threads "$threads" > "$tmp/base_$r"
    cat "$tmp/base_$r"
  fi
  OMP_NUM_THREADS=1 /usr/bin/time -v -o "$tmp/mem_$r" "$build/bench/bench_mtrnn" --iterations "$iters" --threads "$threads" > "$tmp/cs_$r"
  cat "$tmp/cs_$r"
  torch_run "$short" "$r" > /dev/null
  torch_run "$titers" "$r" > "$tmp/torch_$r"
  cat "$tmp/torch_$r"
done
"$py" - "$tmp" "$rounds" "$short" "$titers" <<'PY'
import json, statistics, sys
d, rounds, short, long_ = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
cw, tw, cc, tcs, kb = [], [], [], [], 0
for r in range(1, rounds + 1):
    c = json.loads(open(f"{d}/cs_{r}").readline())
    t = json.loads(open(f"{d}/torch_{r}").read())
    tc = (float(open(f"{d}/cpu_{long_}_{r}").read()) - float(open(f"{d}/cpu_{short}_{r}").read())) / (long_ - short)
    for line in open(f"{d}/mem_{r}"):
        if "Maximum resident set size" in line: kb = max(kb, int(line.split(":")[1]))
    cw.append(c["seconds_per_iteration"]); tw.append(t["seconds_per_iteration"])
    cc.append(c["cpu_seconds_per_iteration"]); tcs.append(tc)
    print(f"round {r}: wall cslens {cw[-1]*1e3:.2f} ms/it, pytorch {tw[-1]*1e3:.2f} ms/it, ratio {tw[-1]/cw[-1]:.1f}x; "
          f"cpu cslens {cc[-1]*1e3:.2f}, pytorch {tc*1e3:.2f} ms/it, ratio {tc/cc[-1]:.1f}x; "
          f"150000 iterations {cw[-1]*150000/60:.2f} min")
m = statistics.median
import os
if os.path.exists(f"{d}/base_1"):
    bw = [json.loads(open(f"{d}/base_{r}").readline())["seconds_per_iteration"] for r in range(1, rounds + 1)]
    for r in range(rounds):
        print(f"round {r + 1}: baseline build {bw[r]*1e3:.2f} ms/it, ratio to pytorch {tw[r]/bw[r]:.1f}x; "
              f"this build {cw[r]*1e3:.2f} ms/it, {bw[r]/cw[r]:.2f}x the baseline build's speed")
    print(f"median of {rounds}: baseline build {m(bw)*1e3:.2f} ms/it, ratio to pytorch {m(tw)/m(bw):.1f}x; "
          f"this build {m(bw)/m(cw):.2f}x its speed")
print(f"median of {rounds}: wall cslens {m(cw)*1e3:.2f} ms/it, pytorch {m(tw)*1e3:.2f} ms/it, ratio {m(tw)/m(cw):.1f}x, "
      f"150000 iterations {m(cw)*150000/60:.2f} min")
print(f"median of {rounds}: cpu  cslens {m(cc)*1e3:.2f} ms/it, pytorch {m(tcs)*1e3:.2f} ms/it, ratio {m(tcs)/m(cc):.1f}x")
print(f"peak RSS of cslens training + recognition benchmark: {kb/1024:.0f} MB")
PY
rm -rf "$tmp"
