# plate.yaml with a bracket added under the plate, in the nozzle's way at some waypoints: the
# updated scene of the replan report's tests (`sphereguard replan --run DIR --scene this`).
structure:
  plates:
    - name: plate
      center: [0.6, 0.0, 0.90]          # plate centre (m)
      size: [1.6, 0.6]                  # along x and y (m)
      thickness: 0.02                   # along z (m)
  boxes:
    - name: bracket
      center: [0.80, 0.0, 0.74]         # m
      half_extents: [0.03, 0.03, 0.03]  # m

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
