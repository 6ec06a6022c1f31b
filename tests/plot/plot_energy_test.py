#!/usr/bin/python3
"""plot_energy.py on real ganglion-energy reports: a figure for every normalisation is written and shows
something, every bar of a figure covers the same work, and the `paper` profile is drawn only when asked for.

usage: plot_energy_test.py GANGLION_ENERGY PLOT_ENERGY WORK_DIR
"""
import importlib.util
import json
import pathlib
import shutil
import subprocess
import sys
import unittest

from png_check import assert_drawn

GANGLION_ENERGY, PLOT_ENERGY, WORK = sys.argv[1], sys.argv[2], pathlib.Path(sys.argv[3])


def load_plot_module():
    spec = importlib.util.spec_from_file_location("plot_energy", PLOT_ENERGY)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def energy_report(name, *flags):
    path = WORK / f"{name}.json"
    subprocess.run([GANGLION_ENERGY, *flags, "--json", str(path)], check=True, stdout=subprocess.DEVNULL)
    with open(path, encoding="utf-8") as f:
        return path, json.load(f)


def plot(*args):
    return subprocess.run([sys.executable, PLOT_ENERGY, *map(str, args)], capture_output=True, text=True)


class PlotEnergy(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        shutil.rmtree(WORK, ignore_errors=True)
        WORK.mkdir(parents=True)
        # The hexapod's host runs every seed to the end while its profiles price one run to convergence.
        cls.hexapod_path, cls.hexapod = energy_report("hexapod", "--workload", "hexapod", "--seeds", "3")
        cls.random_path, cls.random = energy_report("random", "--workload", "random", "--size", "200", "--ticks", "20")
        cls.plot = load_plot_module()

    def test_every_normalisation_draws_a_figure_for_each_report(self):
        for path in (self.hexapod_path, self.random_path):
            for per in ("synaptic-operation", "tick", "run"):
                png = WORK / f"{path.stem}_{per}.png"
                result = plot(path, "--per", per, "-o", png)
                self.assertEqual(result.returncode, 0, result.stderr)
                self.assertEqual(result.stdout, f"{png}\n")
                assert_drawn(self, png)

    def test_default_output_is_the_report_with_png(self):
        result = plot(self.random_path)
        self.assertEqual(result.returncode, 0, result.stderr)
        assert_drawn(self, self.random_path.with_suffix(".png"))

    def test_the_paper_profile_is_left_out_unless_asked_for_and_then_labelled(self):
        self.assertIn("paper", self.hexapod["profiles"])
        self.assertEqual(self.plot.chosen_profiles(self.hexapod, [], "r.json"),
                         [p for p in self.hexapod["profiles"] if p != "paper"])
        self.assertEqual(self.plot.chosen_profiles(self.hexapod, ["paper", "loihi"], "r.json"), ["paper", "loihi"])
        self.assertIn("1000x unit slip", self.plot.PAPER_LABEL)
        png = WORK / "paper_arithmetic.png"
        result = plot(self.hexapod_path, "--per", "run", "--profile", "paper", "--profile", "loihi", "-o", png)
        self.assertEqual(result.returncode, 0, result.stderr)
        assert_drawn(self, png)

    def test_host_and_profile_bars_of_the_hexapod_cover_the_same_work(self):
        w = self.hexapod["workloads"][0]
        host, counts = w["host"], w["counts"]
        loihi = next(p for p in w["profiles"] if p["profile"] == "loihi")
        # The host ran more than the median run prices: all seeds, every tick.
        self.assertGreater(host["synaptic_operations"], counts["synaptic_operations"])
        host_ticks = sum(r["run_counts"]["ticks"] for r in w["runs"])
        self.assertEqual(host_ticks, 3 * 1000)
        self.assertEqual(self.plot.host_value(w, "synaptic-operation"),
                         host["joules"] / host["synaptic_operations"])
        self.assertEqual(self.plot.profile_value(w, "loihi", "synaptic-operation"),
                         loihi["total_joules"] / counts["synaptic_operations"])
        self.assertEqual(self.plot.host_value(w, "tick"), host["joules"] / host_ticks)
        self.assertEqual(self.plot.profile_value(w, "loihi", "tick"), loihi["joules_per_tick"])
        # Per run: the median run's work, the host at its measured cost per synaptic operation.
        self.assertEqual(self.plot.host_value(w, "run"),
                         host["joules"] / host["synaptic_operations"] * counts["synaptic_operations"])
        self.assertEqual(self.plot.profile_value(w, "loihi", "run"), loihi["total_joules"])

    def test_an_unknown_profile_is_named_in_the_error(self):
        result = plot(self.random_path, "--profile", "loihi2")
        self.assertEqual(result.returncode, 1)
        self.assertEqual(result.stderr, f"{self.random_path}: no profile loihi2; it has "
                                        f"{', '.join(self.random['profiles'])}\n")


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
