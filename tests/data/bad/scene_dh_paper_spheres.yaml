# A 'dh' arm that is not the Denso (joint 2 is 0.5 m long) with the paper's Denso spheres.
structure:
  boxes:
    - name: b
      center: [1.0, 0, 0]
      half_extents: [0.2, 0.2, 0.2]
robot:
  model: dh
  dh:
    - {a: 0.18, alpha_deg: -90, d: 0.475, min_deg: -170, max_deg: 170}
    - {a: 0.50, alpha_deg: 0, d: 0, offset_deg: -90, min_deg: -90, max_deg: 135}
    - {a: -0.10, alpha_deg: 90, d: 0, offset_deg: 90, min_deg: -10, max_deg: 165}
    - {a: 0, alpha_deg: -90, d: 0.445, min_deg: -185, max_deg: 185}
    - {a: 0, alpha_deg: 90, d: 0, min_deg: -120, max_deg: 120}
    - {a: 0, alpha_deg: 0, d: 0.09, min_deg: -360, max_deg: 360}
  spheres: paper
