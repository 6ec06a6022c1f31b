#!/usr/bin/python3
"""ganglion-plot on real ganglion-run folders: every figure is written and shows something, and folders
that lack what a figure needs give an error that names the recorder to add.

usage: ganglion_plot_test.py GANGLION_RUN GANGLION_PLOT WORK_DIR
"""
import pathlib
import shutil
import subprocess
import sys
import unittest

from png_check import assert_drawn

SOURCE = pathlib.Path(__file__).resolve().parents[2]
GANGLION_RUN, GANGLION_PLOT, WORK = sys.argv[1], sys.argv[2], pathlib.Path(sys.argv[3])


def ganglion_run(circuit, out, ticks=300):
    shutil.rmtree(out, ignore_errors=True)
    subprocess.run([GANGLION_RUN, str(circuit), "--ticks", str(ticks), "--quiet", "--out", str(out)], check=True)


def plot(*args):
    return subprocess.run([sys.executable, GANGLION_PLOT, *map(str, args)], capture_output=True, text=True)


class GanglionPlot(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        # poisson_stdp records spikes of two groups, v of three neurons and the plastic weights.
        cls.run_dir = WORK / "poisson_stdp"
        ganglion_run(SOURCE / "examples" / "circuits" / "poisson_stdp.yaml", cls.run_dir)

    def test_every_kind_is_drawn_from_a_run_folder_that_records_it(self):
        out = WORK / "plots_all"
        shutil.rmtree(out, ignore_errors=True)
        result = plot(self.run_dir, "-o", out)
        self.assertEqual(result.returncode, 0, result.stderr)
        names = ["raster.png", "rate.png", "state.png", "weights.png"]
        self.assertEqual(result.stdout.splitlines(), [str(out / name) for name in names])
        self.assertEqual(sorted(p.name for p in out.iterdir()), names)
        for name in names:
            assert_drawn(self, out / name)

    def test_default_output_folder_is_plots_inside_the_run_folder(self):
        shutil.rmtree(self.run_dir / "plots", ignore_errors=True)
        result = plot(self.run_dir, "--plot", "weights")
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertEqual(sorted(p.name for p in (self.run_dir / "plots").iterdir()), ["weights.png"])
        assert_drawn(self, self.run_dir / "plots" / "weights.png")

    def test_asking_for_a_kind_the_run_did_not_record_names_the_recorder_to_add(self):
        run_dir = WORK / "cuba_small"
        ganglion_run(SOURCE / "examples" / "circuits" / "cuba_small.yaml", run_dir, ticks=50)
        for kind, says in [("weights", "the run has no weight recorder or plastic connection; add "
                                       "{kind: weights, connection: C, every: N}, or a rule on a connection "
                                       "(final_weights.csv)"),
                           ("state", "the run has no state recorder; add {kind: state, group: G, field: F}")]:
            result = plot(run_dir, "--plot", kind)
            self.assertEqual(result.returncode, 1, kind)
            self.assertEqual(result.stderr, f"ganglion-plot: {run_dir}: cannot draw {kind}: {says} to the circuit "
                                            "(docs/circuits.md)\n")
        self.assertFalse((run_dir / "plots").exists())

    def test_a_run_that_recorded_nothing_is_an_error_and_writes_nothing(self):
        circuit = WORK / "silent.yaml"
        circuit.write_text("format: ganglion-circuit/1\ngroups:\n  - {name: a, model: paper_lif, size: 2}\n")
        run_dir = WORK / "silent"
        ganglion_run(circuit, run_dir, ticks=5)
        result = plot(run_dir)
        self.assertEqual(result.returncode, 1)
        self.assertIn(f"ganglion-plot: {run_dir}: nothing to plot: the run has no spike, state or weight recorder",
                      result.stderr)
        self.assertFalse((run_dir / "plots").exists())

    def test_a_folder_that_is_not_a_run_folder_is_named_in_the_error(self):
        empty = WORK / "empty"
        shutil.rmtree(empty, ignore_errors=True)
        empty.mkdir(parents=True)
        result = plot(empty)
        self.assertEqual(result.returncode, 1)
        self.assertEqual(result.stderr, f"ganglion-plot: {empty / 'config.json'}: missing\n")


if __name__ == "__main__":
    WORK.mkdir(parents=True, exist_ok=True)
    unittest.main(argv=sys.argv[:1], verbosity=2)
