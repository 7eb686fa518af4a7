collision_spheres:
  link2:
    - center: [0.0, 0.0, 0.1]
      radius: large
