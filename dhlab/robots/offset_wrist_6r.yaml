name: Offset-shoulder 6R with a spherical wrist (teaching example)
convention: standard
source: "Teaching example, not a commercial robot: a Puma-sized arm (Corke, robotics-toolbox-matlab mdl_puma560.m) with a shoulder offset a1 and a skewed upper arm (alpha2 = 20°), so that no two of axes 1, 2, 3 meet or are parallel; the wrist follows Siciliano et al. 2009 sec. 2.12.2 (spherical wrist, kinematic decoupling). It is IK-Geo's 'spherical' family (Elias & Wen 2022, arXiv:2211.05737, sec. IV), solved by subproblem 5."
units: {length: m, angle: deg}
joints:
  - {type: revolute, a: 0.15, alpha: 90, d: 0.45, theta: 0, limits: [-170, 170]}
  - {type: revolute, a: 0.40, alpha: 20, d: 0.10, theta: 0, limits: [-120, 120]}
  - {type: revolute, a: 0.05, alpha: 90, d: 0, theta: 0, limits: [-150, 150]}
  - {type: revolute, a: 0, alpha: -90, d: 0.38, theta: 0, limits: [-180, 180]}
  - {type: revolute, a: 0, alpha: 90, d: 0, theta: 0, limits: [-120, 120]}
  - {type: revolute, a: 0, alpha: 0, d: 0.08, theta: 0, limits: [-180, 180]}
configurations: {qz: [0, 0, 0, 0, 0, 0], qr: [0, 30, -30, 0, 45, 0]}
