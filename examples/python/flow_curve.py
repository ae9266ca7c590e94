#!/usr/bin/env python3
"""A frictional flow curve from Python: the default scene (N = 300, phi = 0.53, xi = 0.2, with
lubrication and critical-load friction) at three stresses, as a table.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/flow_curve.py [OUT_DIR]
"""
import sys
from pathlib import Path

import thicken

out = Path(sys.argv[1] if len(sys.argv) > 1 else "python_flow_curve")
scene = thicken.Scene.default().with_values(
    {"run.strain": 0.5, "run.average_from": 0.25, "run.average_to": 0.5})
print("sigma/sigma0   eta_r    f")
for stress in (0.3, 3, 30):
    run = thicken.run(scene.with_values({"control.shear_stress": stress}), out / f"stress{stress}")
    print(f"{stress:12g} {run.summary['eta_r']['mean']:7.1f} {run.summary['f']['mean']:6.3f}")
