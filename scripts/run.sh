#!/usr/bin/env bash
# Installs the dependencies, builds, and shows shear thickening: with no arguments, the default
# scene at four stresses (examples/default/flow_curve.toml), printed as a table of sigma/sigma0,
# eta_r and f and drawn as a figure. With arguments, `thicken run ARGS` into a new directory
# under runs/ (e.g. scripts/run.sh examples/friction/n500_stress1.toml).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
thicken="${BUILD_DIR:-build}/thicken"
if [[ $# -gt 0 ]]; then
  out="runs/$(date +%Y%m%d-%H%M%S)"
  exec "$thicken" run "$@" --out "$out"
fi

"$thicken" sweep examples/default/flow_curve.toml
sweep=examples/default/flow_curve
echo
# The table, from the sweep's flowcurve.csv (columns named in its header).
awk -F, 'NR == 1 { for (k = 1; k <= NF; k++) col[$k] = k
                   printf "%14s %16s %8s\n", "sigma/sigma0", "eta_r", "f"; next }
         { printf "%14g %9.1f +- %4.1f %8.3f\n", $col["control_value"], $col["eta_r"],
                  $col["eta_r_sem"], $col["f"] }' "$sweep/flowcurve.csv" | sort -g -k1,1
if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  if /usr/bin/python3 tools/plot_flow_curves.py "$sweep" > /dev/null 2> "$sweep/plot.log"; then
    echo "figure: $sweep/figures/flow_curves.png"
  else
    echo "the figure failed: see $sweep/plot.log" >&2
  fi
else
  echo "(no figure: Debian's python3-matplotlib is not installed)"
fi
echo "runs and flowcurve.csv in $sweep/"
