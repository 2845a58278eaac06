# Problem M (paper Sec. 4.1, Table 1, eq. 13-14): MHE against EKF for relative localisation.
# A ground observing robot, three holonomic aerial robots in a 10 x 10 x 3 m space; the sensors
# below are noise case 2, and `mrsgen compare` runs all three cases of noise_cases.
name: mhe_vs_ekf
dt: 0.1
duration: 20.0

observer:
  kind: ground
  holonomic: true
  speeds: {vx: 0.1, vy: 0.0, wz: "0.05*sin(0.1*t)"}

observed:
  - name: R1
    kind: aerial
    holonomic: true                       # speeds vx, vy, vz, wz
    initial: {x: 4.0, y: 2.0, z: 1.0, phi: 0.0}
    reference: {x: "4 + 1.5*sin(0.22*t)", y: "1.5*cos(0.22*t)", z: "1.5 + 0.5*sin(0.2*t)"}
    limits: {vx: [-0.6, 0.6], vy: [-0.6, 0.6], vz: [-0.6, 0.6], wz: [-0.7, 0.7]}
  - name: R2
    kind: aerial
    holonomic: true
    initial: {x: 2.0, y: -2.5, z: 2.0, phi: 0.0}
    reference: {x: "2 + 1.5*sin(0.13*t)", y: "-1 + 1.5*cos(0.13*t)", z: "2 + 0.5*cos(0.15*t)"}
    limits: {vx: [-0.6, 0.6], vy: [-0.6, 0.6], vz: [-0.6, 0.6], wz: [-0.7, 0.7]}
  - name: R3
    kind: aerial
    holonomic: true
    initial: {x: 6.0, y: 3.0, z: 1.5, phi: 0.0}
    reference: {x: "6 + 2*sin(0.14*t)", y: "3 + 2*cos(0.14*t)", z: "1.5"}
    limits: {vx: [-0.6, 0.6], vy: [-0.6, 0.6], vz: [-0.6, 0.6], wz: [-0.7, 0.7]}

sensors:                   # noise case 2; odometry as eq. 13
  range_sigma: 0.0167
  bearing_sigma: 0.0175
  elevation_sigma: 0.0175
  odometry_sigma: {vx: 0.01, vy: 0.01, vz: 0.01, wz: 0.0873}
  observer_odometry_sigma: {vx: 0.01, vy: 0.01, wz: 0.0873}

noise_cases:               # Table 1
  - {range_sigma: 0.0068, bearing_sigma: 0.0036, elevation_sigma: 0.0036}
  - {range_sigma: 0.0167, bearing_sigma: 0.0175, elevation_sigma: 0.0175}
  - {range_sigma: 0.1466, bearing_sigma: 0.1000, elevation_sigma: 0.1000}

estimator:
  kind: mhe
  horizon: 30
  weights: inverse_variance
  heading_hypotheses: 4

controller:
  horizon: 20
  Q: [10, 10, 10, 0.1]
  R: [25, 25, 25, 25]
  terminal_scale: 5
  collision: {robot_radius: 0.225, observer_radius: 0.3, mode: hard}

solver:
  integrator: euler
  iterations: 1
  kkt_tolerance: 1.0e-4
