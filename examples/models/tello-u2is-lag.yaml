# The lag model of the authors' Tello flight (../shared/data/tello-u2is/command.txt),
# identified on that flight: c_sub = 1 over a 1 s horizon in open loop, a tube from
# every 10th sample and the restart chain (265 tubes, 24712 comparisons), sensor box
# 4 mm (the log's stale motion-capture rows are up to 3.4 mm off; 2 mm is violated).
# Produced by (tubewatch identify, docs/identification.md):
#   ./build/tubewatch identify --log ../shared/data/tello-u2is/command.txt --model-kind lag \
#       --horizon 1 --sensor-box 0.004 --stride 10 --out examples/models/tello-u2is-lag.yaml
# Use it with --sensor-box 0.004 (tests/monitoring/test_online_replay.cpp replays the
# flight through the online monitor with it, default settings: no false alarm at 1 s in either U2IS scene).
# The small tau and wide beta_v are what the data allow this model class: the drone's
# ~0.29 s command latency and its ~17 deg yaw offset are not in the model, so beta_v
# absorbs them (docs/identification.md, "The lag model").
# tubewatch uncertain model (include/tubewatch/models/model_file.hpp)
kind: lag               # v' = ([k] u - v) / [tau] + [beta_v],  w' = v
name: "tello-u2is-lag"
parameters: per-sample
k: [[0.21875, 0.21875], [0.328125, 0.421875], [0.1875, 0.1875]]   # (m/s) per command unit
tau: [[0.08822534647259467, 0.0907105674999917], [0.09443839904108726, 0.10437928315067539], [0.14290020907532944, 0.14538543010272645]]   # s
beta_v: [[-2.41890625, 2.7399999999999998], [-0.9299999999999999, 0.8537109375], [-0.2677905273437501, 0.27312500000000006]]   # m/s^2
v_max: [2, 2, 2]   # m/s
