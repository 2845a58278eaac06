# A mixed team (issue 11): a ground nonholonomic robot (G1: vx, wz), a ground holonomic one
# (G2: vx, vy, wz), a low-flying aerial nonholonomic one (A1: vx, vz, wz) and an aerial holonomic
# one (A2: vx, vy, vz, wz), seen by a still ground observer. Each robot's NMPC block has its own
# speeds; the team state is x, y, z, phi (a ground robot's z is 0). G1 starts facing away from
# its path; G2's figure eight crosses G1's circle, and A1 flies G1's circle the other way 0.3 m
# up (closer than 2 rc): pair rows are active where the paths meet. G2 and A2 have weights of
# their own; the others take the controller's (a mapping by name, as a mixed team needs).
name: mixed_team
dt: 0.2
duration: 40.0

observer:
  kind: ground
  holonomic: false
  speeds: {vx: 0.0, wz: 0.0}

observed:
  - name: G1
    kind: ground
    holonomic: false
    initial: {x: 4.4, y: -0.4, phi: -1.57}
    reference: {x: "3 + 1.2*cos(0.2*t)", y: "1.2*sin(0.2*t)"}
    limits: {vx: [-0.25, 0.6], wz: [-0.7, 0.7]}
  - name: G2
    kind: ground
    holonomic: true
    initial: {x: 3.0, y: 0.2, phi: 0.0}
    reference: {x: "3 + 1.5*sin(0.15*t)", y: "1.5*sin(0.3*t)"}
    limits: {vx: [-0.5, 0.5], vy: [-0.5, 0.5], wz: [-0.7, 0.7]}
    R: [20, 20, 10]                 # vx, vy, wz
  - name: A1
    kind: aerial
    holonomic: false
    initial: {x: 1.8, y: 0.0, z: 0.0, phi: -1.57}
    reference: {x: "3 - 1.2*cos(0.2*t)", y: "-1.2*sin(0.2*t)", z: "0.3"}
    limits: {vx: [-0.25, 0.6], vz: [-0.25, 0.6], wz: [-0.7, 0.7]}
  - name: A2
    kind: aerial
    holonomic: true
    initial: {x: 1.5, y: -2.5, z: 0.5, phi: 0.0}
    reference: {x: "1.5 + 0.8*cos(0.1*t)", y: "-2.5 + 0.8*sin(0.1*t)", z: "0.8"}
    limits: {vx: [-0.4, 0.4], vy: [-0.4, 0.4], vz: [-0.3, 0.3], wz: [-0.7, 0.7]}
    Q: {x: 8, y: 8, z: 12, phi: 0.1}

sensors:
  range_sigma: 0.0167       # m
  bearing_sigma: 0.0175     # rad
  elevation_sigma: 0.0175   # rad (the aerial robots)
  odometry_sigma: {vx: 0.01, vy: 0.01, vz: 0.01, wz: 0.0873}
  observer_odometry_sigma: {vx: 0.01, wz: 0.0873}

estimator:
  kind: mhe
  horizon: 20

controller:
  horizon: 20
  Q: {x: 10, y: 10, z: 10, phi: 0.1}
  R: {vx: 25, vy: 25, vz: 25, wz: 25}
  terminal_scale: 5
  collision: {robot_radius: 0.225, observer_radius: 0.3, mode: hard}

solver:
  integrator: euler
  iterations: 1
