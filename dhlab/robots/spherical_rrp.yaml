name: Spherical RRP arm
convention: standard
source: "Siciliano et al. 2009 Table 2.3 (spherical arm), with the Stanford arm's d1 = 0.412 and shoulder offset d2 = 0.154 (Corke mdl_stanford.m)"
units: {length: m, angle: deg}
joints:
  - {type: revolute, a: 0, alpha: -90, d: 0.412, theta: 0, limits: [-170, 170]}
  - {type: revolute, a: 0, alpha: 90, d: 0.154, theta: 0, limits: [-170, 170]}
  - {type: prismatic, a: 0, alpha: 0, d: 0, theta: 0, limits: [0.3048, 1.27]}
configurations: {home: [0, 30, 0.6]}
