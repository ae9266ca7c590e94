#!/usr/bin/env bash
# Runs one chain of the finite-size study: the pre-shear (resumed if stopped), then the sweep.
# Usage, from this directory: ./run_chain.sh NAME [thicken binary], NAME being n500, n1000,
# n4000, n500_seed2, ...: preshear_NAME.toml -> preshear/NAME, then sweep_NAME.toml -> NAME/.
set -euo pipefail
name=$1
[[ $name == n* ]] || name=n$name  # a bare N names the first seed
thicken=${2:-../../build/thicken}
status() { /usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['status'])" "$1" 2>/dev/null || echo none; }
case $(status preshear/$name/summary.json) in
  complete) ;;
  none) "$thicken" run preshear_$name.toml --out preshear/$name ;;
  *) "$thicken" run preshear_$name.toml --out preshear/$name --resume-or-start ;;
esac
"$thicken" sweep sweep_$name.toml
