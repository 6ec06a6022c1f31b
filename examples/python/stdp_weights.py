"""Pair STDP from Poisson inputs onto paper-LIF neurons (examples/circuits/poisson_stdp.yaml): the weights of
the plastic projection, from the circuit's weight recorder (a snapshot every 50 ticks), drawn over time.

    python3 examples/python/stdp_weights.py     # writes stdp_weights.png here
"""

import _paths

import matplotlib.pyplot as plt

import ganglion

ticks = 500 if _paths.QUICK else 3000
net = ganglion.load(_paths.CIRCUITS / "poisson_stdp.yaml")  # its weight recorder snapshots every 50 ticks
net.run(ticks)
times, weights = net.weight_snapshots("poisson->out")  # ticks, and (snapshots, synapses)

fig, (ax_lines, ax_hist) = plt.subplots(1, 2, figsize=(10, 4))
ax_lines.plot(times, weights, linewidth=0.5, alpha=0.6)
ax_lines.plot(times, weights.mean(axis=1), color="black", linewidth=2, label="mean")
ax_lines.set_xlabel("tick")
ax_lines.set_ylabel("weight")
ax_lines.legend()
ax_hist.hist([weights[0], weights[-1]], bins=20, label=["start", f"tick {times[-1]}"])
ax_hist.set_xlabel("weight")
ax_hist.set_ylabel("synapses")
ax_hist.legend()
fig.suptitle(f"pair STDP, {weights.shape[1]} synapses")
fig.tight_layout()
fig.savefig("stdp_weights.png", dpi=120)
print(f"stdp_weights.png: mean weight {weights[0].mean():.3f} -> {weights[-1].mean():.3f}")
