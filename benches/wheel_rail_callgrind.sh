#!/usr/bin/env bash
# Instructions per call of the simulate bench's wheel/rail element (issue 15) under valgrind's
# callgrind, for each output of benches/examples/wheel_rail_profile.rs (generalised forces alone,
# vertical force and L/V, every detail): the difference of the totals of 20 000 and 60 000 calls
# over 40 000, the loop's own few instructions per call included.
#   bash benches/wheel_rail_callgrind.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
cargo build --release -p freightdyn-benches --example wheel_rail_profile
bin=target/release/examples/wheel_rail_profile
out=target/simulate-callgrind
mkdir -p "$out"
total() {
    valgrind --tool=callgrind --callgrind-out-file="$out/wr.out" "$bin" "$1" "$2" > /dev/null 2>&1
    callgrind_annotate "$out/wr.out" 2>/dev/null | awk '/PROGRAM TOTALS/ && !done {gsub(",", "", $1); print $1; done = 1}'
}
for output in generalised loads details; do
    a=$(total "$output" 20000)
    b=$(total "$output" 60000)
    echo "$output: $(( (b - a) / 40000 )) instructions per call"
done
