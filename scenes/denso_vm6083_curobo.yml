# cuRobo-style collision spheres for scenes/denso_vm6083.urdf: covering_spheres of the
# Denso link capsules (docs/robot.md, margin 0.01 m) in URDF link frames (m).
# Written by scripts/denso_urdf.py.
collision_spheres:
  link1:
    - center: [0.0, 0.0, 0.09999999999999998]
      radius: 0.11
    - center: [0.0, 0.0, 0.175]
      radius: 0.11
    - center: [0.0, 0.0, 0.25]
      radius: 0.11
    - center: [0.0, 0.0, 0.32499999999999996]
      radius: 0.11
    - center: [0.0, 0.0, 0.4]
      radius: 0.11
    - center: [0.0, 0.0, 0.475]
      radius: 0.11
    - center: [0.0, 0.0, 0.475]
      radius: 0.11
    - center: [0.09, 0.0, 0.475]
      radius: 0.11
    - center: [0.18, 0.0, 0.475]
      radius: 0.11
  link2:
    - center: [0.0, 0.0, 0.0]
      radius: 0.09
    - center: [0.07700000000000001, 0.0, 0.0]
      radius: 0.09
    - center: [0.15400000000000003, 0.0, 0.0]
      radius: 0.09
    - center: [0.23099999999999998, 0.0, 0.0]
      radius: 0.09
    - center: [0.30800000000000005, 0.0, 0.0]
      radius: 0.09
    - center: [0.385, 0.0, 0.0]
      radius: 0.09
  link3:
    - center: [0.0, 0.0, 0.0]
      radius: 0.09
    - center: [-0.05, 0.0, 0.0]
      radius: 0.09
    - center: [-0.1, 0.0, 0.0]
      radius: 0.09
    - center: [-0.1, 0.0, 0.0]
      radius: 0.06999999999999999
    - center: [-0.1, -0.06357142857142857, 0.0]
      radius: 0.06999999999999999
    - center: [-0.1, -0.12714285714285714, 0.0]
      radius: 0.06999999999999999
    - center: [-0.1, -0.1907142857142857, 0.0]
      radius: 0.06999999999999999
    - center: [-0.1, -0.2542857142857143, 0.0]
      radius: 0.06999999999999999
    - center: [-0.1, -0.3178571428571429, 0.0]
      radius: 0.06999999999999999
    - center: [-0.1, -0.3814285714285714, 0.0]
      radius: 0.06999999999999999
    - center: [-0.1, -0.445, 0.0]
      radius: 0.06999999999999999
  link5:
    - center: [0.0, 0.0, 0.0]
      radius: 0.06
    - center: [0.0, -0.045, 0.0]
      radius: 0.06
    - center: [0.0, -0.09, 0.0]
      radius: 0.06
  flange:
    - center: [0.0, 0.0, 0.0]
      radius: 0.03
    - center: [0.0, 0.0, 0.04333333333333333]
      radius: 0.03
    - center: [0.0, 0.0, 0.08666666666666667]
      radius: 0.03
    - center: [0.0, 0.0, 0.13]
      radius: 0.03
