name: Adept Cobra 600 (SCARA)
convention: standard
source: "Corke, robotics-toolbox-matlab models/mdl_cobra600.m = robotics-toolbox-python Cobra600.py; limits are the model's (J4 none given: ±180 deg)"
units: {length: m, angle: deg}
joints:
  - {type: revolute, a: 0.325, alpha: 0, d: 0.387, theta: 0, limits: [-50, 50]}
  - {type: revolute, a: 0.275, alpha: 180, d: 0, theta: 0, limits: [-88, 88]}
  - {type: prismatic, a: 0, alpha: 0, d: 0, theta: 0, limits: [0.0, 0.21]}
  - {type: revolute, a: 0, alpha: 0, d: 0, theta: 0, limits: [-180, 180]}
configurations: {qz: [0, 0, 0, 0], qn: [17.188733853924695, -28.64788975654116, 0.1, 11.459155902616464]}
