# Problem S, case 1 (paper Sec. 4.2, Table 2): one observing robot, three aerial observed robots,
# relative localisation (MHE) and centralised collision-avoiding NMPC.
name: paper_sim
dt: 0.2            # s
duration: 75.0     # s (375 steps)

observer:          # the observing robot: the frame of every relative state
  kind: aerial
  holonomic: false
  speeds: {vx: 0.1, vz: 0.0, wz: 0.0}     # numbers or expressions of t (m/s, rad/s)

observed:
  - name: R1
    kind: aerial
    holonomic: false                      # speeds vx, vz, wz (no lateral vy)
    initial: {x: 1.0, y: 2.5, z: 0.0, phi: 0.0}
    reference: {x: "4 + 1.5*sin(0.22*t)", y: "1.5*cos(0.22*t)", z: "0.5"}
    limits: {vx: [-0.25, 0.6], vz: [-0.25, 0.6], wz: [-0.7, 0.7]}
  - name: R2
    kind: aerial
    holonomic: false
    initial: {x: 1.0, y: -2.5, z: 0.0, phi: 0.0}
    reference: {x: "2 + 1.5*sin(0.13*t)", y: "-1 + 1.5*cos(0.13*t)", z: "0.5"}
    limits: {vx: [-0.25, 0.6], vz: [-0.25, 0.6], wz: [-0.7, 0.7]}
  - name: R3
    kind: aerial
    holonomic: false
    initial: {x: 3.0, y: 0.0, z: 0.0, phi: 3.14}
    reference: {x: "2 + 1.5*sin(0.14*t)", y: "0.5 + 1.5*cos(0.14*t)", z: "0.5"}
    limits: {vx: [-0.25, 0.6], vz: [-0.25, 0.6], wz: [-0.7, 0.7]}

sensors:           # standard deviations; noise case 2 of Table 1
  range_sigma: 0.0167       # m
  bearing_sigma: 0.0175     # rad
  elevation_sigma: 0.0175   # rad
  odometry_sigma: {vx: 0.01, vz: 0.01, wz: 0.0873}
  observer_odometry_sigma: {vx: 0.01, vz: 0.01, wz: 0.0873}

estimator:
  kind: mhe
  horizon: 20                  # NE
  weights: inverse_variance    # or inverse_sigma (the paper's literal choice), or explicit
  heading_hypotheses: 4        # headings solved side by side while the window fills

controller:
  horizon: 20                  # NC
  Q: [10, 10, 10, 0.1]         # x, y, z, phi
  R: [25, 25, 25]              # vx, vz, wz
  terminal_scale: 5            # P = 5 Q
  collision: {robot_radius: 0.225, observer_radius: 0.3, mode: hard}

solver:
  integrator: euler
  iterations: 1                # 1 = real-time iteration; the paper's iterated mode uses 10
  kkt_tolerance: 1.0e-4
