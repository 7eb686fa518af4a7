# A box of 2000 km: one item is at most 10 km across.
structure:
  boxes:
    - name: deck
      center: [0, 0, 0]
      half_extents: [1e6, 1, 1]
