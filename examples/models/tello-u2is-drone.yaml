# The drone model of the authors' Tello flight (../shared/data/tello-u2is/command.txt):
# a velocity lag with the command latency, the heading offset, a bounded disturbance and
# noisy measurements (docs/identification.md, "The drone model"), identified on that
# flight only, 1 s horizon, sensor box 5 mm, stride 10:
#   ./build/tubewatch identify --log ../shared/data/tello-u2is/command.txt --horizon 1 \
#       --sensor-box 0.005 --out examples/models/tello-u2is-drone.yaml
# c_sub = 1 proved on command.txt; held out on data1.txt (first second dropped), closed
# loop, 1 s: c_cap = c_sub = 1.000, mean width 0.155 m, no collision. Use it with
# --sensor-box 0.005.
kind: lag               # v' = ([k] o R(heading) u(t - latency) - v) / [tau] + [beta_v],  w' = v
name: "tello-u2is-drone"
parameters: constant
k: [[0.6180981187207849, 0.6831610785861307], [0.3252729186719862, 0.35951217326903745], [0.18250829836852792, 0.20171969819679406]]   # (m/s) per command unit
tau: [[0.5850000000000002, 0.7150000000000002], [0.5400000000000001, 0.6600000000000001], [0.27, 0.33]]   # s
beta_v: [[-0.015712623886765992, 0.015712623886765992], [-0.21266937255859375, 0.21266937255859375], [-0.08248686790466309, 0.08248686790466309]]   # m/s^2
v_max: [2, 2, 2]   # m/s
latency: [0.26999999999999996, 0.31]   # s, the command acts this long after it is sent
heading: [0.24454130240823585, 0.34454130240823583]   # rad, the drone applies R(heading) u (14.01 to 19.74 deg)
u_max: 1   # a priori |u| bound before the known commands
observation: noisy   # measurement = position + error within the sensor box; the tube encloses the position
sensor_box: 0.005   # m, the measurement half-width it was identified with (monitor's and mission's default)
