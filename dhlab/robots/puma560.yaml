name: Puma 560
convention: standard
source: "Corke, robotics-toolbox-python models/DH/Puma560.py (kinematics: Corke & Armstrong-Helouvry, ICRA 1994); d1 = 26.45 in includes the pedestal"
units: {length: m, angle: deg}
joints:
  - {type: revolute, a: 0, alpha: 90, d: 0.67183, theta: 0, limits: [-160, 160]}
  - {type: revolute, a: 0.4318, alpha: 0, d: 0, theta: 0, limits: [-110, 110]}
  - {type: revolute, a: 0.0203, alpha: -90, d: 0.15005, theta: 0, limits: [-135, 135]}
  - {type: revolute, a: 0, alpha: 90, d: 0.4318, theta: 0, limits: [-266, 266]}
  - {type: revolute, a: 0, alpha: -90, d: 0, theta: 0, limits: [-100, 100]}
  - {type: revolute, a: 0, alpha: 0, d: 0, theta: 0, limits: [-266, 266]}
configurations:
  qz: [0, 0, 0, 0, 0, 0]
  qr: [0, 90, -90, 0, 0, 0]
  qs: [0, 0, -90, 0, 0, 0]
  qn: [0, 45, 180, 0, 45, 0]   # Corke's nominal pose; q3 = 180 deg lies outside his +-135 deg limit (robots-reference sec. 8)
