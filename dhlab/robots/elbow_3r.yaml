name: Anthropomorphic elbow 3R
convention: standard
source: "Siciliano et al. 2009 Table 2.4 (anthropomorphic arm); a2 = 0.5 m, a3 = 0.4 m and d1 = 0.3 m chosen for the course"
units: {length: m, angle: deg}
joints:
  - {type: revolute, a: 0, alpha: 90, d: 0.3, theta: 0, limits: [-180, 180]}
  - {type: revolute, a: 0.5, alpha: 0, d: 0, theta: 0, limits: [-180, 180]}
  - {type: revolute, a: 0.4, alpha: 0, d: 0, theta: 0, limits: [-180, 180]}
configurations: {qz: [0, 0, 0], qn: [20, 40, -60]}
