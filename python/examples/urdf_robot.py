# A robot from a URDF file without a scene: its base frame is the world frame.
import numpy as np
import sphereguard as sg

robot = sg.Robot.from_urdf("scenes/denso_vm6083_spheres.urdf", "flange")  # its <sphere> elements
print(robot)
q = np.radians([90, -10, 75, 0, 90, 0])
print("flange:", " ".join(f"{v:.6f}" for v in robot.tool_pose(q)[:3, 3]))  # tip = flange origin
# The bridge scene's base stands 0.30 m below its world origin: the bridge in this robot's frame.
bridge = sg.spherize()
index = sg.SphereIndex(bridge.centers + [0.0, 0.0, 0.30], bridge.radius)
d = index.distance(robot.sphere_centers(q), robot.sphere_radii)
print("min clearance:", f"{d.min_clearance:.6f}", "body", d.min_body)
