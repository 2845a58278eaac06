# Four aerial robots seen from a turning observer, NC = 25: a team of our own for the worst-case
# timing of issue 8 (paths that cross, so pair rows become active; the observer's turn makes the
# relative references curve). Not from the paper.
name: four_turning
dt: 0.2            # s
duration: 60.0     # s (300 steps)

observer:
  kind: aerial
  holonomic: false
  speeds: {vx: 0.1, vz: 0.0, wz: "0.08*sin(0.1*t)"}

observed:
  - name: A
    kind: aerial
    holonomic: false
    initial: {x: 1.0, y: 2.5, z: 0.0, phi: 0.0}
    reference: {x: "4 + 1.5*sin(0.22*t)", y: "1.5*cos(0.22*t)", z: "0.5"}
    limits: {vx: [-0.25, 0.6], vz: [-0.25, 0.6], wz: [-0.7, 0.7]}
  - name: B
    kind: aerial
    holonomic: false
    initial: {x: 1.0, y: -2.5, z: 0.0, phi: 1.5}
    reference: {x: "2 + 1.5*sin(0.13*t)", y: "-1 + 1.5*cos(0.13*t)", z: "0.5"}
    limits: {vx: [-0.25, 0.6], vz: [-0.25, 0.6], wz: [-0.7, 0.7]}
  - name: C
    kind: aerial
    holonomic: false
    initial: {x: 3.0, y: 0.0, z: 0.0, phi: 3.14}
    reference: {x: "2 + 1.5*sin(0.14*t)", y: "0.5 + 1.5*cos(0.14*t)", z: "0.5"}
    limits: {vx: [-0.25, 0.6], vz: [-0.25, 0.6], wz: [-0.7, 0.7]}
  - name: D
    kind: aerial
    holonomic: false
    initial: {x: 4.5, y: -2.0, z: 0.0, phi: -1.5}
    reference: {x: "3.5 + 1.2*cos(0.18*t)", y: "-1.2 + 1.2*sin(0.18*t)", z: "0.5"}
    limits: {vx: [-0.25, 0.6], vz: [-0.25, 0.6], wz: [-0.7, 0.7]}

sensors:
  range_sigma: 0.0167
  bearing_sigma: 0.0175
  elevation_sigma: 0.0175
  odometry_sigma: {vx: 0.01, vz: 0.01, wz: 0.0873}
  observer_odometry_sigma: {vx: 0.01, vz: 0.01, wz: 0.0873}

estimator:
  kind: mhe
  horizon: 20
  heading_hypotheses: 4

controller:
  horizon: 25
  Q: [10, 10, 10, 0.1]
  R: [25, 25, 25]
  terminal_scale: 5
  collision: {robot_radius: 0.225, observer_radius: 0.3, mode: hard}

solver:
  integrator: euler
  iterations: 1
