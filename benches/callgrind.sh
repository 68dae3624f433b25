#!/bin/sh
# Exact instruction counts of the contenders of `benches/integrators.rs`, whatever the load:
# each contender runs once under callgrind, counted from its entry to its return, and the
# instructions inside the model's `acceleration` are told apart from the integrator's own.
#
#   sh benches/callgrind.sh [contender ...]
#
# Contenders: nbm_dopri5 ode_solvers_dopri5 nbm_rk4 ode_solvers_rk4 realtime_rk4
# realtime_dopri5_fixed realtime_dopri5_adaptive (all by default).
# Extra cargo flags (a target directory, RUSTFLAGS for `-C target-cpu=native`) come from the
# environment as for any cargo build.
set -eu

if [ $# -eq 0 ]; then
    set -- nbm_dopri5 ode_solvers_dopri5 nbm_rk4 ode_solvers_rk4 realtime_rk4 \
        realtime_dopri5_fixed realtime_dopri5_adaptive
fi
binary=$(cargo bench --bench integrators --no-run --message-format=json 2>/dev/null \
    | sed -n 's/.*"executable":"\([^"]*\)".*/\1/p' | tail -n 1)
if [ -z "$binary" ]; then
    echo "could not build benches/integrators.rs" >&2
    exit 1
fi
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

echo "| contender | steps | rejected | evaluations | instructions | in acceleration | own | own per step |"
echo "|---|---:|---:|---:|---:|---:|---:|---:|"
for name in "$@"; do
    valgrind --tool=callgrind --collect-atstart=no --toggle-collect="*integrators::$name" \
        --callgrind-out-file="$out/$name.out" "$binary" --count "$name" >"$out/$name.txt" 2>/dev/null
    # "nbm_dopri5: 1696 steps, 103 rejected, 10177 evaluations, motor at … rad/s"
    steps=$(sed -n 's/.*: \([0-9]*\) steps.*/\1/p' "$out/$name.txt")
    rejected=$(sed -n 's/.* \([0-9]*\) rejected.*/\1/p' "$out/$name.txt")
    evaluations=$(sed -n 's/.* \([0-9]*\) evaluations.*/\1/p' "$out/$name.txt")
    total=$(callgrind_annotate "$out/$name.out" 2>/dev/null | sed -n 's/^ *\([0-9,]*\) .*PROGRAM TOTALS.*/\1/p' | tr -d ,)
    model=$(callgrind_annotate --inclusive=yes "$out/$name.out" 2>/dev/null \
        | grep 'as nbm_runtime::model::Model<65_*usize>>::acceleration' \
        | head -n 1 | sed -n 's/^ *\([0-9,]*\) .*/\1/p' | tr -d ,)
    own=$((total - model))
    echo "| $name | $steps | $rejected | $evaluations | $total | $model | $own | $((own / steps)) |"
done
