# Three corner labels for a path of two corners.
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
      - [0, 0, -1]
    corner_labels: [A, B, C]
