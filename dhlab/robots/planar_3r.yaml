name: Planar 3R
convention: standard
source: "Corke, robotics-toolbox-python models/DH/Planar3.py (a = 1, 1, 1); Siciliano et al. 2009 Table 2.1"
units: {length: m, angle: deg}
joints:
  - {type: revolute, a: 1, alpha: 0, d: 0, theta: 0, limits: [-180, 180]}
  - {type: revolute, a: 1, alpha: 0, d: 0, theta: 0, limits: [-180, 180]}
  - {type: revolute, a: 1, alpha: 0, d: 0, theta: 0, limits: [-180, 180]}
configurations: {qz: [0, 0, 0], qn: [30, 45, -60]}
