"""The paper's table, and one tube drawn with matplotlib (issue 16).

Notebook-style: each block can be a cell. Run from the repository root after
`pip install --no-build-isolation .` (README.md, "Python"):

    python3 examples/python/paper_table.py [--log ../shared/data/tello-u2is/command.txt] [--out tube.png]
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")  # files, no display needed
import matplotlib.patches as patches  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

import tubewatch as tw  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--log", default=str(ROOT.parent / "shared" / "data" / "tello-u2is" / "command.txt"))
parser.add_argument("--out", default="tube.png")
args = parser.parse_args()

# %% The authors' flight, their model and setup (open loop, sensor box +-0.1 m).
log = tw.read_log(args.log)
results = tw.monitor(log, scene=ROOT / "examples" / "scenes" / "u2is-paper.yaml", model="paper",
                     sensor_box=0.1, horizons=(1, 3, 12, 15))

# %% The paper's table (eq. 7): c_cap, c_sub and the collision verdict per horizon.
print(f"{'horizon':>8} {'c_cap':>7} {'c_sub':>7} {'collision':>10} {'tubes':>6}")
for h in results:
    print(f"{h.horizon_s:>7g}s {h.scores['c_cap']:7.3f} {h.scores['c_sub']:7.3f} "
          f"{'yes' if h.collision else 'no':>10} {h.tubes:>6}")

# %% One 3 s tube from the top (x-y), over the measured trajectory and the obstacles.
h = next(r for r in results if r.horizon_s == 3)
a = h.tube_arrays()
k = h.tubes // 2
rows = a["tube"] == k
scene = tw.load_scene(ROOT / "examples" / "scenes" / "u2is-paper.yaml")
fig, ax = plt.subplots(figsize=(6, 6))
for o in scene.obstacles:
    ax.add_patch(patches.Rectangle(o.lo[:2], o.hi[0] - o.lo[0], o.hi[1] - o.lo[1], color="0.4", alpha=0.7))
for lo, hi in zip(a["lo"][rows], a["hi"][rows]):
    ax.add_patch(patches.Rectangle(lo[:2], hi[0] - lo[0], hi[1] - lo[1], fill=False, edgecolor="orange", lw=0.5))
ax.plot(log.position[:, 0], log.position[:, 1], "r-", lw=1, label="measured trajectory")
(lo, hi) = scene.arena
ax.set_xlim(lo[0], hi[0])
ax.set_ylim(lo[1], hi[1])
ax.set_aspect("equal")
ax.set_xlabel("x (m)")
ax.set_ylabel("y (m)")
ax.set_title(f"tube {k} of {h.tubes}, 3 s, from t = {a['start'][k]:.2f} s")
ax.legend(loc="upper right")
fig.savefig(args.out, dpi=120)
print(f"figure: {args.out}")
