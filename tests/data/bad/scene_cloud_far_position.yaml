structure:
  clouds:
    - name: scan
      file: ../../../scenes/scans/bridge_scan_a.ply
      position: [0, 2e7, 0]
