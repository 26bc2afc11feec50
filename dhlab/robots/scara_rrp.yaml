name: SCARA RRP (3 joints)
convention: standard
source: "Spong et al. 2020 Table 3.5 (SCARA) without the roll joint; Cobra 600 link lengths (Corke mdl_cobra600.m)"
units: {length: m, angle: deg}
joints:
  - {type: revolute, a: 0.325, alpha: 0, d: 0.387, theta: 0, limits: [-120, 120]}
  - {type: revolute, a: 0.275, alpha: 180, d: 0, theta: 0, limits: [-150, 150]}
  - {type: prismatic, a: 0, alpha: 0, d: 0, theta: 0, limits: [0.0, 0.21]}
configurations: {qz: [0, 0, 0]}
