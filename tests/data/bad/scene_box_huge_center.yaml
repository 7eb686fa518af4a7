# A box far outside any real site: |x| > 1e7 m is refused (before any geometry work).
structure:
  boxes:
    - name: far
      center: [1e300, 0, 0]
      half_extents: [0.5, 0.5, 0.5]
