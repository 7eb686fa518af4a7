# The default bridge (scenes/bridge.yaml) with a bracket found on the right beam's web after the run:
# the updated scene of `sphereguard replan` (docs/changes.md). Only the boxes differ from bridge.yaml.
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
  boxes:                                  # extra boxes: name, center, half_extents, rotation_rpy_deg
    - name: bracket                       # 8 x 18 x 8 cm, in the wrist's way at waypoints 1 and 53-56
      center: [0.10, 0.60, 0.80]
      half_extents: [0.04, 0.09, 0.04]

# The arm (docs/robot.md). model: denso_vm6083 (the built-in DH table, a public teaching model of
# the robot, not a datasheet) or dh (then give `dh:` with a, alpha_deg, d, offset_deg, min_deg, max_deg
# per joint, standard DH).
robot:
  model: denso_vm6083
  base_position: [0.0, 0.0, -0.30]      # base frame origin in the world (m): 0.80 m below the beams
  base_rotation_rpy_deg: [0, 0, 0]      # (deg)
  tool:
    position: [0.0, 0.0, 0.15]          # nozzle tip in the flange frame (m)
    axis: [0.0, 0.0, 1.0]               # nozzle direction in the flange frame (unit)
  spheres: paper                        # paper (the five spheres of the paper) or covering
  start_deg: [90, -10, 75, 0, 90, 0]    # warm start for the first waypoint (deg)
  # Home (stow) pose, one angle per joint within the limits (deg): upper arm leaning back, forearm
  # folded down over it, wrist tucked, all in the bay between the beams and under the deck (every
  # robot sphere 0.35 m clear). The job plans home -> first waypoint and last waypoint -> home.
  home_deg: [0, -30, 160, 0, 40, 0]
  # Optional per-joint limits of the time stamps (t_s), deg/s and deg/s^2; absent = the Denso's
  # conservative defaults of docs/planning.md (no datasheet figure was found):
  # velocity_limits_deg_s: [57.3, 57.3, 57.3, 114.6, 114.6, 114.6]
  # acceleration_limits_deg_s2: [114.6, 114.6, 114.6, 229.2, 229.2, 229.2]

# The cleaning task: the A-F path on the inner face of the beam at y = +0.70, in the plane x = 0.
task:
  # Instead of `path`, your own targets (docs/formats.md, "The task section"): a CSV file
  #   targets: example_targets.csv      # x,y,z,nx,ny,nz[,name,segment], m; or `bridge --targets`
  # or a list: targets: [{position: [0.0, 0.694, 1.0], normal: [0, -1, 0], segment: web}, ...]
  path:
    corners:                            # polyline on the real surface (m)
      - [0.0, 0.694, 1.06]              # A: web, 20 mm below the top flange
      - [0.0, 0.694, 0.54]              # B: web, 20 mm above the bottom flange
      - [0.0, 0.694, 0.52]              # web / bottom-flange junction
      - [0.0, 0.55, 0.52]               # C: tip of the flange's top face
      - [0.0, 0.55, 0.50]               # D: bottom face at the tip
      - [0.0, 0.70, 0.50]               # E: under the web
      - [0.0, 0.80, 0.50]               # F: 100 mm past the web
    normals:                            # outward normal of each segment (unit; one per segment)
      - [0, -1, 0]
      - [0, -1, 0]
      - [0, 0, 1]
      - [0, -1, 0]
      - [0, 0, -1]
      - [0, 0, -1]
    corner_labels: [A, B, "", C, D, E, F]   # the plots' x-axis marks ("" = none; default A, B, C, ...)
  waypoints: 88                         # spread evenly by arc length
  blend_length: 0.05                    # half-width of the normal turn at each corner (m)
  standoff: 0.10                        # nozzle tip to target (m)
  cone_deg: 45                          # nozzle within this angle of the surface normal (deg)
  weights:                              # residual r_i = weight_i * f_i (docs/design.md section 5)
    aim: 1.0                            # f0, f1: target on the nozzle axis (per m)
    cone: 0.01                          # f2: cone barrier
    standoff: 1.0                       # f3: stand-off (per m)
    limits: 0.01                        # f4: joint-limit barrier
    obstacle: 0.01                      # f5: obstacle barrier
    continuity: 0.001                   # ours: (q - q_warm) per rad, stops the nozzle roll drifting
    cone_slope_per_rad: 10.0            # k of f2
    limit_slope_per_rad: 10.0           # k of f4 (every joint)
    obstacle_slope_per_m: 50.0          # k of f5
  tolerances:                           # a pose is verified only within these
    aim: 0.002                          # target distance from the nozzle axis (m)
    standoff: 0.005                     # stand-off error (m)

env_spheres:
  radius: 0.02            # R, environment sphere radius (m); must exceed safety_distance
  robot_radius: 0.044     # r, the smallest robot sphere (m); sets the spacing
  safety_distance: 0.006  # Ds, clearance guaranteed to the real surface (m)
  layout: hex             # hex (fewest spheres) or square
