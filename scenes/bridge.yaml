# The default bridge section (DESIGN.md section 6): two I-beams under a deck slab.
# Units: metres; angles in degrees only where the key ends in _deg. World frame: z up, beams along x.
structure:
  ibeams:
    - name: beam_left
      bottom_center: [0.0, -0.70, 0.50]   # centre of the bottom flange's bottom face (m)
      rotation_rpy_deg: [0, 0, 0]         # roll, pitch, yaw about world x, y, z (deg)
      length: 2.0                         # along the beam's local x (m)
      depth: 0.60                         # flange to flange (m)
      flange_width: 0.30                  # along local y (m)
      flange_thickness: 0.02              # (m)
      web_thickness: 0.012                # (m)
    - name: beam_right
      bottom_center: [0.0, 0.70, 0.50]
      length: 2.0
      depth: 0.60
      flange_width: 0.30
      flange_thickness: 0.02
      web_thickness: 0.012
  plates:
    - name: deck
      center: [0.0, 0.0, 1.20]            # plate centre (m)
      size: [2.0, 2.4]                    # along local x and y (m)
      thickness: 0.20                     # along local z (m)
  boxes: []                               # extra boxes: name, center, half_extents, rotation_rpy_deg

env_spheres:
  radius: 0.02            # R, environment sphere radius (m); must exceed safety_distance
  robot_radius: 0.044     # r, the smallest robot sphere (m); sets the spacing
  safety_distance: 0.006  # Ds, clearance guaranteed to the real surface (m)
  layout: hex             # hex (fewest spheres) or square
