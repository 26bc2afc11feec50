name: ABB IRB 140
convention: standard
source: "Corke, robotics-toolbox-python models/DH/IRB140.py ('updated values from ARTE'); ABB IRB 140 product specification"
units: {length: m, angle: deg}
joints:
  - {type: revolute, a: 0.070, alpha: -90, d: 0.352, theta: 0, limits: [-180, 180]}
  - {type: revolute, a: 0.360, alpha: 0, d: 0, theta: 0, limits: [-100, 100]}
  - {type: revolute, a: 0, alpha: -90, d: 0, theta: 0, limits: [-220, 60]}
  - {type: revolute, a: 0, alpha: 90, d: 0.380, theta: 0, limits: [-200, 200]}
  - {type: revolute, a: 0, alpha: -90, d: 0, theta: 0, limits: [-120, 120]}
  - {type: revolute, a: 0, alpha: 0, d: 0.065, theta: 0, limits: [-400, 400]}
configurations:
  qz: [0, 0, 0, 0, 0, 0]
  qr: [0, -90, 90, 0, 90, -90]
  qd: [0, -90, 180, 0, 0, -90]
