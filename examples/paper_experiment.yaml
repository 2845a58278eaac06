# Problem E (paper Sec. 5, Table 4): a still ground observing robot, two ground observed robots.
# The references share a point: at t = 0 they are 0.9 m apart, closer than 2 rc = 1.0 m.
name: paper_experiment
dt: 0.1
duration: 65.0

observer:
  kind: ground
  holonomic: false
  speeds: {vx: 0.0, wz: 0.0}

observed:
  - name: R1
    kind: ground
    holonomic: false                      # speeds vx, wz
    initial: {x: 1.0, y: 1.5, phi: 0.0}
    reference: {x: "2 + 1.2*sin(0.15*t)", y: "1.2*cos(0.15*t)"}
    limits: {vx: [-0.25, 0.6], wz: [-0.7, 0.7]}
  - name: R2
    kind: ground
    holonomic: false
    initial: {x: 1.2, y: -1.2, phi: 0.0}
    reference: {x: "2 + 1.2*sin(0.2*t)", y: "-0.9 + 1.2*cos(0.2*t)"}
    limits: {vx: [-0.25, 0.6], wz: [-0.7, 0.7]}

sensors:                   # noise case 2 of Table 1; ground robots measure range and bearing only
  range_sigma: 0.0167
  bearing_sigma: 0.0175
  odometry_sigma: {vx: 0.01, wz: 0.0873}
  observer_odometry_sigma: {vx: 0.01, wz: 0.0873}

estimator:
  kind: mhe
  horizon: 30
  weights: inverse_variance

controller:
  horizon: 30
  Q: [10, 10, 0.1]             # x, y, phi
  R: [25, 25]                  # vx, wz
  terminal_scale: 5
  collision: {robot_radius: 0.5, observer_radius: 0.3, mode: hard}

solver:
  integrator: euler
  iterations: 1
  kkt_tolerance: 1.0e-4
