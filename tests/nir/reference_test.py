"""NIR graphs through ganglion-run, compared step by step with the independent numpy simulation in
nir_h5.py, at 1 and 2 threads.   reference_test.py GANGLION_RUN WORKDIR

  t1   NIR paper task T1 (paper/01_lif/lif_norse.nir, its input from lif_norse.ipynb): 4 spikes at steps
       460, 510, 710, 760 (Euler, dt = 1e-4 s, strict threshold), and the numpy trace's.
  t2   a spiking CNN of the paper's T2 shape (Conv2d, IF, SumPool2d, Flatten, Affine), synthetic weights.
  t3   a recurrent CubaLIF network of the paper's T3 (Braille) shape with snnTorch's parameter mapping,
       a hidden-layer Output, and an LI readout whose v is an Output; subtractive reset.
  *_exact t1 and t3 with --integration exact, against nir_h5.py's closed-form solution; t4 a CubaLIF
       layer whose neurons have tau_syn = tau_mem or not, and a CubaLI readout with equal taus.
  export  ganglion-nir convert of tests/data/circuits/nir_chain.yaml has exactly NIR's fields and dtypes.
  nir_to_circuit  ganglion-nir convert of t3.nir into a circuit file that ganglion-run runs.
  round_trip  t1, t2 and t3 through ganglion-nir convert IN.nir OUT.yaml and OUT.yaml BACK.nir: BACK.nir
       has the same groups, datasets (dtype, shape, bytes) and edges as IN.nir, read with h5py.
Weights and biases are multiples of 1/16 so every float32 sum is exact and the comparison can be exact.
"""
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from nir_h5 import h5py, io_node, np, shape, simulate, write_nir  # noqa: E402

run, work = sys.argv[1], sys.argv[2]
os.makedirs(work, exist_ok=True)
passed, failed = 0, 0


def check(name, ok, detail=""):
    global passed, failed
    if ok:
        passed += 1
        print(f"PASS {name}")
    else:
        failed += 1
        print(f"FAIL {name} {detail}")


def ganglion(model, dt, steps, inputs, threads, extra=()):
    out = os.path.join(work, f"{os.path.basename(model)}.t{threads}")
    args = [run, model, "--dt", repr(dt), "--ticks", str(steps), "--out", out, "--force", "--threads", str(threads), "--quiet"]
    for name, array in inputs.items():
        file = os.path.join(work, f"{os.path.basename(model)}.{name}.npy")
        np.save(file, array.astype(np.float32))
        args += ["--input", f"{name}={file}"]
    subprocess.run(list(args) + list(extra), check=True)
    return out


def load_outputs(out, names):
    if len(names) == 1:
        return {names[0]: np.load(os.path.join(out, "output.npy"))}
    return {n: np.load(os.path.join(out, f"output_{n}.npy")) for n in names}


def compare(task, model, nodes, edges, inputs, steps, dt, reset="value", integration="euler"):
    """Euler: bit for bit. Exact: the numpy closed form is arranged differently from ganglion's (and its
    exponentials come from another library), so values may differ in the last bits: within 1e-12;
    spikes (0 or 1) still have to be identical."""
    reference = simulate(nodes, edges, inputs, steps, dt, reset=reset, integration=integration)
    names = sorted(reference)
    extra = ["--reset", "subtract"] if reset == "subtract" else []
    extra += ["--integration", integration]
    tolerance = 0.0 if integration == "euler" else 1e-12
    one = load_outputs(ganglion(model, dt, steps, inputs, 1, extra), names)
    two = load_outputs(ganglion(model, dt, steps, inputs, 2, extra), names)
    for n in names:
        ref = reference[n].reshape(one[n].shape)
        first = np.argwhere(np.abs(one[n] - ref) > tolerance)
        check(f"{task}.{n}.matches_numpy_every_step", first.size == 0,
              f"first difference at {first[0] if first.size else None}")
        check(f"{task}.{n}.identical_at_1_and_2_threads", np.array_equal(one[n], two[n]))
    return one, reference


rng = np.random.default_rng(2024)
f32 = np.float32


def dyadic(*extents, low=-8, high=9, scale=16):
    return (rng.integers(low, high, extents) / scale).astype(f32)


# ---- T1 ----------------------------------------------------------------------------------------------
t1_nodes = {
    "0": {"type": "Affine", "weight": np.array([[1.0]], dtype=f32), "bias": np.array([0.0], dtype=f32)},
    "1": {"type": "LIF", "tau": np.array([0.0025], dtype=f32), "r": np.array([1.0], dtype=f32),
          "v_leak": np.array([0.0], dtype=f32), "v_threshold": np.array([0.1], dtype=f32)},
    "input": io_node("Input", 1), "output": io_node("Output", 1)}
t1_edges = [("input", "0"), ("0", "1"), ("1", "output")]
t1_model = os.path.join(work, "t1.nir")
write_nir(t1_model, t1_nodes, t1_edges, version="0.1.1")
d0 = np.zeros(100)
d0[[6, 22, 27, 31, 32, 35, 37, 40, 41] + list(range(43, 54)) + list(range(67, 79)) + [84, 85]] = 1
x = np.zeros((1000, 1))
x[::10, 0] = d0
ref_nodes = {k: {f: (v.astype(np.float64) if isinstance(v, np.ndarray) else v) for f, v in n.items()} for k, n in t1_nodes.items()}
got, _ = compare("t1", t1_model, ref_nodes, t1_edges, {"input": x}, 1000, 1e-4)
check("t1.four_spikes_at_460_510_710_760", list(np.nonzero(got["output"][:, 0])[0]) == [460, 510, 710, 760],
      str(np.nonzero(got["output"][:, 0])[0]))
got, _ = compare("t1_exact", t1_model, ref_nodes, t1_edges, {"input": x}, 1000, 1e-4, integration="exact")
check("t1_exact.four_spikes_at_460_510_710_760", list(np.nonzero(got["output"][:, 0])[0]) == [460, 510, 710, 760],
      str(np.nonzero(got["output"][:, 0])[0]))

# ---- T2-shaped CNN (Sinabs semantics: time in steps, so dt = 1 and IF integrates v += x) ----------------
ones = lambda *s: np.ones(s)  # noqa: E731
t2 = {
    "input": io_node("Input", 2, 16, 16),
    "c1": {"type": "Conv2d", "input_shape": shape(16, 16), "weight": dyadic(4, 2, 3, 3, low=-2, high=7),
           "stride": shape(2, 2), "padding": shape(1, 1), "dilation": shape(1, 1), "groups": 1,
           "bias": (np.array([1, 0, -1, 2]) / 16).astype(f32)},
    "i1": {"type": "IF", "r": ones(4, 8, 8), "v_threshold": ones(4, 8, 8), "v_reset": np.zeros((4, 8, 8))},
    "c2": {"type": "Conv2d", "input_shape": shape(8, 8), "weight": dyadic(4, 4, 3, 3, low=-3, high=7),
           "stride": shape(1, 1), "padding": shape(1, 1), "dilation": shape(1, 1), "groups": 1,
           "bias": np.zeros(4, dtype=f32)},
    "i2": {"type": "IF", "r": ones(4, 8, 8), "v_threshold": ones(4, 8, 8), "v_reset": np.zeros((4, 8, 8))},
    "p1": {"type": "SumPool2d", "kernel_size": shape(2, 2), "stride": shape(2, 2), "padding": shape(0, 0)},
    "c3": {"type": "Conv2d", "input_shape": shape(4, 4), "weight": dyadic(4, 4, 3, 3, low=-3, high=7),
           "stride": shape(1, 1), "padding": shape(1, 1), "dilation": shape(1, 1), "groups": 1,
           "bias": np.zeros(4, dtype=f32)},
    "i3": {"type": "IF", "r": ones(4, 4, 4), "v_threshold": ones(4, 4, 4), "v_reset": np.zeros((4, 4, 4))},
    "p2": {"type": "SumPool2d", "kernel_size": shape(2, 2), "stride": shape(2, 2), "padding": shape(0, 0)},
    "flat": {"type": "Flatten", "start_dim": 0, "end_dim": -1, "input_type": shape(4, 2, 2)},
    "f1": {"type": "Affine", "weight": dyadic(12, 16, low=-4, high=9), "bias": dyadic(12, low=-1, high=3)},
    "i4": {"type": "IF", "r": ones(12), "v_threshold": ones(12), "v_reset": np.zeros(12)},
    "f2": {"type": "Affine", "weight": dyadic(5, 12, low=-4, high=9), "bias": np.zeros(5, dtype=f32)},
    "i5": {"type": "IF", "r": ones(5), "v_threshold": ones(5), "v_reset": np.zeros(5)},
    "output": io_node("Output", 5),
}
chain = ["input", "c1", "i1", "c2", "i2", "p1", "c3", "i3", "p2", "flat", "f1", "i4", "f2", "i5", "output"]
t2_edges = list(zip(chain, chain[1:]))
t2_model = os.path.join(work, "t2.nir")
write_nir(t2_model, t2, t2_edges, compress=True)
frames = (rng.random((60, 2, 16, 16)) < 0.25).astype(np.float64)
t2_ref = {k: {f: (v.astype(np.float64) if isinstance(v, np.ndarray) and v.dtype == f32 else v) for f, v in n.items()}
          for k, n in t2.items()}
got, ref = compare("t2", t2_model, t2_ref, t2_edges, {"input": frames}, 60, 1.0)
check("t2.output_layer_spikes", 20 < got["output"].sum() < 250, f"{got['output'].sum()} spikes")

# ---- T3-shaped recurrent CubaLIF network (snnTorch mapping of the Braille 'subtract' graph) -------------
dt = 1e-4


def cubalif(n, beta, alpha):
    tau_mem, tau_syn = dt / (1 - beta), dt / (1 - alpha)
    return {"type": "CubaLIF", "tau_syn": np.full(n, tau_syn), "tau_mem": np.full(n, tau_mem), "r": np.full(n, tau_mem / dt),
            "v_leak": np.zeros(n), "v_threshold": np.ones(n), "w_in": np.full(n, tau_syn / dt)}


t3 = {
    "input": io_node("Input", 12),
    "fc1": {"type": "Affine", "weight": dyadic(10, 12, low=-2, high=7), "bias": dyadic(10, low=0, high=2)},
    "lif1.lif": cubalif(10, 0.85, 0.75),
    "lif1.w_rec": {"type": "Affine", "weight": dyadic(10, 10, low=-3, high=3), "bias": np.zeros(10, dtype=f32)},
    "fc2": {"type": "Linear", "weight": dyadic(4, 10, low=-2, high=8)},
    "lif2": cubalif(4, 0.7, 0.45),
    "ro": {"type": "Linear", "weight": dyadic(4, 4, low=0, high=5)},
    "readout": {"type": "LI", "tau": np.full(4, 5e-4), "r": np.ones(4), "v_leak": np.zeros(4)},
    "output": io_node("Output", 4), "hidden": io_node("Output", 10), "value": io_node("Output", 4),
}
t3_edges = [("input", "fc1"), ("fc1", "lif1.lif"), ("lif1.lif", "lif1.w_rec"), ("lif1.w_rec", "lif1.lif"),
            ("lif1.lif", "fc2"), ("fc2", "lif2"), ("lif2", "output"), ("lif1.lif", "hidden"), ("lif2", "ro"),
            ("ro", "readout"), ("readout", "value")]
t3_model = os.path.join(work, "t3.nir")
write_nir(t3_model, t3, t3_edges, version="0.2.0")
spikes = (rng.random((120, 12)) < 0.3).astype(np.float64)
t3_ref = {k: {f: (v.astype(np.float64) if isinstance(v, np.ndarray) and v.dtype == f32 else v) for f, v in n.items()}
          for k, n in t3.items()}
got, ref = compare("t3", t3_model, t3_ref, t3_edges, {"input": spikes}, 120, dt, reset="subtract")
check("t3.hidden_and_output_layers_spike", got["hidden"].sum() > 50 and got["output"].sum() > 5,
      f"{got['hidden'].sum()} hidden, {got['output'].sum()} output spikes")
check("t3.readout_v_moves", np.abs(got["value"]).max() > 0.01, f"{np.abs(got['value']).max()}")
got, _ = compare("t3_exact", t3_model, t3_ref, t3_edges, {"input": spikes}, 120, dt, reset="subtract", integration="exact")
check("t3_exact.hidden_and_output_layers_spike", got["hidden"].sum() > 50 and got["output"].sum() > 5,
      f"{got['hidden'].sum()} hidden, {got['output'].sum()} output spikes")

# ---- exact integration with tau_syn = tau_mem (the repeated root) next to distinct ones, per neuron -------
tau_syn = np.array([2e-3, 3e-3, 3e-3, 5e-3, 1e-3, 4e-3])
tau_mem = np.array([2e-3, 3e-3, 6e-3, 5e-3, 8e-3, 4e-3])
t4 = {
    "input": io_node("Input", 8),
    "fc": {"type": "Affine", "weight": dyadic(6, 8, low=-2, high=9), "bias": dyadic(6, low=0, high=3)},
    "lif": {"type": "CubaLIF", "tau_syn": tau_syn, "tau_mem": tau_mem, "r": np.full(6, 2.0), "v_leak": np.full(6, 0.125),
            "v_threshold": np.full(6, 0.5), "v_reset": np.full(6, -0.25), "w_in": np.full(6, 1.5)},
    "ro": {"type": "Linear", "weight": dyadic(3, 6, low=0, high=9)},
    "readout": {"type": "CubaLI", "tau_syn": np.full(3, 4e-3), "tau_mem": np.full(3, 4e-3), "r": np.ones(3),
                "v_leak": np.zeros(3), "w_in": np.ones(3)},
    "output": io_node("Output", 6), "value": io_node("Output", 3),
}
t4_edges = [("input", "fc"), ("fc", "lif"), ("lif", "output"), ("lif", "ro"), ("ro", "readout"), ("readout", "value")]
t4_model = os.path.join(work, "t4_equal_taus.nir")
write_nir(t4_model, t4, t4_edges)
t4_spikes = (rng.random((150, 8)) < 0.3).astype(np.float64)
t4_ref = {k: {f: (v.astype(np.float64) if isinstance(v, np.ndarray) and v.dtype == f32 else v) for f, v in n.items()}
          for k, n in t4.items()}
got, _ = compare("t4_exact", t4_model, t4_ref, t4_edges, {"input": t4_spikes}, 150, 1e-3, integration="exact")
check("t4_exact.every_neuron_spikes", (got["output"].sum(axis=0) > 0).all(), str(got["output"].sum(axis=0)))
check("t4_exact.readout_v_moves", np.abs(got["value"]).max() > 0.01, f"{np.abs(got['value']).max()}")

# ---- export: what NIR's reader (nir/serialization.py::read → hdf2dict → from_dict) would accept -----------
# Each node's datasets must be exactly its dataclass fields (NIR nir/ir/*.py); no attributes anywhere.
FIELDS = {"Input": {"shape"}, "Output": {"shape"}, "Linear": {"weight"}, "Delay": {"delay"},
          "LIF": {"tau", "r", "v_leak", "v_threshold", "v_reset"},
          "CubaLIF": {"tau_syn", "tau_mem", "r", "v_leak", "v_threshold", "v_reset", "w_in"}}
nir_app = os.path.join(os.path.dirname(run), "ganglion-nir")
chain = os.path.join(work, "nir_chain.nir")
subprocess.run([nir_app, "convert", os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "circuits",
                "nir_chain.yaml"), chain, "--dt", "1e-3"], check=True)
import h5py  # noqa: E402

with h5py.File(chain, "r") as f:
    attributes = []
    f.visititems(lambda name, obj: attributes.extend(obj.attrs.keys()))
    check("export.no_attributes", not attributes and not list(f.attrs.keys()), str(attributes))
    check("export.version_is_vlen_utf8", h5py.check_string_dtype(f["version"].dtype).encoding == "utf-8")
    nodes = f["node/nodes"]
    ok = True
    for name in nodes:
        node = nodes[name]
        kind = node["type"][()].decode()
        ok &= set(node.keys()) - {"type"} == FIELDS[kind]
        for key in node:
            if key in ("shape",):
                ok &= node[key].dtype == np.int64
            elif key != "type":
                ok &= node[key].dtype in (np.float32, np.float64)
    check("export.nodes_have_exactly_their_nir_fields", ok)
    edges = f["node/edges"][()]
    names = set(nodes.keys())
    check("export.edges_name_nodes", edges.shape[1] == 2 and all(e.decode() in names for e in edges.reshape(-1)))

# ---- NIR → circuit: the converted T3 is a circuit file ganglion-run loads (circuit_writer_test.cc shows it
# runs bit for bit as the graph), with a recorder per Output.
t3_yaml = os.path.join(work, "t3.yaml")
subprocess.run([nir_app, "convert", t3_model, t3_yaml, "--dt", repr(dt), "--reset", "subtract"], check=True)
t3_circuit = os.path.join(work, "t3_circuit")
result = subprocess.run([run, t3_yaml, "--ticks", "10", "--out", t3_circuit, "--force", "--quiet"])
check("nir_to_circuit.converted_t3_runs", result.returncode == 0, f"exit {result.returncode}")
check("nir_to_circuit.one_recorder_per_output",
      all(os.path.exists(os.path.join(t3_circuit, f)) for f in ("output_hidden.csv", "output_output.csv", "output_value_v.csv")))

# ---- NIR → circuit → NIR: the original graph comes back, dataset for dataset (h5py's view of both files).
def h5_items(file):
    """{path: (dtype, shape, bytes)} of every dataset, and the set of every group path."""
    datasets, groups = {}, set()

    def visit(name, obj):
        if isinstance(obj, h5py.Group):
            groups.add(name)
            return
        value = obj[()]
        if obj.dtype.kind == "O":  # variable-length strings: their text
            data = repr(value.tolist() if isinstance(value, np.ndarray) else value).encode()
        else:
            data = np.asarray(value).tobytes()
        datasets[name] = (str(obj.dtype), obj.shape, data)

    with h5py.File(file, "r") as f:
        f.visititems(visit)
    return datasets, groups


for task, model, task_dt, flags in (("t1", t1_model, 1e-4, []), ("t2", t2_model, 1.0, []),
                                    ("t3", t3_model, dt, ["--reset", "subtract"])):
    yaml_file = os.path.join(work, f"{task}_round_trip.yaml")
    back = os.path.join(work, f"{task}_back.nir")
    subprocess.run([nir_app, "convert", model, yaml_file, "--dt", repr(task_dt)] + flags, check=True)
    result = subprocess.run([nir_app, "convert", yaml_file, back, "--dt", repr(task_dt)], capture_output=True, text=True)
    check(f"round_trip.{task}_writes_the_recorded_graph",
          result.returncode == 0 and "the NIR graph the circuit was converted from" in result.stdout, result.stdout + result.stderr)
    if result.returncode != 0:
        continue
    original, original_groups = h5_items(model)
    again, again_groups = h5_items(back)
    check(f"round_trip.{task}_same_groups", original_groups == again_groups, f"{original_groups ^ again_groups}")
    check(f"round_trip.{task}_same_dataset_names", set(original) == set(again), f"{set(original) ^ set(again)}")
    differing = [k for k in original if k in again and original[k] != again[k]]
    check(f"round_trip.{task}_same_dtypes_shapes_and_bytes", not differing,
          "; ".join(f"{k}: {original[k][:2]} vs {again[k][:2]}" for k in differing))

print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
