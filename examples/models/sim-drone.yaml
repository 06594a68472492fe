# The drone model of the flight simulator's default drone (docs/simulator.md: the
# calibrated lag, latency, yaw offset, wind, gusts and mocap noise), identified on two
# simulated flights and checked on a third (seeds 101, 102 and 103, each an RRT* path in
# the built-in U2IS arena):
#   for s in 101 102 103; do tubewatch fly --seed $s --out sim$s.csv; done
#   tubewatch identify --log sim101.csv sim102.csv --horizon 1 --airframe fit --out sim-drone.yaml \
#       --validate sim103.csv
# c_sub = 1 proved on the training flights (31879 comparisons); on sim103 (held out):
# c_cap = c_sub = 1.000 over 17993 comparisons, mean width 0.103 m. It is the built-in
# preset `sim-drone` (uncertain_model.hpp), the default model of `tubewatch mission`
# (which then monitors with its sensor box, 5 mm: the simulated mocap repeats a frame
# now and then, and with 2 mm the cross-validated [d] comes out at +-17 m/s^2).
# Against the simulator's truth (k 0.65/0.34/0.19, tau 0.65/0.60/0.30 s, latency 0.29 s,
# yaw 0.2945 rad): k_x, k_z, tau_x, tau_y and the latency contain it; the heading
# ([0.026, 0.211] rad) and k_y ([0.177, 0.300]) trade off against each other (a path
# mostly along x leaks into y as k_x sin(psi)), and tau_z comes out shorter.
kind: lag               # v' = ([k] o R(heading) u(t - latency) - v) / [tau] + [beta_v],  w' = v
name: "sim-drone"
parameters: constant
k: [[0.5845187613307248, 0.670145663835782], [0.17702278941398447, 0.2995826476995931], [0.06257009623729642, 0.19886522903205306]]   # (m/s) per command unit
tau: [[0.5400000000000001, 0.6600000000000001], [0.5400000000000001, 0.7700000000000001], [0.13500000000000004, 0.22000000000000003]]   # s
beta_v: [[-0.016234018334286688, 0.016234018334286688], [-0.015712623886765992, 0.015712623886765992], [-0.034607820127270025, 0.034607820127270025]]   # m/s^2
v_max: [2, 2, 2]   # m/s
latency: [0.29, 0.33]   # s, the command acts this long after it is sent
heading: [0.026273409522334146, 0.2107959355432078]   # rad, the drone applies R(heading) u (1.51 to 12.08 deg)
u_max: 1   # a priori |u| bound before the known commands
observation: noisy   # measurement = position + error within the sensor box; the tube encloses the position
sensor_box: 0.005   # m, the measurement half-width it was identified with (monitor's and mission's default)
