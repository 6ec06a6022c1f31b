"""Writes the NIR files and .npy arrays the C++ tests read: make_test_files.py OUTDIR."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from nir_h5 import STRING, h5py, io_node, np, shape, write_nir  # noqa: E402

out = sys.argv[1]
os.makedirs(out, exist_ok=True)


def path(name):
    return os.path.join(out, name)


f32 = np.float32

# T1: NIR paper/01_lif/lif_norse.nir as it is on disk (version "0.1.1", float32, no v_reset, uncompressed).
T1_NODES = {
    "0": {"type": "Affine", "weight": np.array([[1.0]], dtype=f32), "bias": np.array([0.0], dtype=f32)},
    "1": {"type": "LIF", "tau": np.array([0.0025], dtype=f32), "r": np.array([1.0], dtype=f32),
          "v_leak": np.array([0.0], dtype=f32), "v_threshold": np.array([0.1], dtype=f32)},
    "input": io_node("Input", 1),
    "output": io_node("Output", 1),
}
T1_EDGES = [("input", "0"), ("0", "1"), ("1", "output")]
write_nir(path("t1_lif.nir"), T1_NODES, T1_EDGES, version="0.1.1")
# The input of lif_norse.ipynb: 100 values, each followed by 9 zeros.
d0 = np.zeros(100)
d0[[6, 22, 27, 31, 32, 35, 37, 40, 41] + list(range(43, 54)) + list(range(67, 79)) + [84, 85]] = 1
x = np.zeros((1000, 1), dtype=np.float32)
x[::10, 0] = d0
np.save(path("t1_input.npy"), x)

# Convolution footprint: Input[1,4,4] -> Conv2d(2,1,3,3; p=1) -> IF -> SumPool2d(2,2) -> Flatten -> Affine(3x8) -> IF.
rng = np.random.default_rng(7)
conv = {
    "input": io_node("Input", 1, 4, 4),
    "conv": {"type": "Conv2d", "input_shape": shape(4, 4), "weight": (rng.integers(-8, 9, (2, 1, 3, 3)) / 16).astype(f32),
             "stride": shape(1, 1), "padding": shape(1, 1), "dilation": shape(1, 1), "groups": 1,
             "bias": np.zeros(2, dtype=f32)},
    "if1": {"type": "IF", "r": np.ones((2, 4, 4)), "v_threshold": np.ones((2, 4, 4)), "v_reset": np.zeros((2, 4, 4))},
    "pool": {"type": "SumPool2d", "kernel_size": shape(2, 2), "stride": shape(2, 2), "padding": shape(0, 0)},
    "flat": {"type": "Flatten", "start_dim": 0, "end_dim": -1, "input_type": shape(2, 2, 2)},
    "fc": {"type": "Affine", "weight": (rng.integers(-8, 9, (3, 8)) / 16).astype(f32), "bias": np.zeros(3, dtype=f32)},
    "if2": {"type": "IF", "r": np.ones(3), "v_threshold": np.ones(3)},
    "output": io_node("Output", 3),
}
conv_edges = [("input", "conv"), ("conv", "if1"), ("if1", "pool"), ("pool", "flat"), ("flat", "fc"), ("fc", "if2"),
              ("if2", "output")]
write_nir(path("conv_counts.nir"), conv, conv_edges, compress=True)

# snnTorch's RLeaky export: a nested graph {input, lif, w_rec, output} with the recurrence inside.
nested = {
    "input": io_node("Input", 2),
    "fc": {"type": "Linear", "weight": np.array([[1.0, 0.0], [0.0, 1.0]])},
    "rnn": {"type": "NIRGraph",
            "nodes": {"input": io_node("Input", 2),
                      "lif": {"type": "LIF", "tau": np.full(2, 2e-4), "r": np.full(2, 2.0), "v_leak": np.zeros(2),
                              "v_threshold": np.full(2, 0.5), "v_reset": np.zeros(2)},
                      "w_rec": {"type": "Linear", "weight": np.array([[0.0, 0.25], [0.25, 0.0]])},
                      "output": io_node("Output", 2)},
            "edges": [("input", "lif"), ("lif", "w_rec"), ("w_rec", "lif"), ("lif", "output")]},
    "output": io_node("Output", 2),
}
write_nir(path("nested_rleaky.nir"), nested, [("input", "fc"), ("fc", "rnn"), ("rnn", "output")])

# A NIR 0.2 file: version "0.2.0", a CubaLIF without w_in or v_reset, Conv2d without input_shape.
old = {
    "input": io_node("Input", 1, 3, 3),
    "conv": {"type": "Conv2d", "weight": np.ones((1, 1, 3, 3), dtype=f32), "stride": shape(1, 1), "padding": shape(0, 0),
             "dilation": shape(1, 1), "groups": 1, "bias": np.zeros(1, dtype=f32)},
    "lif": {"type": "CubaLIF", "tau_syn": np.full((1, 1, 1), 2e-4), "tau_mem": np.full((1, 1, 1), 4e-4),
            "r": np.full((1, 1, 1), 4.0), "v_leak": np.zeros((1, 1, 1)), "v_threshold": np.ones((1, 1, 1))},
    "output": io_node("Output", 1, 1, 1),
}
write_nir(path("v020_conv_cubalif.nir"), old, [("input", "conv"), ("conv", "lif"), ("lif", "output")], version="0.2.0")


def t1_variant(name, change, edges=None):
    nodes = {k: dict(v) for k, v in T1_NODES.items()}
    change(nodes)
    write_nir(path(name), nodes, edges or T1_EDGES)


t1_variant("unknown_type.nir", lambda n: n["1"].update(type="Izhikevich"))
t1_variant("missing_node.nir", lambda n: None, T1_EDGES[:2] + [("1", "readout")])
t1_variant("shape_mismatch.nir", lambda n: n["0"].update(weight=np.ones((1, 3), dtype=f32)))
t1_variant("extra_dataset.nir", lambda n: n["0"].update(input_type=shape(1)))
t1_variant("wrong_dtype.nir", lambda n: n["1"].update(tau="0.0025"))
t1_variant("float_shape.nir", lambda n: n["input"].update(shape=np.array([1.0])))
t1_variant("missing_field.nir", lambda n: n["1"].pop("tau"))
t1_variant("hostile_shape.nir", lambda n: (n["input"].update(shape=shape(1 << 40)), n["output"].update(shape=shape(1 << 40))))
t1_variant("negative_tau.nir", lambda n: n["1"].update(tau=np.array([-1.0], dtype=f32)))


def huge_dataset(f):
    del f["node/nodes/1/tau"]
    f["node/nodes/1"].create_dataset("tau", shape=(1 << 31,), dtype=np.float64, chunks=(1 << 16,))


write_nir(path("hostile_dataset.nir"), T1_NODES, T1_EDGES, extra=huge_dataset)


def soft_link(f):
    del f["node/nodes/1/r"]
    f["node/nodes/1/r"] = h5py.SoftLink("/node/nodes/1/tau")


write_nir(path("soft_link.nir"), T1_NODES, T1_EDGES, extra=soft_link)
with open(path("t1_lif.nir"), "rb") as src:
    data = src.read()
with open(path("truncated.nir"), "wb") as dst:
    dst.write(data[: len(data) // 2])
with open(path("not_hdf5.nir"), "w") as dst:
    dst.write("format: ganglion-circuit/1\n")
with h5py.File(path("layout_v00.nir"), "w") as f:
    f.create_group("nodes")
    f.create_dataset("edges", data=np.array([], dtype=np.float64))

# A non-spiking LI whose v would feed an Affine, and a recurrence across two neuron layers.
li_feeds = {"input": io_node("Input", 1), "li": {"type": "LI", "tau": np.ones(1), "r": np.ones(1), "v_leak": np.zeros(1)},
            "fc": {"type": "Linear", "weight": np.ones((1, 1))},
            "lif": {"type": "LIF", "tau": np.ones(1), "r": np.ones(1), "v_leak": np.zeros(1), "v_threshold": np.ones(1)},
            "output": io_node("Output", 1)}
write_nir(path("li_into_linear.nir"), li_feeds, [("input", "li"), ("li", "fc"), ("fc", "lif"), ("lif", "output")])
lif = {"type": "LIF", "tau": np.ones(1), "r": np.ones(1), "v_leak": np.zeros(1), "v_threshold": np.ones(1)}
two_layer_loop = {"input": io_node("Input", 1), "a": dict(lif), "b": dict(lif), "output": io_node("Output", 1)}
write_nir(path("two_layer_loop.nir"), two_layer_loop, [("input", "a"), ("a", "b"), ("b", "a"), ("b", "output")])

# .npy files for the reader.
np.save(path("f32.npy"), np.arange(6, dtype=np.float32).reshape(2, 3) / 4)
np.save(path("f64.npy"), np.arange(4, dtype=np.float64) / 8)
np.save(path("fortran.npy"), np.asfortranarray(np.ones((2, 3))))
np.save(path("big_endian.npy"), np.ones(3, dtype=">f8"))
np.save(path("int64.npy"), np.ones(3, dtype=np.int64))
with open(path("f64.npy"), "rb") as src:
    data = src.read()
with open(path("truncated.npy"), "wb") as dst:
    dst.write(data[:-3])
header = b"{'descr': '<f8', 'fortran_order': False, 'shape': (4294967296, 4294967296), }"
header += b" " * (118 - len(header)) + b"\n"
with open(path("hostile.npy"), "wb") as dst:
    dst.write(b"\x93NUMPY\x01\x00" + len(header).to_bytes(2, "little") + header)

# Shapes within the per-extent bound whose product exceeds the neuron limit (2^24).
t1_variant("too_many_neurons.nir", lambda n: (n["input"].update(shape=shape(1 << 13, 1 << 13)),
                                              n["output"].update(shape=shape(1 << 13, 1 << 13))))

# NIR tests/test_ir.py's Conv1d: input 100, weight (2, 1, 3), stride 2, padding 1 → output (2, 50).
conv1d = {"input": io_node("Input", 1, 100),
          "conv": {"type": "Conv1d", "input_shape": 100, "weight": np.ones((2, 1, 3), dtype=f32), "stride": 2, "padding": 1,
                   "dilation": 1, "groups": 1, "bias": np.zeros(2, dtype=f32)},
          "if": {"type": "IF", "r": np.ones((2, 50)), "v_threshold": np.ones((2, 50))},
          "output": io_node("Output", 2, 50)}
write_nir(path("conv1d.nir"), conv1d, [("input", "conv"), ("conv", "if"), ("if", "output")])

# AvgPool2d into an LI readout: its v is the Output.
avg = {"input": io_node("Input", 1, 2, 2),
       "pool": {"type": "AvgPool2d", "kernel_size": shape(2, 2), "stride": shape(2, 2), "padding": shape(0, 0)},
       "li": {"type": "LI", "tau": np.full((1, 1, 1), 2e-4), "r": np.ones((1, 1, 1)), "v_leak": np.zeros((1, 1, 1))},
       "output": io_node("Output", 1, 1, 1)}
write_nir(path("avgpool_li.nir"), avg, [("input", "pool"), ("pool", "li"), ("li", "output")])

# A controller to include in circuit files (tests/nir/circuit_graph_test.cc): Input[4] → Affine (with bias)
# → LIF[6] → Linear → CubaLIF[3], a Linear skip from the Input to the CubaLIF (a synaptic delay of 2
# ticks in the pipeline), and Outputs of both spiking layers and of an LI readout's v.
rng = np.random.default_rng(14)
controller = {
    "input": io_node("Input", 4),
    "fc1": {"type": "Affine", "weight": (rng.integers(2, 13, (6, 4)) / 16).astype(f32),
            "bias": (np.array([1, 0, 2, 0, 1, 3]) / 16).astype(f32)},
    "lif1": {"type": "LIF", "tau": np.full(6, 5e-3), "r": np.full(6, 5.0), "v_leak": np.zeros(6),
             "v_threshold": np.ones(6), "v_reset": np.zeros(6)},
    "fc2": {"type": "Linear", "weight": (rng.integers(0, 12, (3, 6)) / 16).astype(f32)},
    "lif2": {"type": "CubaLIF", "tau_syn": np.full(3, 2e-3), "tau_mem": np.full(3, 4e-3), "r": np.full(3, 4.0),
             "v_leak": np.zeros(3), "v_threshold": np.ones(3), "v_reset": np.zeros(3), "w_in": np.full(3, 2.0)},
    "skip": {"type": "Linear", "weight": (rng.integers(0, 5, (3, 4)) / 16).astype(f32)},
    "ro": {"type": "Linear", "weight": np.ones((2, 3), dtype=f32)},
    "readout": {"type": "LI", "tau": np.full(2, 2e-3), "r": np.ones(2), "v_leak": np.zeros(2)},
    "output": io_node("Output", 3), "hidden": io_node("Output", 6), "value": io_node("Output", 2),
}
write_nir(path("controller.nir"), controller,
          [("input", "fc1"), ("fc1", "lif1"), ("lif1", "fc2"), ("fc2", "lif2"), ("input", "skip"), ("skip", "lif2"),
           ("lif2", "output"), ("lif1", "hidden"),
           ("lif2", "ro"), ("ro", "readout"), ("readout", "value")])

# What a circuit file cannot say (tests/nir/circuit_writer_test.cc): time constants that differ between a
# node's neurons, and an Output that is a weighted sum of a layer's spikes.
per_neuron = {"input": io_node("Input", 2), "lif": {"type": "LIF", "tau": np.array([1e-3, 2e-3]), "r": np.ones(2),
                                                     "v_leak": np.zeros(2), "v_threshold": np.ones(2)},
              "output": io_node("Output", 2)}
write_nir(path("per_neuron_tau.nir"), per_neuron, [("input", "lif"), ("lif", "output")])
weighted = {"input": io_node("Input", 2), "lif": dict(per_neuron["lif"], tau=np.full(2, 1e-3)),
            "ro": {"type": "Linear", "weight": np.full((1, 2), 0.5)}, "output": io_node("Output", 1)}
write_nir(path("weighted_output.nir"), weighted, [("input", "lif"), ("lif", "ro"), ("ro", "output")])

# NIR → circuit → NIR round trips (tests/nir/round_trip_test.cc).
# LIF and CubaLIF with Affine (float64 weights that float32 holds exactly, a non-zero bias), Linear, Scale and
# Delay; float64 neuron parameters with v_reset and w_in.
rng = np.random.default_rng(21)
lif_chain = {
    "input": io_node("Input", 3),
    "aff": {"type": "Affine", "weight": rng.integers(-8, 9, (4, 3)) / 8.0, "bias": np.array([0.0, 0.125, 0.0, 0.25])},
    "lif": {"type": "LIF", "tau": np.full(4, 2e-3), "r": np.full(4, 2.0), "v_leak": np.zeros(4),
            "v_threshold": np.full(4, 0.5), "v_reset": np.zeros(4)},
    "lin": {"type": "Linear", "weight": (rng.integers(0, 9, (2, 4)) / 8).astype(f32)},
    "scale": {"type": "Scale", "scale": np.array([1.0, 0.5])},
    "delay": {"type": "Delay", "delay": np.full(2, 2e-4)},
    "cuba": {"type": "CubaLIF", "tau_syn": np.full(2, 5e-4), "tau_mem": np.full(2, 1e-3), "r": np.full(2, 10.0),
             "v_leak": np.zeros(2), "v_threshold": np.ones(2), "v_reset": np.zeros(2), "w_in": np.full(2, 5.0)},
    "output": io_node("Output", 2),
}
write_nir(path("rt_lif_chain.nir"), lif_chain,
          [("input", "aff"), ("aff", "lif"), ("lif", "lin"), ("lin", "scale"), ("scale", "delay"), ("delay", "cuba"),
           ("cuba", "output")])

# float64 weights float32 cannot hold (0.1, 1/3): the file keeps them, the circuit runs their float32 rounding.
inexact = {"input": io_node("Input", 2), "fc": {"type": "Linear", "weight": np.array([[0.1, 1.0 / 3.0]])},
           "lif": {"type": "LIF", "tau": np.full(1, 1e-3), "r": np.ones(1), "v_leak": np.zeros(1), "v_threshold": np.full(1, 0.1)},
           "output": io_node("Output", 1)}
write_nir(path("rt_inexact_weights.nir"), inexact, [("input", "fc"), ("fc", "lif"), ("lif", "output")])

# T3 shape (paper/03_rnn/braille_noDelay_bias_zero.nir): version 0.2.0, float32 Affine weights and biases from
# torch, float64 CubaLIF parameters (snnTorch's mapping), dotted names, a recurrence into lif1.lif.
rng = np.random.default_rng(33)


def braille_cubalif(n, r, tau_mem, tau_syn, w_in):
    return {"type": "CubaLIF", "tau_syn": np.full(n, tau_syn), "tau_mem": np.full(n, tau_mem), "r": np.full(n, r),
            "v_leak": np.zeros(n), "v_threshold": np.ones(n), "w_in": np.full(n, w_in)}


t3 = {
    "input": io_node("Input", 12),
    "fc1": {"type": "Affine", "weight": (rng.integers(-8, 9, (40, 12)) / 16).astype(f32), "bias": np.zeros(40, dtype=f32)},
    "lif1.lif": braille_cubalif(40, 10.0, 1e-3, 2.2222222222222223e-4, 2.2222222222222223),
    "lif1.w_rec": {"type": "Affine", "weight": (rng.integers(-4, 5, (40, 40)) / 32).astype(f32),
                   "bias": np.zeros(40, dtype=f32)},
    "fc2": {"type": "Affine", "weight": (rng.integers(-8, 9, (7, 40)) / 16).astype(f32), "bias": np.zeros(7, dtype=f32)},
    "lif2": braille_cubalif(7, 2.2222222222222223, 2.2222222222222223e-4, 2e-4, 2.0),
    "output": io_node("Output", 7),
}
write_nir(path("rt_t3_rnn.nir"), t3,
          [("input", "fc1"), ("fc1", "lif1.lif"), ("lif1.lif", "lif1.w_rec"), ("lif1.w_rec", "lif1.lif"),
           ("lif1.lif", "fc2"), ("fc2", "lif2"), ("lif2", "output")], version="0.2.0")

# T2 shape (paper/02_cnn/cnn_sinabs.nir), smaller: nodes "0".."12", float32 throughout, IF without v_reset,
# gzip-compressed arrays as NIR's main branch writes them.
rng = np.random.default_rng(42)


def conv2d(c_out, c_in, k, stride, padding, size):
    return {"type": "Conv2d", "input_shape": shape(size, size), "weight": (rng.integers(-8, 9, (c_out, c_in, k, k)) / 16).astype(f32),
            "stride": shape(stride, stride), "padding": shape(padding, padding), "dilation": shape(1, 1), "groups": 1,
            "bias": np.zeros(c_out, dtype=f32)}


def if_node(*extents):
    return {"type": "IF", "r": np.ones(extents, dtype=f32), "v_threshold": np.ones(extents, dtype=f32)}


def sum_pool():
    return {"type": "SumPool2d", "kernel_size": shape(2, 2), "stride": shape(2, 2), "padding": shape(0, 0)}


t2 = {
    "input": io_node("Input", 2, 18, 18),
    "0": conv2d(4, 2, 5, 2, 1, 18), "1": if_node(4, 8, 8),
    "2": conv2d(4, 4, 3, 1, 1, 8), "3": if_node(4, 8, 8), "4": sum_pool(),
    "5": conv2d(4, 4, 3, 1, 1, 4), "6": if_node(4, 4, 4), "7": sum_pool(),
    "8": {"type": "Flatten", "start_dim": 0, "end_dim": -1, "input_type": shape(4, 2, 2)},
    "9": {"type": "Affine", "weight": (rng.integers(-8, 9, (32, 16)) / 16).astype(f32), "bias": np.zeros(32, dtype=f32)},
    "10": if_node(32),
    "11": {"type": "Affine", "weight": (rng.integers(-8, 9, (10, 32)) / 16).astype(f32), "bias": np.zeros(10, dtype=f32)},
    "12": if_node(10),
    "output": io_node("Output", 10),
}
chain = ["input"] + [str(k) for k in range(13)] + ["output"]
write_nir(path("rt_t2_cnn.nir"), t2, list(zip(chain[:-1], chain[1:])), compress=True)

# Conv2d padding given as the string "same", 0-d int64 groups, float64 Conv weights.
same = {"input": io_node("Input", 1, 4, 4),
        "conv": {"type": "Conv2d", "input_shape": shape(4, 4), "weight": np.full((2, 1, 3, 3), 0.25), "stride": shape(1, 1),
                 "padding": "same", "dilation": shape(1, 1), "groups": 1, "bias": np.array([0.0, 0.5])},
        "if": {"type": "IF", "r": np.ones((2, 4, 4)), "v_threshold": np.ones((2, 4, 4)), "v_reset": np.zeros((2, 4, 4))},
        "output": io_node("Output", 2, 4, 4)}
write_nir(path("rt_conv_same.nir"), same, [("input", "conv"), ("conv", "if"), ("if", "output")])
