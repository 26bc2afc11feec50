name: Cylindrical RPP
convention: standard
source: "Spong et al. 2020 Table 3.2 (three-link cylindrical robot), d1 = 0.4 m chosen for the course; FK p = (-q3 sin q1, q3 cos q1, d1 + q2)"
units: {length: m, angle: deg}
joints:
  - {type: revolute, a: 0, alpha: 0, d: 0.4, theta: 0, limits: [-180, 180]}
  - {type: prismatic, a: 0, alpha: -90, d: 0, theta: 0, limits: [0.0, 0.8]}
  - {type: prismatic, a: 0, alpha: 0, d: 0, theta: 0, limits: [0.2, 0.8]}
configurations: {home: [0, 0.3, 0.5]}
