# The main job, as `sphereguard bridge` runs it: 88 waypoints solved and verified, every motion
# between them certified, a verdict, and the command line's output files with the report.
import pathlib
import sys

import numpy as np
import sphereguard as sg

job = sg.run_bridge("scenes/bridge.yaml")     # a Scene, a path or None (the built-in bridge)
print(job)
print("verdict:", job.verdict)                # "SAFE: all 88 waypoints solved and verified, ..."
print("trajectory:", job.trajectory.shape)    # (88, dof) rad; NaN rows where a waypoint failed
print("min distance:", f"{np.nanmin(job.distances[:, :-2]):.6f}")  # d1..dk (m), then flange, tip
out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "out/python")
job.write(out)                                # the CSV and JSON files, report.html and the SVGs
print("files:", " ".join(sorted(f.name for f in out.iterdir() if not f.name.startswith("."))))
