#!/usr/bin/python3
"""apps/hexapod/plots.py on real ganglion-hexapod folders: every figure of a run folder and of a sweep folder
is written and shows something, and a folder of neither kind is an error.

usage: hexapod_plots_test.py GANGLION_HEXAPOD PLOTS_PY WORK_DIR
"""
import pathlib
import shutil
import subprocess
import sys
import unittest

from png_check import assert_drawn

GANGLION_HEXAPOD, PLOTS, WORK = sys.argv[1], sys.argv[2], pathlib.Path(sys.argv[3])
RUN_FIGURES = ["fig6a_legs_moving.png", "fig6b_accumulated_reward.png", "fig7c_weights.png", "spike_raster.png"]
SWEEP_FIGURES = ["fig7a_convergence_vs_lr.png", "fig7b_convergence_time.png"]


def plots(folder):
    return subprocess.run([sys.executable, PLOTS, str(folder)], capture_output=True, text=True)


class HexapodPlots(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        shutil.rmtree(WORK, ignore_errors=True)
        WORK.mkdir(parents=True)
        cls.run_dir, cls.sweep_dir = WORK / "run", WORK / "sweep"
        subprocess.run([GANGLION_HEXAPOD, "learn", "--body", "paper", "--seed", "1", "--ticks", "300", "--quiet",
                        "--out", str(cls.run_dir)], check=True, stdout=subprocess.DEVNULL)
        subprocess.run([GANGLION_HEXAPOD, "sweep", "--body", "paper", "--seeds", "3", "--lr", "0.05,0.1", "--rule",
                        "paper", "--ticks", "300", "--threads", "1", "--out", str(cls.sweep_dir)], check=True,
                       stdout=subprocess.DEVNULL)

    def assert_every_figure_drawn(self, folder, figures):
        shutil.rmtree(folder / "plots", ignore_errors=True)
        result = plots(folder)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertEqual(sorted(p.name for p in (folder / "plots").iterdir()), figures)
        for name in figures:
            assert_drawn(self, folder / "plots" / name)

    def test_every_figure_of_a_run_folder_is_drawn(self):
        self.assert_every_figure_drawn(self.run_dir, RUN_FIGURES)

    def test_every_figure_of_a_sweep_folder_is_drawn(self):
        self.assert_every_figure_drawn(self.sweep_dir, SWEEP_FIGURES)

    def test_a_folder_of_neither_kind_is_an_error(self):
        empty = WORK / "empty"
        empty.mkdir(exist_ok=True)
        result = plots(empty)
        self.assertEqual(result.returncode, 1)
        self.assertEqual(result.stderr, f"plots.py: {empty} has neither ticks.csv (run) nor runs.csv (sweep)\n")


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
