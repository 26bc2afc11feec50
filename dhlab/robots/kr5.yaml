name: KUKA KR5
convention: standard
source: "Corke, robotics-toolbox-python models/DH/KR5.py ('updated values from ARTE')"
units: {length: m, angle: deg}
joints:
  - {type: revolute, a: 0.18, alpha: -90, d: 0.40, theta: 0, limits: [-155, 155]}
  - {type: revolute, a: 0.60, alpha: 0, d: 0, theta: 0, limits: [-180, 65]}
  - {type: revolute, a: 0.12, alpha: 90, d: 0, theta: 0, limits: [-15, 158]}
  - {type: revolute, a: 0, alpha: -90, d: -0.62, theta: 0, limits: [-350, 350]}
  - {type: revolute, a: 0, alpha: 90, d: 0, theta: 0, limits: [-130, 130]}
  - {type: revolute, a: 0, alpha: 180, d: -0.115, theta: 0, limits: [-350, 350]}
configurations:
  qz: [0, 0, 0, 0, 0, 0]
  qk1: [45, 60, 45, 30, 45, 30]
