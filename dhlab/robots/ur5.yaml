name: UR5 (CB3)
convention: standard
source: "Universal Robots DH parameters (CB3, urcontrol.conf as quoted in ur5.urdf.xacro; ros-industrial universal_robot ur_kin.cpp); limits +-360 deg as in the default URDF"
units: {length: m, angle: deg}
joints:
  - {type: revolute, a: 0, alpha: 90, d: 0.089159, theta: 0, limits: [-360, 360]}
  - {type: revolute, a: -0.425, alpha: 0, d: 0, theta: 0, limits: [-360, 360]}
  - {type: revolute, a: -0.39225, alpha: 0, d: 0, theta: 0, limits: [-360, 360]}
  - {type: revolute, a: 0, alpha: 90, d: 0.10915, theta: 0, limits: [-360, 360]}
  - {type: revolute, a: 0, alpha: -90, d: 0.09465, theta: 0, limits: [-360, 360]}
  - {type: revolute, a: 0, alpha: 0, d: 0.0823, theta: 0, limits: [-360, 360]}
configurations:
  qz: [0, 0, 0, 0, 0, 0]
  home: [0, -90, 0, -90, 0, 0]
