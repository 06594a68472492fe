# The drone model of the authors' Tello flight (../shared/data/tello-u2is/command.txt):
# a velocity lag with the command latency, the heading offset, a bounded disturbance and
# noisy measurements (docs/identification.md, "The drone model"), identified on that
# flight only, 1 s horizon, sensor box 5 mm, stride 10, the airframe intervals around
# the fit and the fits without one block each (the default --airframe folds):
#   ./build/tubewatch identify --log ../shared/data/tello-u2is/command.txt --horizon 1 \
#       --sensor-box 0.005 --out examples/models/tello-u2is-drone.yaml
# c_sub = 1 proved on command.txt; held out on data1.txt (first second dropped), closed
# loop, 1 s: c_cap = c_sub = 1.000, mean width 0.173 m, no collision. Use it with
# --sensor-box 0.005.
kind: lag               # v' = ([k] o R(heading) u(t - latency) - v) / [tau] + [beta_v],  w' = v
name: "tello-u2is-drone"
parameters: constant
k: [[0.5953322213228898, 0.6993086802048979], [0.26131205500463517, 0.3904349259915252], [0.16942805722414253, 0.21119413244052654]]   # (m/s) per command unit
tau: [[0.5850000000000002, 0.8250000000000002], [0.405, 0.8800000000000001], [0.18000000000000002, 0.49500000000000005]]   # s
beta_v: [[-0.015270485754248662, 0.015270485754248662], [-0.07008463144302368, 0.07008463144302368], [-0.022297100220788395, 0.022297100220788395]]   # m/s^2
v_max: [2, 2, 2]   # m/s
latency: [0.24000000000000002, 0.34]   # s, the command acts this long after it is sent
heading: [0.19833341461582465, 0.37309934761228725]   # rad, the drone applies R(heading) u (11.36 to 21.38 deg)
u_max: 1   # a priori |u| bound before the known commands
observation: noisy   # measurement = position + error within the sensor box; the tube encloses the position
sensor_box: 0.005   # m, the measurement half-width it was identified with (monitor's and mission's default)
