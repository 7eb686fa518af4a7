# cuRobo spheres for another robot: the built-in Denso has links base, link1 .. link6
collision_spheres:
  link1:
    - center: [0.0, 0.0, 0.1]
      radius: 0.05
  panda_link0:
    - center: [0.0, 0.0, 0.05]
      radius: 0.08
