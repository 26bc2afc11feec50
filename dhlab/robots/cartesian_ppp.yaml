name: Cartesian PPP gantry
convention: standard
source: "Spong et al. 2020 sec. 3.3 (Cartesian manipulator); table as in dhlab robots-reference sec. 3: p = (q3, q2, q1)"
units: {length: m, angle: deg}
joints:
  - {type: prismatic, a: 0, alpha: -90, d: 0, theta: 0, limits: [0.0, 1.0]}
  - {type: prismatic, a: 0, alpha: -90, d: 0, theta: -90, limits: [0.0, 1.0]}
  - {type: prismatic, a: 0, alpha: 0, d: 0, theta: 0, limits: [0.0, 1.0]}
configurations: {home: [0.5, 0.5, 0.5]}
