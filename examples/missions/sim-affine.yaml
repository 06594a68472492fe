# The monitor's model for the mission scenarios: the paper's affine model
# w' = [alpha] u + [beta], parameters per sample, identified (identify_model,
# include/tubewatch/identification/identify.hpp: the tightest per-axis intervals with
# c_sub = 1 over 1 s, a tube from every sample, sensor box 0.002 m) on two flights of
# the flight simulator (default settings: calibrated lag, latency, yaw offset, wind;
# seeds 1 and 2, RRT* paths in the U2IS arena, 1500 iterations). On a third flight
# (seed 3) it scores c_sub = 0.99987. The wide [beta] (about +-0.5 m/s) is what the
# affine law needs to cover the simulated drone's 0.3 s latency and velocity lag:
# 1 s tubes are about +-0.6 m wide, which is why the scenarios' halls are 8 x 8 m.
# tubewatch uncertain model (include/tubewatch/models/model_file.hpp)
kind: affine            # w' = [alpha] u + [beta]
name: "sim-affine"
parameters: per-sample
alpha: [[0.11745124484902866, 0.11745124484902866], [0.07818803928926585, 0.07818803928926585], [0.13758880423994663, 0.13758880423994663]]   # (m/s) per command unit
beta: [[-0.47673713586347205, 0.6518445711658425], [-0.524980647018649, 0.3989773699176446], [-0.4275500777088115, 0.4028184060786337]]   # m/s
