structure:
  clouds:
    - name: scan
      file: no_such_scan.ply
      noise: 0.001
