# Scenario "certified": the certified mission (mission --certify, docs/certification.md)
# in the U2IS arena. The monitor's and the certificates' model is
# tello-u2is-narrow.yaml (the midpoint airframe, +-1 mm/s^2, 1 mm), and the
# simulated drone is inside it: the same gains, lags and heading, a latency of
# 0.28 s, no wind, the mocap's noise within the sensor box and no dropped frame.
# Every plan is certified before it is flown; the drone reaches the goal with no
# alarm (the certificate already proved what the monitor checks).
description: certified planning and flight, the drone inside the model's class
scene: ../scenes/u2is.yaml
model: ../models/tello-u2is-narrow.yaml
certify: true
seed: 1
controller: {spacing: 0}
tree: {first_solution: true}
drone:
  gain: [0.6473204507638939, 0.3258734904980802, 0.19031109483233455]
  tau: [0.7050000000000002, 0.6425000000000001, 0.3375]
  order: [1, 1, 1]
  latency: 0.28
  yaw: 0.28571638111405595
  drag: 0
wind: {steady_max: 0, gust_max: 0}
mocap: {noise: 0.001, drop_probability: 0}
expect: {reached_goal: true, collisions: 0, alarms: 0, no_safe_plan: false}
