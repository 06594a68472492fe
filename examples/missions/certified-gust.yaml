# Scenario "certified-gust": certified.yaml with a gust the model does not allow
# (0.6 m/s towards -y for 0.6 s from t = 2 s). The monitor sees the measurements
# leave the model's tube (model failure), re-centres with only the a priori
# velocity bound, and alarms; the certified replan from that wide state finds no
# certified plan, so the drone holds and lands, without contact: certified mode
# never flies on without a certificate.
#
# Otherwise as certified.yaml (its header says what the model and the drone are).
description: "certified mode, a gust outside the model: no certified replan, hold and land"
scene: ../scenes/u2is.yaml
model: ../models/tello-u2is-narrow.yaml
certify: true
seed: 1
gusts: [{t0: 2.0, t1: 2.6, velocity: [0, -0.6, 0]}]
controller: {spacing: 0}
tree: {first_solution: true, iterations: 30}
drone:
  gain: [0.6473204507638939, 0.3258734904980802, 0.19031109483233455]
  tau: [0.7050000000000002, 0.6425000000000001, 0.3375]
  order: [1, 1, 1]
  latency: 0.28
  yaw: 0.28571638111405595
  drag: 0
wind: {steady_max: 0, gust_max: 0}
mocap: {noise: 0.001, drop_probability: 0}
expect: {reached_goal: false, collisions: 0, min_alarms: 1, min_replans: 1, no_safe_plan: true}
