collision_spheres:
  link2:
    - center: [0.1, 0.0, 0.0]
      radius: 0.05
  link2:
    - center: [0.2, 0.0, 0.0]
      radius: 0.05
