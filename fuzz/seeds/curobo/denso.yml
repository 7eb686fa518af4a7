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
