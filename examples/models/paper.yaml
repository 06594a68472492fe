# tubewatch uncertain model (include/tubewatch/models/model_file.hpp)
kind: affine            # w' = [alpha] u + [beta]
name: "paper"
parameters: per-sample
alpha: [[0, 1], [-0.4, 0.4], [-0.4, 0.4]]   # (m/s) per command unit
beta: [[-0.1, 0.1], [-0.1, 0.1], [0, 0.1]]   # m/s
