#!/usr/bin/env bash
# MTRNN training speed side by side with the PyTorch reference, both on one thread, same machine:
#   bash bench/bench_mtrnn.sh [build-dir] [cslens-iterations] [torch-iterations]
# Prints both JSON lines, the wall-clock ratio, and a CPU-time ratio (robust when other processes
# share the cores): cslens' own process CPU time per iteration against PyTorch's, the latter from
# two runs of different length under /usr/bin/time (the difference cancels start-up and import).
# Peak memory of the cslens run via /usr/bin/time -v.
set -euo pipefail
build=${1:-build}
iters=${2:-1000}
titers=${3:-200}
here=$(cd "$(dirname "$0")" && pwd)
torch_script=${TORCH_MTRNN:-$here/../../shared/bench/torch_mtrnn.py}
py=${PYTHON:-/usr/bin/python3}
if ! "$py" -c "import torch" 2>/dev/null; then
  echo "no torch for $py: install python3-torch (see ../shared/bench/README.md)" >&2
  exit 1
fi
tmp=$(mktemp -d)
OMP_NUM_THREADS=1 /usr/bin/time -v -o "$tmp/mem" "$build/bench/bench_mtrnn" --iterations "$iters" > "$tmp/cs"
cat "$tmp/cs"
peak_kb=$(awk -F': ' '/Maximum resident set size/ {print $2}' "$tmp/mem")
torch_run() {  # $1 iterations -> JSON on stdout, CPU seconds (user + sys) in $tmp/cpu_$1
  env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE OMP_NUM_THREADS=1 /usr/bin/time -f "%U %S" -o "$tmp/t_$1" \
    "$py" "$torch_script" --threads 1 --iterations "$1" --json-only | tail -1
  awk '{print $1 + $2}' "$tmp/t_$1" > "$tmp/cpu_$1"
}
short=$((titers / 4))
torch_run "$short" > /dev/null
torch_run "$titers" > "$tmp/torch"
cat "$tmp/torch"
"$py" - "$tmp" "$peak_kb" "$short" "$titers" <<'PY'
import json, sys
d, kb, short, long_ = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
c = json.loads(open(f"{d}/cs").readline())
t = json.loads(open(f"{d}/torch").read())
tc = (float(open(f"{d}/cpu_{long_}").read()) - float(open(f"{d}/cpu_{short}").read())) / (long_ - short)
print(f"wall: cslens {c['seconds_per_iteration']*1e3:.2f} ms/it, pytorch {t['seconds_per_iteration']*1e3:.2f} ms/it, "
      f"ratio {t['seconds_per_iteration']/c['seconds_per_iteration']:.1f}x, 150000 iterations {c['minutes_for_150000']:.2f} min")
print(f"cpu:  cslens {c['cpu_seconds_per_iteration']*1e3:.2f} ms/it, pytorch {tc*1e3:.2f} ms/it, "
      f"ratio {tc/c['cpu_seconds_per_iteration']:.1f}x, 150000 iterations {c['cpu_minutes_for_150000']:.2f} min")
print(f"peak RSS of cslens training + recognition benchmark: {kb/1024:.0f} MB")
PY
rm -rf "$tmp"
