collision_spheres:
  link2:
    - centre: [0.0, 0.0, 0.1]
      radius: 0.05
