name: Puma 560 (modified DH, Armstrong-Khatib-Burdick)
convention: modified
source: "Corke, robotics-toolbox-matlab models/mdl_puma560akb.m (Armstrong, Khatib & Burdick 1986); rows give alpha_{i-1}, a_{i-1}, d_i, theta_i (Craig's convention)"
units: {length: m, angle: deg}
joints:
  - {type: revolute, a: 0, alpha: 0, d: 0, theta: 0, limits: [-160, 160]}
  - {type: revolute, a: 0, alpha: -90, d: 0.2435, theta: 0, limits: [-225, 45]}
  - {type: revolute, a: 0.4318, alpha: 0, d: -0.0934, theta: 0, limits: [-45, 225]}
  - {type: revolute, a: -0.0203, alpha: 90, d: 0.4331, theta: 0, limits: [-110, 170]}
  - {type: revolute, a: 0, alpha: -90, d: 0, theta: 0, limits: [-100, 100]}
  - {type: revolute, a: 0, alpha: 90, d: 0, theta: 0, limits: [-266, 266]}
configurations:
  qz: [0, 0, 0, 0, 0, 0]
  qr: [0, -90, 90, 0, 0, 0]
