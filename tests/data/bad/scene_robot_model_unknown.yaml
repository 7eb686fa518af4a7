structure: {boxes: [{name: b, center: [0, 0, 3], half_extents: [0.1, 0.1, 0.1]}]}
robot:
  model: scara
