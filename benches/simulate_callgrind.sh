#!/usr/bin/env bash
# Instructions per step of the simulator (issue 15) under valgrind's callgrind, which counts them
# whatever the machine's load: each case of benches/examples/simulate_profile.rs (L&N hopper,
# configuration 6, 3 mm front-truck disturbance at 20 m/s, dt = 1e-4 s, every 10th step recorded)
# is run for 0.1 s and for 0.3 s of simulated time, and the difference of the two programs' total
# instructions over the 2000 steps between them is the cost of a step with its recording and
# event checks (model build, stability check and set-up cancel out). dopri5 (rtol 1e-6, atol
# 1e-9) is reported per simulated second / 1e4 as well, i.e. per 1e-4 s of simulated time.
#   bash benches/simulate_callgrind.sh                 # every case
#   bash benches/simulate_callgrind.sh 9dof sie        # one model, one method (rk4-events, rk4,
#                                                      # semi-implicit-euler, dopri5)
#   SIMULATE_PROFILE_BIN=path bash benches/simulate_callgrind.sh 9dof sie   # count another build
#                                                      # (no cargo build); SIMULATE_CALLGRIND_OUT
#                                                      # = directory of the callgrind files
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
[ -n "${SIMULATE_PROFILE_BIN:-}" ] || cargo build --release -p freightdyn-benches --example simulate_profile
bin=${SIMULATE_PROFILE_BIN:-target/release/examples/simulate_profile}
out=${SIMULATE_CALLGRIND_OUT:-target/simulate-callgrind}
mkdir -p "$out"
total() {
    valgrind --tool=callgrind --callgrind-out-file="$out/cg.out" "$bin" "$1" "$2" "$3" > /dev/null 2>&1
    callgrind_annotate "$out/cg.out" 2>/dev/null | awk '/PROGRAM TOTALS/ && !done {gsub(",", "", $1); print $1; done = 1}'
}
case_ir() {
    local a b
    a=$(total "$1" 0.1 "$2")
    b=$(total "$1" 0.3 "$2")
    echo "$1 $2: $(( (b - a) / 2000 )) instructions per 1e-4 s of simulated time"
}
if [ $# -ge 2 ]; then
    case_ir "$1" "$2"
    exit 0
fi
for method in rk4-events rk4 semi-implicit-euler dopri5; do
    case_ir 9dof "$method"
done
for model in 17dof 23dof 5dof-rigid 9dof-rigid; do
    case_ir "$model" rk4-events
    case_ir "$model" semi-implicit-euler
done
