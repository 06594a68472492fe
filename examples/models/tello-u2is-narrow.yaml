# A narrow drone model for certified planning and the certified mission
# (docs/certification.md): tello-u2is-drone.yaml (identified on command.txt) with its
# airframe at the intervals' midpoints, the latency within [0.27, 0.29] s, a
# disturbance of +-1 mm/s^2 and a 1 mm sensor box. It is not identified on any
# flight: it describes a drone that flies exactly like the midpoint airframe (the
# simulated drone of examples/missions/certified.yaml), and the real Tello does not
# (its identified tubes are 5 to 10 times wider: docs/identification.md).
kind: lag
name: "tello-u2is-narrow"
parameters: constant
k: [[0.6473204507638939, 0.6473204507638939], [0.3258734904980802, 0.3258734904980802], [0.19031109483233455, 0.19031109483233455]]   # (m/s) per command unit
tau: [[0.7050000000000002, 0.7050000000000002], [0.6425000000000001, 0.6425000000000001], [0.3375, 0.3375]]   # s
beta_v: [[-0.001, 0.001], [-0.001, 0.001], [-0.001, 0.001]]   # m/s^2
v_max: [2, 2, 2]   # m/s
latency: [0.27, 0.29]   # s
heading: [0.28571638111405595, 0.28571638111405595]   # rad
u_max: 1
observation: noisy
sensor_box: 0.001   # m
