#!/bin/sh
# Writes the typical n-BM with bending of the benchmarks to standard output, for any n:
# `sh benches/typical_model.sh 64` is benches/models/typical_64_bending.yaml to the byte, and
# the larger ones (n = 128, 256, 1024) are made with it where a benchmark needs them.
#
# Usage: sh benches/typical_model.sh N
set -eu
case ${1:-} in
    '' | *[!0-9]* | 0*)
        echo "typical_model.sh: the number of branches must be a positive integer" >&2
        exit 2
        ;;
esac
awk -v n="$1" '
function bitreverse(x, bits,    r, b) {
    r = 0
    for (b = 0; b < bits; b++) { r = r * 2 + x % 2; x = int(x / 2) }
    return r
}
function row(first,    s, j) {
    s = "  - [" first
    for (j = 1; j <= n; j++) s = s ", 1"
    return s "]"
}
BEGIN {
    spans = int((n + 1) / 2)
    bits = 0
    while (2 ^ bits < n) bits++
    printf "# A typical %d-BM for the benchmarks (BENCHMARKS.md), N = %d: every branch a cam disc on the\n", n, 4 * n + 1
    print "# shaft (S1) and a spring-closed follower (S2) carrying a valve (S3);"
    print "# the shaft bending under every cam (S4)."
    print "#"
    print "# The values of examples/models/camshaft16.yaml (a 30 mm steel camshaft at 600 rpm), with the"
    print "# motor scaled to the number of branches (inertia 0.05 kg m^2, torque 0.009375 N m, slope 0.625 per"
    print "# branch: the 16-BM'"'"'s motor at n = 16). Phases follow a firing order spread evenly over the"
    print "# revolution (branch j at 360 * bitreverse(j - 1) / n degrees)."
    printf "# The shaft: %d span%s of 0.225 m between pinned bearings, two cams in each span (one for n = 1)\n", spans, spans == 1 ? "" : "s"
    print "# at a third and two thirds of it, none on a bearing."
    print "# Generated once by a throwaway script; edit by hand or regenerate all of them alike."
    print "de:"
    print row(1)
    for (r = 0; r < 3; r++) print row(0)
    print "params:"
    printf "  motor: { inertia: %.10g, drive: { linear: { torque: %.10g, speed: 62.832, slope: %.10g } } }\n", 0.05 * n, 0.009375 * n, 0.625 * n
    print "  branch:"
    print "    shaft: { inertia: 1.8e-3, stiffness: 6.0e4, zeta: 0.02 }"
    print "    cam:"
    print "      profile:"
    print "        - { rise: { law: cycloidal, angle_deg: 80, lift: 0.010 } }"
    print "        - { dwell: { angle_deg: 40 } }"
    print "        - { return: { law: cycloidal, angle_deg: 80 } }"
    print "        - { dwell: { angle_deg: 160 } }"
    print "    main: { mass: 0.35, stiffness: 4.0e6, zeta: 0.05, closing: { stiffness: 2.5e4, zeta: 0.02, force: 280.0 } }"
    print "    additional: { mass: 0.12, stiffness: 8.0e6, zeta: 0.03 }"
    print "  branches:"
    for (j = 1; j <= n; j++) printf "    %d: { cam: { phase_deg: %.10g } }\n", j, 360 * bitreverse(j - 1, bits) / n
    print "  bending:"
    print "    zeta: 0.02"
    at = ""
    for (k = 0; k < n; k++) at = at (k ? ", " : "") sprintf("%.10g", 0.225 * int(k / 2) + 0.075 * (1 + k % 2))
    printf "    stations: { at: [%s], mass: 1.1 }\n", at
    print "    beam:"
    printf "      length: %.10g\n", 0.225 * spans
    print "      EI: 8350.0"
    supports = ""
    for (k = 0; k <= spans; k++) supports = supports (k ? ", " : "") sprintf("{ at: %.10g, kind: pinned }", 0.225 * k)
    printf "      supports: [%s]\n", supports
}'
