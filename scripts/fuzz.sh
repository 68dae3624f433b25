#!/bin/sh
# Runs each fuzz target of fuzz/ for a bounded time (CONTRIBUTING.md, "Fuzzing").
#
#   scripts/fuzz.sh [SECONDS] [TARGET...]     default: 60 seconds, every target
#
# cargo-fuzz needs a nightly toolchain and the cargo-fuzz subcommand; without either the script
# says so and skips (exit 0), so that it can sit in any checklist. The seed corpus is
# fuzz/corpus/<target>/ (kept in the repository); what a run adds to it goes to
# fuzz/target/corpus/<target>/ (ignored), a crash to fuzz/artifacts/<target>/.
set -eu

seconds=${1:-60}
[ $# -gt 0 ] && shift
targets=${*:-descriptor dynamic_model}
root=$(cd "$(dirname "$0")/.." && pwd)

if ! rustup toolchain list 2>/dev/null | grep -q '^nightly'; then
    echo "fuzz.sh: no nightly toolchain (rustup toolchain install nightly); skipping" >&2
    exit 0
fi
if ! cargo fuzz --version >/dev/null 2>&1; then
    echo "fuzz.sh: no cargo-fuzz (cargo install cargo-fuzz); skipping" >&2
    exit 0
fi

cd "$root/fuzz"
for target in $targets; do
    work="$root/fuzz/target/corpus/$target"
    mkdir -p "$work"
    echo "fuzz.sh: $target for ${seconds}s"
    # New inputs go to the work folder; the seeds are read, never rewritten.
    cargo +nightly fuzz run "$target" "$work" "$root/fuzz/corpus/$target" -- \
        -max_total_time="$seconds" -max_len=65536 -timeout=10 -rss_limit_mb=4096
done
