name: Planar 2R
convention: standard
source: "Corke, robotics-toolbox-python models/DH/Planar2.py (a1 = a2 = 1); Spong et al. 2020 sec. 3.3 (planar elbow)"
units: {length: m, angle: deg}
joints:
  - {type: revolute, a: 1, alpha: 0, d: 0, theta: 0, limits: [-180, 180]}
  - {type: revolute, a: 1, alpha: 0, d: 0, theta: 0, limits: [-180, 180]}
configurations: {qz: [0, 0], qr: [0, 90], q1: [0, 90], q2: [90, -90]}
