name: UR10 (CB3)
convention: standard
source: "Universal Robots DH parameters (CB3; ros-industrial universal_robot ur_kin.cpp); check: S. Dritsas, geometric UR10 IK (SUTD, 2014)"
units: {length: m, angle: deg}
joints:
  - {type: revolute, a: 0, alpha: 90, d: 0.1273, theta: 0, limits: [-360, 360]}
  - {type: revolute, a: -0.612, alpha: 0, d: 0, theta: 0, limits: [-360, 360]}
  - {type: revolute, a: -0.5723, alpha: 0, d: 0, theta: 0, limits: [-360, 360]}
  - {type: revolute, a: 0, alpha: 90, d: 0.163941, theta: 0, limits: [-360, 360]}
  - {type: revolute, a: 0, alpha: -90, d: 0.1157, theta: 0, limits: [-360, 360]}
  - {type: revolute, a: 0, alpha: 0, d: 0.0922, theta: 0, limits: [-360, 360]}
configurations:
  qz: [0, 0, 0, 0, 0, 0]
  home: [0, -90, 0, -90, 0, 0]
