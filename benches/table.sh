#!/bin/sh
# The tables of BENCHMARKS.md from the estimates of `cargo bench --bench typical`: for each
# method and shaft, per n, the median time per call of every contender, the generated model's
# time per degree of freedom, and the ratios the targets are stated in.
#
#   sh benches/table.sh [criterion directory ...]
#
# The directory defaults to where criterion writes: $CRITERION_HOME, else
# $CARGO_TARGET_DIR/criterion, else target/criterion. Given several (copies of the directory
# after each of several runs), each benchmark's time is its smallest median over them: on a
# shared machine, the run least disturbed by other load. A benchmark that did not run shows as —.
set -eu

if [ $# -eq 0 ]; then
    set -- "${CRITERION_HOME:-${CARGO_TARGET_DIR:-target}/criterion}"
fi
for dir in "$@"; do
    if [ ! -d "$dir" ]; then
        echo "no criterion results in $dir: run \`cargo bench --bench typical\` first" >&2
        exit 1
    fi
done
dirs="$*"

# The smallest median of one benchmark over the directories, in ns, or "-" where it has none.
# (criterion's estimates.json is one line of JSON.)
median() {
    for dir in $dirs; do
        file="$dir/$1/new/estimates.json"
        if [ -f "$file" ]; then
            # The file has no final newline: one is added, to keep the numbers apart.
            printf '%s\n' "$(sed -E 's/.*"median":\{"confidence_interval":\{[^}]*\},"point_estimate":([^,]+),.*/\1/' "$file")"
        fi
    done | sort -g | head -n 1 | grep . || echo -
}

for method in acceleration residual jacobians; do
    for shaft in no_bending bending; do
        echo
        echo "**$method, $(echo "$shaft" | tr _ ' ')** (median ns per call; ratios: the contender's time over generated's)"
        echo
        echo "| n | DOF | generated | ns/DOF | DynamicModel | × | dense LU | × | hand-written | generated / hand-written |"
        echo "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
        for n in 1 2 4 8 16 32 64; do
            if [ "$shaft" = bending ]; then dof=$((1 + 4 * n)); else dof=$((1 + 3 * n)); fi
            group="${method}_$shaft"
            echo "$n $dof $(median "$group/generated/$n") $(median "$group/dynamic/$n")" \
                "$(median "$group/dense_lu/$n") $(median "$group/handwritten/$n")"
        done | awk '
            function time(x) { return x == "-" ? "—" : (x < 100 ? sprintf("%.1f", x) : sprintf("%.0f", x)) }
            function speedup(x) { return (x == "-" || $3 == "-") ? "—" : sprintf("%.1f×", x / $3) }
            {
                per_dof = $3 == "-" ? "—" : sprintf("%.2f", $3 / $2)
                hand = ($6 == "-" || $3 == "-") ? "—" : sprintf("%.2f", $3 / $6)
                printf "| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", $1, $2, time($3), per_dof,
                    time($4), speedup($4), time($5), speedup($5), time($6), hand
            }'
    done
done

echo
echo "**The 16-BM with bending, all four contenders** (median ns per call)"
echo
echo "| method | generated | DynamicModel | dense LU | hand-written | generated / hand-written |"
echo "|---|---:|---:|---:|---:|---:|"
for method in acceleration residual jacobians; do
    group="${method}_bending"
    echo "$method $(median "$group/generated/16") $(median "$group/dynamic/16")" \
        "$(median "$group/dense_lu/16") $(median "$group/handwritten/16")"
done | awk '
    function time(x) { return x == "-" ? "—" : sprintf("%.0f", x) }
    {
        hand = ($5 == "-" || $2 == "-") ? "—" : sprintf("%.2f", $2 / $5)
        printf "| `%s` | %s | %s | %s | %s | %s |\n", $1, time($2), time($3), time($4), time($5), hand
    }'
