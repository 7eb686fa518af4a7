# One nozzle pose, a trajectory check and a planned motion, against the scene's certified spheres.
import numpy as np
import sphereguard as sg

solver = sg.PoseSolver("scenes/bridge.yaml")
target, normal = np.array([0.0, 0.76, 0.50]), np.array([0.0, 0.0, -1.0])  # the flange underside
pose = solver.solve_cold(target, normal)
print(pose)
print("q:", " ".join(f"{v:.6f}" for v in pose.q))                # rad
print("verified:", solver.verify(pose.q, target, normal).success)

qs = np.stack([solver.home, pose.q])                               # a two-row trajectory (rad)
check = solver.check_trajectory(qs)                                # as `sphereguard check`
print("check:", check.safe, check.verdict)
plan = solver.plan_motion(solver.home, pose.q, seed=1)             # every segment certified
print("plan:", plan["status"], len(plan["waypoints"]), "waypoints", f"{plan['duration_s']:.3f} s")
print("planned check:", solver.check_trajectory(plan["waypoints"]).safe)
