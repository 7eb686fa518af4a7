# A 2 m plate written in millimetres: 2000 m across passes the 10 km rule but needs ~1e10 spheres.
structure:
  boxes:
    - name: plate_mm
      center: [0, 0, 0]
      half_extents: [1000, 1000, 5]
