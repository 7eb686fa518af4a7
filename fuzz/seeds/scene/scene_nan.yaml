structure:
  boxes:
    - name: b
      center: [0, .nan, 0]
      half_extents: [1, 1, 1]
