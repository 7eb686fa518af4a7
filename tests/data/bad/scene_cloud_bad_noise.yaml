structure:
  clouds:
    - name: scan
      file: cloud_nan.xyz
      noise: -0.001
