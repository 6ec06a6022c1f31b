"""The energy per tick of one circuit (CUBA at 1/10 size) under the shipped hardware profiles, as a bar chart.

Every bar prices the same run, divided by its ticks. Profiles that do not model a count leave it out of their
total (docs/energy.md); the figures are estimates. The `paper` profile, which reproduces the seed paper's
arithmetic (a 1000x unit slip), is left out: it is no hardware to compare.

    python3 examples/python/energy_profiles.py  # writes energy_profiles.png here
"""

import _paths

import matplotlib.pyplot as plt

import ganglion

ticks = 500 if _paths.QUICK else 2000
net = ganglion.load(_paths.CIRCUITS / "cuba_small.yaml", seed=1)
net.run(ticks)
report = net.energy([name for name in ganglion.energy_profiles() if name != "paper"])

names = [p["profile"] for p in report["profiles"]]
joules = [p["joules_per_tick"] for p in report["profiles"]]
fig, ax = plt.subplots(figsize=(7, 4))
bars = ax.bar(names, [j * 1e6 for j in joules], color="tab:blue")
ax.bar_label(bars, labels=[f"{j * 1e6:.3g}" for j in joules])
ax.set_yscale("log")
ax.set_ylabel("energy per tick (µJ, log scale)")
counts = report["counts"]
ax.set_title(f"CUBA, {ticks} ticks: {counts['spikes']} spikes, {counts['synaptic_operations']} synaptic ops")
fig.tight_layout()
fig.savefig("energy_profiles.png", dpi=120)
for name, j in zip(names, joules):
    print(f"{name:12s} {j:.4g} J per tick")
