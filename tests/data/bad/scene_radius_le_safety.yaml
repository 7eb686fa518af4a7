structure:
  boxes:
    - name: a
      center: [0, 0, 0]
      half_extents: [0.5, 0.5, 0.5]
env_spheres:
  radius: 0.005
  safety_distance: 0.006
