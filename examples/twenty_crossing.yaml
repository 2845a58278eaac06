# Twenty aerial robots on crossing circles (mrsgen.study.sweep.generated_team(20, 20)): each
# robot's circle crosses its two neighbours' and neighbours turn opposite ways, so pair rows are
# active where the paths cross; every path keeps 1.5 m from the observer. The scale example of
# issue 11: the loop closes collision-free with the MHE and the team's NMPC.
name: twenty_crossing
dt: 0.1
duration: 30.0
observer:
  kind: aerial
  holonomic: false
  speeds:
    vx: 0.0
    vz: 0.0
    wz: 0.0
observed:
- name: R1
  kind: aerial
  holonomic: false
  initial:
    x: 11.170944
    y: 0.0
    z: 0.5
    phi: 1.570796
  reference:
    x: 10.170944 + 1.0*cos(0.000000 + 0.2*t)
    y: 0.000000 + 1.0*sin(0.000000 + 0.2*t)
    z: '0.5'
  limits:
    vx:
    - -0.25
    - 0.6
    vz:
    - -0.25
    - 0.6
    wz:
    - -0.7
    - 0.7
- name: R2
  kind: aerial
  holonomic: false
  initial:
    x: 9.032166
    y: 0.876209
    z: 0.5
    phi: 1.884956
  reference:
    x: 9.983223 + 1.0*cos(3.455752 + -0.2*t)
    y: 1.185226 + 1.0*sin(3.455752 + -0.2*t)
    z: '0.5'
  limits:
    vx:
    - -0.25
    - 0.6
    vz:
    - -0.25
    - 0.6
    wz:
    - -0.7
    - 0.7
- name: R3
  kind: aerial
  holonomic: false
  initial:
    x: 10.247451
    y: 2.842219
    z: 0.5
    phi: 2.199115
  reference:
    x: 9.438434 + 1.0*cos(0.628319 + 0.2*t)
    y: 2.254434 + 1.0*sin(0.628319 + 0.2*t)
    z: '0.5'
  limits:
    vx:
    - -0.25
    - 0.6
    vz:
    - -0.25
    - 0.6
    wz:
    - -0.7
    - 0.7
- name: R4
  kind: aerial
  holonomic: false
  initial:
    x: 8.002121
    y: 2.293945
    z: 0.5
    phi: 2.513274
  reference:
    x: 8.589906 + 1.0*cos(4.084070 + -0.2*t)
    y: 3.102962 + 1.0*sin(4.084070 + -0.2*t)
    z: '0.5'
  limits:
    vx:
    - -0.25
    - 0.6
    vz:
    - -0.25
    - 0.6
    wz:
    - -0.7
    - 0.7
- name: R5
  kind: aerial
  holonomic: false
  initial:
    x: 7.829715
    y: 4.598807
    z: 0.5
    phi: 2.827433
  reference:
    x: 7.520698 + 1.0*cos(1.256637 + 0.2*t)
    y: 3.647751 + 1.0*sin(1.256637 + 0.2*t)
    z: '0.5'
  limits:
    vx:
    - -0.25
    - 0.6
    vz:
    - -0.25
    - 0.6
    wz:
    - -0.7
    - 0.7
- name: R6
  kind: aerial
  holonomic: false
  initial:
    x: 6.335472
    y: 2.835472
    z: 0.5
    phi: 3.141593
  reference:
    x: 6.335472 + 1.0*cos(4.712389 + -0.2*t)
    y: 3.835472 + 1.0*sin(4.712389 + -0.2*t)
    z: '0.5'
  limits:
    vx:
    - -0.25
    - 0.6
    vz:
    - -0.25
    - 0.6
    wz:
    - -0.7
    - 0.7
- name: R7
  kind: aerial
  holonomic: false
  initial:
    x: 4.841229
    y: 4.598807
    z: 0.5
    phi: 3.455752
  reference:
    x: 5.150246 + 1.0*cos(1.884956 + 0.2*t)
    y: 3.647751 + 1.0*sin(1.884956 + 0.2*t)
    z: '0.5'
  limits:
    vx:
    - -0.25
    - 0.6
    vz:
    - -0.25
    - 0.6
    wz:
    - -0.7
    - 0.7
- name: R8
  kind: aerial
  holonomic: false
  initial:
    x: 4.668823
    y: 2.293945
    z: 0.5
    phi: 3.769911
  reference:
    x: 4.081038 + 1.0*cos(5.340708 + -0.2*t)
    y: 3.102962 + 1.0*sin(5.340708 + -0.2*t)
    z: '0.5'
  limits:
    vx:
    - -0.25
    - 0.6
    vz:
    - -0.25
    - 0.6
    wz:
    - -0.7
    - 0.7
- name: R9
  kind: aerial
  holonomic: false
  initial:
    x: 2.423493
    y: 2.842219
    z: 0.5
    phi: 4.08407
  reference:
    x: 3.232510 + 1.0*cos(2.513274 + 0.2*t)
    y: 2.254434 + 1.0*sin(2.513274 + 0.2*t)
    z: '0.5'
  limits:
    vx:
    - -0.25
    - 0.6
    vz:
    - -0.25
    - 0.6
    wz:
    - -0.7
    - 0.7
- name: R10
  kind: aerial
  holonomic: false
  initial:
    x: 3.638778
    y: 0.876209
    z: 0.5
    phi: 4.39823
  reference:
    x: 2.687721 + 1.0*cos(5.969026 + -0.2*t)
    y: 1.185226 + 1.0*sin(5.969026 + -0.2*t)
    z: '0.5'
  limits:
    vx:
    - -0.25
    - 0.6
    vz:
    - -0.25
    - 0.6
    wz:
    - -0.7
    - 0.7
- name: R11
  kind: aerial
  holonomic: false
  initial:
    x: 1.5
    y: 0.0
    z: 0.5
    phi: 4.712389
  reference:
    x: 2.500000 + 1.0*cos(3.141593 + 0.2*t)
    y: 0.000000 + 1.0*sin(3.141593 + 0.2*t)
    z: '0.5'
  limits:
    vx:
    - -0.25
    - 0.6
    vz:
    - -0.25
    - 0.6
    wz:
    - -0.7
    - 0.7
- name: R12
  kind: aerial
  holonomic: false
  initial:
    x: 3.638778
    y: -0.876209
    z: 0.5
    phi: 5.026548
  reference:
    x: 2.687721 + 1.0*cos(6.597345 + -0.2*t)
    y: -1.185226 + 1.0*sin(6.597345 + -0.2*t)
    z: '0.5'
  limits:
    vx:
    - -0.25
    - 0.6
    vz:
    - -0.25
    - 0.6
    wz:
    - -0.7
    - 0.7
- name: R13
  kind: aerial
  holonomic: false
  initial:
    x: 2.423493
    y: -2.842219
    z: 0.5
    phi: 5.340708
  reference:
    x: 3.232510 + 1.0*cos(3.769911 + 0.2*t)
    y: -2.254434 + 1.0*sin(3.769911 + 0.2*t)
    z: '0.5'
  limits:
    vx:
    - -0.25
    - 0.6
    vz:
    - -0.25
    - 0.6
    wz:
    - -0.7
    - 0.7
- name: R14
  kind: aerial
  holonomic: false
  initial:
    x: 4.668823
    y: -2.293945
    z: 0.5
    phi: 5.654867
  reference:
    x: 4.081038 + 1.0*cos(7.225663 + -0.2*t)
    y: -3.102962 + 1.0*sin(7.225663 + -0.2*t)
    z: '0.5'
  limits:
    vx:
    - -0.25
    - 0.6
    vz:
    - -0.25
    - 0.6
    wz:
    - -0.7
    - 0.7
- name: R15
  kind: aerial
  holonomic: false
  initial:
    x: 4.841229
    y: -4.598807
    z: 0.5
    phi: 5.969026
  reference:
    x: 5.150246 + 1.0*cos(4.398230 + 0.2*t)
    y: -3.647751 + 1.0*sin(4.398230 + 0.2*t)
    z: '0.5'
  limits:
    vx:
    - -0.25
    - 0.6
    vz:
    - -0.25
    - 0.6
    wz:
    - -0.7
    - 0.7
- name: R16
  kind: aerial
  holonomic: false
  initial:
    x: 6.335472
    y: -2.835472
    z: 0.5
    phi: 6.283185
  reference:
    x: 6.335472 + 1.0*cos(7.853982 + -0.2*t)
    y: -3.835472 + 1.0*sin(7.853982 + -0.2*t)
    z: '0.5'
  limits:
    vx:
    - -0.25
    - 0.6
    vz:
    - -0.25
    - 0.6
    wz:
    - -0.7
    - 0.7
- name: R17
  kind: aerial
  holonomic: false
  initial:
    x: 7.829715
    y: -4.598807
    z: 0.5
    phi: 6.597345
  reference:
    x: 7.520698 + 1.0*cos(5.026548 + 0.2*t)
    y: -3.647751 + 1.0*sin(5.026548 + 0.2*t)
    z: '0.5'
  limits:
    vx:
    - -0.25
    - 0.6
    vz:
    - -0.25
    - 0.6
    wz:
    - -0.7
    - 0.7
- name: R18
  kind: aerial
  holonomic: false
  initial:
    x: 8.002121
    y: -2.293945
    z: 0.5
    phi: 6.911504
  reference:
    x: 8.589906 + 1.0*cos(8.482300 + -0.2*t)
    y: -3.102962 + 1.0*sin(8.482300 + -0.2*t)
    z: '0.5'
  limits:
    vx:
    - -0.25
    - 0.6
    vz:
    - -0.25
    - 0.6
    wz:
    - -0.7
    - 0.7
- name: R19
  kind: aerial
  holonomic: false
  initial:
    x: 10.247451
    y: -2.842219
    z: 0.5
    phi: 7.225663
  reference:
    x: 9.438434 + 1.0*cos(5.654867 + 0.2*t)
    y: -2.254434 + 1.0*sin(5.654867 + 0.2*t)
    z: '0.5'
  limits:
    vx:
    - -0.25
    - 0.6
    vz:
    - -0.25
    - 0.6
    wz:
    - -0.7
    - 0.7
- name: R20
  kind: aerial
  holonomic: false
  initial:
    x: 9.032166
    y: -0.876209
    z: 0.5
    phi: 7.539822
  reference:
    x: 9.983223 + 1.0*cos(9.110619 + -0.2*t)
    y: -1.185226 + 1.0*sin(9.110619 + -0.2*t)
    z: '0.5'
  limits:
    vx:
    - -0.25
    - 0.6
    vz:
    - -0.25
    - 0.6
    wz:
    - -0.7
    - 0.7
sensors:
  range_sigma: 0.0167
  bearing_sigma: 0.0175
  elevation_sigma: 0.0175
  odometry_sigma:
    vx: 0.01
    vz: 0.01
    wz: 0.0873
  observer_odometry_sigma:
    vx: 0.01
    vz: 0.01
    wz: 0.0873
estimator:
  kind: mhe
  horizon: 10
  heading_hypotheses: 4
controller:
  horizon: 20
  Q:
  - 10
  - 10
  - 10
  - 0.1
  R:
  - 25
  - 25
  - 25
  terminal_scale: 5
  collision:
    robot_radius: 0.2
    observer_radius: 0.3
    mode: hard
solver:
  integrator: euler
  iterations: 1
