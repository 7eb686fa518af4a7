# Spherize a scene, index its spheres and query the robot's spheres at one configuration.
import numpy as np
import sphereguard as sg

scene = sg.Scene.load("scenes/bridge.yaml")   # or sg.Scene.default(), or pass the path itself
spheres = sg.spherize(scene)                   # ValueError if the certificate is unsafe
print("spheres:", len(spheres), spheres.guaranteed_clearance, spheres.certificate["safe"])
index = sg.SphereIndex(spheres)                # or sg.SphereIndex(centers_n_by_3, radius)

robot = sg.Robot(scene)                        # the scene's arm and sphere model
q = np.radians([90, -10, 75, 0, 90, 0])        # joint angles (rad)
centers = robot.sphere_centers(q)              # (5, 3) for the paper's spheres, m, world frame
print("collide:", index.collide(centers, robot.sphere_radii))
d = index.distance(centers, robot.sphere_radii, cutoff=1.0)
print("clearance:", " ".join(f"{c:.6f}" for c in d.clearance))
print("min clearance:", f"{d.min_clearance:.6f}", "body", d.min_body, robot.sphere_names[d.min_body])
print("zero pose collides:", index.collide(robot.sphere_centers(np.zeros(robot.dof)),
                                           robot.sphere_radii))
