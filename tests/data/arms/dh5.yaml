# A 5-joint DH arm (fewer joints than the Denso) with a sphere list, cleaning a short line on the
# top face of a block beside it. Units: metres; angles in degrees where the key ends in _deg.
structure:
  boxes:
    - name: block
      center: [0.60, 0.0, 0.30]
      half_extents: [0.15, 0.30, 0.20]   # top face at z = 0.50 (m)
robot:
  model: dh
  dh:                                    # standard DH rows (m, deg)
    - {a: 0.0, alpha_deg: 90, d: 0.40, offset_deg: 0, min_deg: -170, max_deg: 170}
    - {a: 0.40, alpha_deg: 0, d: 0.0, offset_deg: 90, min_deg: -120, max_deg: 120}
    - {a: 0.35, alpha_deg: 0, d: 0.0, offset_deg: 0, min_deg: -150, max_deg: 150}
    - {a: 0.0, alpha_deg: 90, d: 0.0, offset_deg: 90, min_deg: -120, max_deg: 120}
    - {a: 0.0, alpha_deg: 0, d: 0.10, offset_deg: 0, min_deg: -180, max_deg: 180}
  base_position: [0.0, 0.0, 0.0]
  tool:
    position: [0.0, 0.0, 0.15]           # nozzle tip in the flange frame (m)
    axis: [0.0, 0.0, 1.0]
  spheres:
    list:                                # link k = the frame after joint k (0 = base)
      - {name: base, link: 0, center: [0, 0, 0.20], radius: 0.10}
      - {name: shoulder, link: 1, center: [0, 0, 0], radius: 0.09}
      - {name: upper_arm, link: 2, center: [-0.20, 0, 0], radius: 0.07}
      - {name: elbow, link: 2, center: [0, 0, 0], radius: 0.07}
      - {name: forearm, link: 3, center: [-0.175, 0, 0], radius: 0.06}
      - {name: wrist, link: 3, center: [0, 0, 0], radius: 0.06}
      - {name: nozzle, link: 5, center: [0, 0, 0.11], radius: 0.044}
  start_deg: [0, -30, -90, -60, 0]
task:
  path:
    corners:
      - [0.60, -0.15, 0.50]
      - [0.60, 0.15, 0.50]
    normals:
      - [0, 0, 1]
  waypoints: 12
  standoff: 0.10
  cone_deg: 45
env_spheres:
  radius: 0.02
  robot_radius: 0.044
  safety_distance: 0.006
  layout: hex
