# net.weight_snapshots(connection) holds exactly the snapshots of ganglion-run's weight recorder files for the
# same circuit, seed and ticks, at any thread count.
import subprocess

import numpy as np
import pytest

import ganglion
from conftest import SOURCE_DIR, program

CIRCUIT = SOURCE_DIR / "tests" / "data" / "circuits" / "stdp_weights.yaml"  # 4 cores, pair STDP
CONNECTION = "poisson->out"
TICKS = 240


@pytest.fixture(scope="module")
def cli_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("weights") / "cli"
    subprocess.run([program("GANGLION_RUN"), str(CIRCUIT), "--ticks", str(TICKS), "--threads", "2", "--quiet",
                    "--out", str(out)], check=True)
    return out


def read_weight_csv(path):
    table = np.loadtxt(path, delimiter=",", skiprows=1, dtype=np.float64, ndmin=2)
    return table[:, 0].astype(np.int64), table[:, 1:].astype(np.float32)


@pytest.mark.parametrize("threads", [1, 2])
def test_snapshots_are_the_values_of_ganglion_runs_weight_csv(cli_run, threads):
    net = ganglion.load(CIRCUIT, threads=threads)
    net.run(TICKS)
    ticks, weights = net.weight_snapshots(CONNECTION)
    expected_ticks, expected = read_weight_csv(cli_run / "poisson-_out_weights.csv")
    assert ticks.dtype == np.int64 and weights.dtype == np.float32
    np.testing.assert_array_equal(ticks, np.arange(0, TICKS, 25))
    np.testing.assert_array_equal(ticks, expected_ticks)
    assert weights.shape == (len(ticks), len(net.synapses(CONNECTION)[0]))
    # 9 significant digits read back as the same float32: equal bit for bit.
    np.testing.assert_array_equal(weights, expected)
    # The NPY recorder of the same connection (every 50) holds every other snapshot.
    np.testing.assert_array_equal(weights[::2], np.load(cli_run / "weights.npy"))
    # Snapshot 0 is the initial weights; learning moved them by the last one.
    assert not np.array_equal(weights[0], weights[-1])


def test_the_first_snapshot_is_the_initial_weights():
    net = ganglion.load(CIRCUIT)
    initial = net.weights(CONNECTION)
    net.run(1)
    ticks, weights = net.weight_snapshots(CONNECTION)
    np.testing.assert_array_equal(ticks, [0])
    np.testing.assert_array_equal(weights[0], initial)


def test_a_connection_without_a_weight_recorder_names_the_recorder_to_add():
    builder = ganglion.CircuitBuilder("no-weights")
    builder.input("poisson", "poisson", size=4, params={"probability": 0.2})
    builder.group("out", "paper_lif", 2)
    builder.connect("poisson->out", "poisson", "out", connectivity="all_to_all", weight=0.3)
    net = builder.build()
    net.run(5)
    with pytest.raises(ganglion.ConfigError) as error:
        net.weight_snapshots("poisson->out")
    assert str(error.value) == ("circuit 'no-weights': field 'recorders': no weight recorder of connection "
                                "'poisson->out' (add {kind: weights, connection: poisson->out, every: N})")


def test_the_builder_records_weights_every_n_ticks():
    builder = ganglion.CircuitBuilder("builder-weights")
    builder.input("poisson", "poisson", size=4, params={"probability": 0.2})
    builder.group("out", "paper_lif", 2)
    builder.connect("poisson->out", "poisson", "out", connectivity="all_to_all", weight=0.3)
    builder.record_weights("poisson->out", every=4)
    net = builder.build()
    net.run(10)
    ticks, weights = net.weight_snapshots("poisson->out")
    np.testing.assert_array_equal(ticks, [0, 4, 8])
    np.testing.assert_array_equal(weights, np.full((3, 8), np.float32(0.3)))
