name: Stanford arm
convention: standard
source: "Corke, robotics-toolbox-matlab models/mdl_stanford.m (Paul, Stanford AIM-177 Fig. 2.3); a3 = 0 as in the MATLAB model; tool Tz(0.263)"
units: {length: m, angle: deg}
joints:
  - {type: revolute, a: 0, alpha: -90, d: 0.412, theta: 0, limits: [-170, 170]}
  - {type: revolute, a: 0, alpha: 90, d: 0.154, theta: 0, limits: [-170, 170]}
  - {type: prismatic, a: 0, alpha: 0, d: 0, theta: -90, limits: [0.3048, 1.27]}
  - {type: revolute, a: 0, alpha: -90, d: 0, theta: 0, limits: [-170, 170]}
  - {type: revolute, a: 0, alpha: 90, d: 0, theta: 0, limits: [-90, 90]}
  - {type: revolute, a: 0, alpha: 0, d: 0, theta: 0, limits: [-170, 170]}
tool: {xyz: [0, 0, 0.263], rpy: [0, 0, 0]}
configurations: {qz: [0, 0, 0.5, 0, 0, 0]}
