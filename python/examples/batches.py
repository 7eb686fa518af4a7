# Many configurations at once: sphere centres for 10,000 random joint vectors, then one collide and
# one distance answer per configuration (the queries run on all cores, without the GIL).
import numpy as np
import sphereguard as sg

robot = sg.Robot()
index = sg.SphereIndex(sg.spherize())
lo, hi = robot.joint_limits.T
qs = np.random.default_rng(0).uniform(lo, hi, size=(10000, robot.dof))
batch = robot.sphere_centers_batch(qs)                      # (10000, 5, 3)
free = ~index.collide_batch(batch, robot.sphere_radii)      # one bool per configuration
d = index.distance_batch(batch, robot.sphere_radii, threads=2)
print("configurations:", len(qs), "collision-free:", int(free.sum()))
print("clearest:", int(np.argmax(d.min_clearance)), f"{d.min_clearance.max():.6f}")
