# Five robots of four kinds seen from a ground observer that drives and turns (issue 17): a team
# of our own for "any start" and for paths that stall. H (ground, holonomic) and N (ground,
# nonholonomic) drive circles in the observer's frame whose speed in the world falls to 0.03 m/s
# once a lap (H at 27 and 58 s, N at 15 and 46 s): there the path's heading swings round.
# `mrsgen check` names those times. A1, A2 (aerial) and G3 (ground) drive ordinary circles.
# Not from the paper.
name: turning_observer
dt: 0.2
duration: 60.0
observer:
  kind: ground
  holonomic: false
  speeds: {vx: 0.1, wz: 0.1}
observed:
  - name: H
    kind: ground
    holonomic: true
    initial: {x: 1.5, y: 0.3, phi: 0.0}
    reference: {x: "1.3 + sin(0.2*t - 3.83)", y: "1 + cos(0.2*t - 3.83)"}
    limits: {vx: [-0.5, 0.5], vy: [-0.5, 0.5], wz: [-0.7, 0.7]}
  - name: N
    kind: ground
    holonomic: false
    initial: {x: -1.5, y: 1.0, phi: 0.0}
    reference: {x: "-1.3 + sin(0.2*t - 4.48)", y: "1 + cos(0.2*t - 4.48)"}
    limits: {vx: [-0.25, 0.6], wz: [-0.7, 0.7]}
  - name: A1
    kind: aerial
    holonomic: false
    initial: {x: 2.5, y: -1.0, z: 0.0, phi: 1.0}
    reference: {x: "2 + 0.8*cos(0.15*t)", y: "-1.5 + 0.8*sin(0.15*t)", z: "0.5"}
    limits: {vx: [-0.25, 0.6], vz: [-0.3, 0.3], wz: [-0.7, 0.7]}
  - name: A2
    kind: aerial
    holonomic: true
    initial: {x: -1.5, y: -2.0, z: 0.5, phi: 0.0}
    reference: {x: "-1.5 + 0.8*cos(0.12*t)", y: "-1.5 + 0.8*sin(0.12*t)", z: "1.0"}
    limits: {vx: [-0.6, 0.6], vy: [-0.6, 0.6], vz: [-0.3, 0.3], wz: [-0.7, 0.7]}
  - name: G3
    kind: ground
    holonomic: false
    initial: {x: 0.5, y: -2.0, phi: 0.0}
    reference: {x: "0.3 + 0.8*sin(0.18*t)", y: "-2.5 + 0.8*cos(0.18*t)"}
    limits: {vx: [-0.25, 0.6], wz: [-0.7, 0.7]}
sensors:
  range_sigma: 0.0167
  bearing_sigma: 0.0175
  elevation_sigma: 0.0175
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
