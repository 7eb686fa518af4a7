# A 7-joint arm (iiwa_like.urdf, spheres from its sphere collision elements) cleaning a short line on
# the top face of a block beside it. Units: metres; angles in degrees where the key ends in _deg.
structure:
  boxes:
    - name: block
      center: [0.60, 0.0, 0.30]
      half_extents: [0.15, 0.30, 0.20]   # top face at z = 0.50 (m)
robot:
  model: urdf
  urdf: iiwa_like.urdf
  base_link: base_link
  tip_link: flange
  base_position: [0.0, 0.0, 0.0]
  tool:
    position: [0.0, 0.0, 0.15]           # nozzle tip in the flange frame (m)
    axis: [0.0, 0.0, 1.0]
  spheres: urdf
  start_deg: [0, 40, 0, -80, 0, 60, 0]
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
