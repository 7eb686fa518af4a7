# A small scene for the report tests: one horizontal plate above the arm and a short straight path
# along its underside that runs out of the arm's reach, so some waypoints fail (verdict UNSAFE).
structure:
  plates:
    - name: plate
      center: [0.6, 0.0, 0.90]          # plate centre (m)
      size: [1.6, 0.6]                  # along x and y (m)
      thickness: 0.02                   # along z (m)

robot:
  model: denso_vm6083
  base_position: [0.0, 0.0, -0.30]
  spheres: paper
  start_deg: [0, 0, 90, 0, 90, 0]

task:
  path:
    corners:                            # on the plate's bottom face (z = 0.89)
      - [0.2, 0.0, 0.89]
      - [1.4, 0.0, 0.89]
    normals:
      - [0, 0, -1]
  waypoints: 12
  standoff: 0.10
  cone_deg: 45
