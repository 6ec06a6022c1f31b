"""A NIR graph through ganglion-run in one process and under mpirun: the printed results and every file of the
run folder are the same, byte for byte, and the outputs match tests/nir/nir_h5.py's numpy simulation.

  nir_matches_one_process.py MPIRUN RANKS THREADS GANGLION_RUN WORKDIR

The graph is a recurrent CubaLIF layer of 1500 neurons and an LI readout of 700 whose v is an Output, beside
the hidden layer's spikes: 2212 neurons, more than two cores of 1024 compartments (the importer's default core
limits), so at 2 and 3 ranks every rank simulates cores of its own, and the readout spans two cores.
Weights are multiples of 1/16, so every float32 sum is exact and the comparison with numpy can be exact.
"""
import filecmp
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "nir"))
from nir_h5 import io_node, np, simulate, write_nir  # noqa: E402

mpirun, ranks, threads, run, work = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4], sys.argv[5]
os.makedirs(work, exist_ok=True)
rng = np.random.default_rng(16)
f32 = np.float32
dt, steps, inputs, hidden, readout = 1e-4, 80, 12, 1500, 700


def dyadic(*extents, low, high):
    return (rng.integers(low, high, extents) / 16).astype(f32)


def cubalif(n, beta, alpha):
    tau_mem, tau_syn = dt / (1 - beta), dt / (1 - alpha)
    return {"type": "CubaLIF", "tau_syn": np.full(n, tau_syn), "tau_mem": np.full(n, tau_mem),
            "r": np.full(n, tau_mem / dt), "v_leak": np.zeros(n), "v_threshold": np.ones(n), "w_in": np.full(n, tau_syn / dt)}


nodes = {
    "input": io_node("Input", inputs),
    "fc": {"type": "Affine", "weight": dyadic(hidden, inputs, low=-6, high=5), "bias": np.zeros(hidden, dtype=f32)},
    "lif": cubalif(hidden, 0.85, 0.75),
    "rec": {"type": "Linear", "weight": dyadic(hidden, hidden, low=-1, high=2) * (rng.random((hidden, hidden)) < 0.01)},
    "ro": {"type": "Linear", "weight": dyadic(readout, hidden, low=0, high=3) * (rng.random((readout, hidden)) < 0.05)},
    "readout": {"type": "LI", "tau": np.full(readout, 5e-4), "r": np.ones(readout), "v_leak": np.zeros(readout)},
    "spikes": io_node("Output", hidden), "value": io_node("Output", readout),
}
edges = [("input", "fc"), ("fc", "lif"), ("lif", "rec"), ("rec", "lif"), ("lif", "spikes"), ("lif", "ro"),
         ("ro", "readout"), ("readout", "value")]
model = os.path.join(work, "wide.nir")
write_nir(model, nodes, edges, compress=True)
x = (rng.random((steps, inputs)) < 0.3).astype(np.float64)
np.save(os.path.join(work, "input.npy"), x.astype(f32))


def ganglion(out, launcher):
    args = launcher + [run, model, "--dt", repr(dt), "--ticks", str(steps), "--threads", threads, "--reset", "subtract",
                       "--input", os.path.join(work, "input.npy"), "--out", os.path.join(work, out), "--force"]
    return subprocess.run(args, check=True, capture_output=True, text=True).stdout


one = ganglion("one", [])
many = ganglion("ranks", [mpirun, "-np", ranks, "--oversubscribe", "--allow-run-as-root"])
failures = []
if one != many:
    failures.append(f"printed results differ:\n{one}\n---\n{many}")
files = sorted(os.listdir(os.path.join(work, "one")))
if files != sorted(os.listdir(os.path.join(work, "ranks"))):
    failures.append(f"other files: {files} and {sorted(os.listdir(os.path.join(work, 'ranks')))}")
for f in files:
    if not filecmp.cmp(os.path.join(work, "one", f), os.path.join(work, "ranks", f), shallow=False):
        failures.append(f"{f} differs")
reference = simulate({k: {f: (v.astype(np.float64) if isinstance(v, np.ndarray) and v.dtype == f32 else v)
                          for f, v in n.items()} for k, n in nodes.items()}, edges, {"input": x}, steps, dt, reset="subtract")
for name in ("spikes", "value"):
    got = np.load(os.path.join(work, "ranks", f"output_{name}.npy"))
    if not np.array_equal(got, reference[name].reshape(got.shape)):
        failures.append(f"output_{name}.npy differs from numpy at {np.argwhere(got != reference[name].reshape(got.shape))[0]}")
spikes = np.load(os.path.join(work, "ranks", "output_spikes.npy")).sum()
value = np.abs(np.load(os.path.join(work, "ranks", "output_value.npy"))).max()
if spikes < 100 or value < 0.01:
    failures.append(f"the graph hardly moves: {spikes} hidden spikes, readout |v| at most {value}")
if failures:
    print("\n".join(failures))
    sys.exit(1)
print(f"identical: printed results and {len(files)} file(s) at {ranks} ranks x {threads} thread(s); "
      f"{int(spikes)} hidden spikes, the outputs as numpy's")
