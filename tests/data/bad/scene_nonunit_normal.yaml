# A path normal that is not a unit vector ([0, 1, 1] has length 1.414).
structure:
  boxes:
    - name: b
      center: [0.6, 0, 0.9]
      half_extents: [0.3, 0.3, 0.01]
task:
  path:
    corners:
      - [0.4, 0.0, 0.89]
      - [0.8, 0.0, 0.89]
    normals:
      - [0, 1, 1]
