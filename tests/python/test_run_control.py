# run(): Ctrl-C stops at a tick boundary, the progress callback, chunked runs, checkpoints, io callbacks.
import os
import signal

import numpy as np
import pytest

import ganglion
from conftest import SOURCE_DIR, small_circuit

CUBA = SOURCE_DIR / "examples" / "circuits" / "cuba_small.yaml"


def test_ctrl_c_during_run_raises_keyboard_interrupt_and_the_run_continues_to_the_same_spikes():
    ticks = 2_000_000
    net = ganglion.load(CUBA, seed=5, threads=1)

    # SIGINT arrives mid-run at a point that does not depend on the machine's speed (a timer did: on a quiet
    # machine this small network ran all its ticks before the timer fired).
    def interrupt(done, total):
        if done >= 10_000:
            os.kill(os.getpid(), signal.SIGINT)

    with pytest.raises(KeyboardInterrupt):
        net.run(ticks, progress=interrupt, progress_every=1_000)
    stopped_at = net.tick
    assert 0 < stopped_at < ticks
    end = stopped_at + 50
    net.run(end - stopped_at)

    reference = ganglion.load(CUBA, seed=5, threads=1)
    reference.run(end)
    np.testing.assert_array_equal(net.spikes("exc"), reference.spikes("exc"))
    assert net.energy()["counts"] == reference.energy()["counts"]


def test_progress_is_called_every_n_ticks_with_ticks_done():
    net = small_circuit().build()
    calls = []
    assert net.run(250, progress=lambda done, total: calls.append((done, total)), progress_every=100) == 250
    assert calls == [(100, 250), (200, 250), (250, 250)]


def test_runs_in_pieces_give_the_spikes_of_one_run():
    whole = small_circuit().build()
    whole.run(300)
    pieces = small_circuit().build()
    for ticks in (1, 99, 200):
        pieces.run(ticks)
    np.testing.assert_array_equal(pieces.spikes("out"), whole.spikes("out"))
    np.testing.assert_array_equal(pieces.weights("poisson->out"), whole.weights("poisson->out"))


def test_same_seed_same_spikes_at_any_thread_count():
    one = ganglion.load(CUBA, seed=9, threads=1)
    two = ganglion.load(CUBA, seed=9, threads=2)
    one.run(200)
    two.run(200)
    assert len(one.spikes("exc")) > 0
    np.testing.assert_array_equal(one.spikes("exc"), two.spikes("exc"))


def test_checkpoint_resumes_bit_identically(tmp_path):
    net = ganglion.load(SOURCE_DIR / "examples" / "circuits" / "poisson_stdp.yaml", threads=1)
    net.run(100)
    net.save_checkpoint(tmp_path / "at100.bin")
    net.run(100)
    expected = net.weights("poisson->out")

    restored = ganglion.load(SOURCE_DIR / "examples" / "circuits" / "poisson_stdp.yaml", threads=1)
    restored.load_checkpoint(tmp_path / "at100.bin")
    assert restored.tick == 100
    restored.run(100)
    np.testing.assert_array_equal(restored.weights("poisson->out"), expected)


def test_refused_checkpoint_is_a_config_error_naming_the_file(tmp_path):
    path = tmp_path / "junk.bin"
    path.write_bytes(b"not a checkpoint")
    net = small_circuit().build()
    with pytest.raises(ganglion.ConfigError, match=str(path)):
        net.load_checkpoint(path)


def test_io_callback_closes_a_loop_in_python():
    builder = ganglion.CircuitBuilder("loop")
    builder.group("relay", "paper_lif", 1, params={"alpha": 1.1, "threshold": 1.0})
    builder.record_spikes("relay")
    net = builder.build()
    seen = []

    def io(tick, spikes):
        seen.append((tick, spikes.tolist()))
        if tick % 10 == 0:
            net.inject("relay", 0, 2.0)  # arrives at tick + 1
        return tick == 35

    net.on_io(io)
    assert net.run(100) == 36
    assert net.spikes("relay")[:, 0].tolist() == [1, 11, 21, 31]
    assert seen[11] == (11, [0])


def test_exception_in_io_callback_ends_the_run_and_is_raised():
    net = small_circuit().build()

    def io(tick, spikes):
        if tick == 7:
            raise RuntimeError("from the callback")

    net.on_io(io)
    with pytest.raises(RuntimeError, match="from the callback"):
        net.run(50)
    assert net.tick == 8


def test_checkpoint_from_the_io_callback_is_refused_and_ends_the_run(tmp_path):
    net = small_circuit().build()

    def io(tick, spikes):
        if tick == 5:
            net.save_checkpoint(tmp_path / "mid_run.bin")

    net.on_io(io)
    with pytest.raises(RuntimeError, match="^save_checkpoint: not while this Network runs$"):
        net.run(50)
    assert net.tick == 6
    assert not (tmp_path / "mid_run.bin").exists()
    net.save_checkpoint(tmp_path / "between_runs.bin")
    assert (tmp_path / "between_runs.bin").stat().st_size > 0


def test_state_is_a_read_only_view_of_the_group():
    net = small_circuit().build()
    v = net.state("out", "v")
    assert v.dtype == np.float64 and v.shape == (10,)
    assert not v.flags.writeable
    net.run(20)
    assert v.base is not None
    with pytest.raises(ganglion.ConfigError, match="is not a state field"):
        net.state("out", "nonsense")


def test_weights_and_synapses_come_back_as_arrays_that_set_weights_accepts():
    net = small_circuit().build()
    weights = net.weights("poisson->out")
    pre, post = net.synapses("poisson->out")
    assert weights.dtype == np.float32 and weights.shape == pre.shape == post.shape
    net.set_weights("poisson->out", np.full_like(weights, 0.25))
    assert (net.weights("poisson->out") == np.float32(0.25)).all()
    with pytest.raises(ganglion.ConfigError, match="not finite"):
        net.set_weights("poisson->out", np.full_like(weights, np.nan))


def test_energy_report_has_every_profile_asked_for():
    net = small_circuit().build()
    net.run(50)
    names = ganglion.energy_profiles()
    assert {"loihi", "paper", "spinnaker", "spinnaker2", "truenorth"} <= set(names)
    report = net.energy(names)
    assert [p["profile"] for p in report["profiles"]] == names
    assert report["counts"]["ticks"] == 50
    assert report["counts"]["spikes"] >= net.spikes("out").shape[0] > 0
