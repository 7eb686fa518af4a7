# Intruders for `sphereguard simulate` (docs/formats.md, "Intruder files"), for the default bridge:
# a hose swinging across the wrist's way while the arm cleans the web. W frame, metres, seconds.
intruders:
  - name: hose
    sphere: {radius: 0.04}              # or box: {half_extents: [hx, hy, hz], rotation_rpy_deg: [r, p, y]}
    appears_s: 0.0                      # absent before this time (s)
    path:                               # its centre over time; held before the first and after the last
      - {t_s: 3.0, position: [0.5, 0.26, 0.86]}
      - {t_s: 7.0, position: [-0.5, 0.26, 0.86]}
