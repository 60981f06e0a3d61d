#!/bin/sh
# The stability sweep benchmark (a benchmark, not a test; issue 12, "Speed"): Type-E's
# 24-heading sweep at the default procedure, timed in a release build, then again at half the
# step, with each heading's θ_tip at both steps and the largest |Δθ_tip|. Each θ_tip is the
# middle of a bracket at most 0.1° wide, so two converged runs can differ by up to 0.1° from
# the bisection alone. Prints the load average before and after; the progress lines go to
# OUT/dt.log and OUT/half.log.
#
#   cargo build --release -p roverdyn-cli && sh examples/stability_sweep.sh [OUT]
set -eu
here=$(dirname "$0")
out=${1:-out/stability_sweep}
bin=${ROVERDYN:-$here/../target/release/roverdyn}
scenario=${SCENARIO:-builtin:type-e}
cat /proc/loadavg
mkdir -p "$out"
start=$(date +%s.%N)
"$bin" stability "$scenario" --headings 0:360:15 --out "$out/dt" > /dev/null 2> "$out/dt.log"
end=$(date +%s.%N)
awk -v a="$start" -v b="$end" 'BEGIN { printf "sweep at the default step: %.1f s wall\n", b - a }'
cat /proc/loadavg
dt=$(grep -o '"dt_s": *[0-9.e+-]*' "$out/dt/stability.json" | head -n 1 | sed 's/.*: *//')
half=$(awk -v dt="$dt" 'BEGIN { printf "%.10g", dt / 2 }')
"$bin" stability "$scenario" --headings 0:360:15 --dt-s "$half" --out "$out/half" > /dev/null 2> "$out/half.log"
echo "dt = $dt s against dt/2 = $half s"
# stability.csv: heading_deg,com_height_m,tipover_deg,...,runs (column 8).
paste -d, "$out/dt/stability.csv" "$out/half/stability.csv" | awk -F, '
  NR == 1 { printf "%8s %10s %10s %8s %5s %5s\n", "psi_deg", "theta_dt", "theta_dt/2", "|d|_deg", "runs", "runs/2"; next }
  {
    n = NF / 2; d = $3 - $(n + 3); if (d < 0) d = -d; if (d > max) max = d
    printf "%8s %10.2f %10.2f %8.3f %5s %5s\n", $1, $3, $(n + 3), d, $8, $(n + 8)
  }
  END { printf "largest |dtheta_tip| over headings: %.3f deg\n", max }'
