structure:
  boxes:
    - name: a
      center: [0, 0, 0]
      half_extents: [0.5, 0.5, 0.5]
      center: [5, 0, 0]
