#!/usr/bin/python3
"""Compare energy profiles from a ganglion-energy JSON report, at equal work, as a PNG.

usage: plot_energy.py REPORT.json [-o OUT.png] [--workload NAME]... [--profile NAME]...
                      [--per synaptic-operation|tick|run]

Every bar is normalised to the same work, named on the axis (--per, default synaptic-operation):
  synaptic-operation  joules / synaptic operations of the runs the bar covers;
  tick                joules / ticks of the runs the bar covers;
  run                 the energy of the median run's work: a profile's total for the median run (the hexapod:
                      one learning run, up to convergence), and the host at its measured joules per synaptic
                      operation times the median run's synaptic operations.
A profile bar prices the median run's counts; the host bar is the host's measured (RAPL) or estimated
(CPU seconds x watts) energy of all the runs it executed (the hexapod: every seed's whole run), brought to
the same work by the normalisation above, so a host bar and a profile bar compare the same work.
Left: the total for each workload and profile, and the host. Right: the same normalised energy of the first
workload split by count, one bar per profile (a count a profile does not model has no bar). A colour is a
profile in both panels; the host is grey and hatched.
Profiles (--profile, repeatable): default every profile of the report except `paper`, which reproduces the
seed paper's arithmetic (1.7 nJ a spike, a 1000x unit slip; docs/energy.md) and is drawn only when asked
for, labelled as such. Every profile energy is an estimate from published per-operation figures.
Needs Debian's python3-matplotlib; runs headless (Agg).
"""
import argparse
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PARTS = ["spikes", "synaptic_operations", "neuron_updates_active", "neuron_updates_inactive",
         "learning_updates", "routed_messages", "hops"]
PAPER = "paper"
PAPER_LABEL = "paper (the seed's arithmetic: 1.7 nJ a spike, a 1000x unit slip)"
PER = {
    "synaptic-operation": "energy per synaptic operation (J)",
    "tick": "energy per tick (J)",
    "run": "energy of the median run's work (J)",
}
HOST_COLOUR = "0.45"


def load(path):
    with open(path, encoding="utf-8") as f:
        report = json.load(f)
    # Format 2 changed only "metrics", which this plot does not read.
    if report.get("tool") != "ganglion-energy" or report.get("format_version") not in (1, 2):
        sys.exit(f"{path}: not a ganglion-energy report of format_version 1 or 2")
    return report


def chosen_profiles(report, asked, path):
    """The profiles to draw: those asked for, or the report's without `paper`."""
    if asked:
        missing = [n for n in asked if n not in report["profiles"]]
        if missing:
            sys.exit(f"{path}: no profile {', '.join(missing)}; it has {', '.join(report['profiles'])}")
        return list(asked)
    profiles = [p for p in report["profiles"] if p != PAPER]
    if not profiles:
        sys.exit(f"{path}: no profile to compare but paper; give --profile paper to draw the seed's arithmetic")
    return profiles


def divisor(counts, per):
    """The work a median-run figure is divided by (1 for a whole run)."""
    if per == "synaptic-operation":
        return counts["synaptic_operations"]
    if per == "tick":
        return counts["ticks"]
    return 1


def host_ticks(workload):
    """Ticks of every run the host executed (a hexapod run's whole run, not only its learning)."""
    return sum(r.get("run_counts", r["counts"])["ticks"] for r in workload["runs"])


def host_value(workload, per):
    """The host's joules for the same work as a profile bar, or None when the divisor is 0."""
    host = workload["host"]
    if per == "tick":
        ticks = host_ticks(workload)
        return host["joules"] / ticks if ticks else None
    per_operation = host["joules_per_synaptic_operation"]
    if per_operation is None:
        return None
    if per == "synaptic-operation":
        return per_operation
    return per_operation * workload["counts"]["synaptic_operations"]


def profile_value(workload, name, per, part=None):
    entry = next(p for p in workload["profiles"] if p["profile"] == name)
    joules = entry["total_joules"] if part is None else entry["breakdown_joules"].get(part)
    work = divisor(workload["counts"], per)
    return joules / work if joules is not None and work else None


def work_note(workload):
    counts = workload["counts"]
    median = f"median run (seed {workload['median_seed']}): {counts['ticks']} ticks, " \
             f"{counts['synaptic_operations']} synaptic operations"
    host = f"host: {len(workload['runs'])} run(s), {host_ticks(workload)} ticks, {workload['host']['synaptic_operations']} synaptic operations"
    return f"{workload['name']}: {median}; {host}"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("report")
    parser.add_argument("-o", "--output", default=None, help="PNG to write (default REPORT.png)")
    parser.add_argument("--workload", action="append", default=[], help="workload name(s) to plot (default all)")
    parser.add_argument("--profile", action="append", default=[],
                        help="profile(s) to compare (default all of the report's but paper)")
    parser.add_argument("--per", choices=sorted(PER), default="synaptic-operation",
                        help="the work every bar is normalised to (default synaptic-operation)")
    args = parser.parse_args()

    report = load(args.report)
    workloads = report["workloads"]
    if args.workload:
        names = {w["name"] for w in workloads}
        missing = [n for n in args.workload if n not in names]
        if missing:
            sys.exit(f"{args.report}: no workload {', '.join(missing)}; it has {', '.join(sorted(names))}")
        workloads = [w for w in workloads if w["name"] in args.workload]
    if not workloads:
        sys.exit(f"{args.report}: no workloads")
    profiles = chosen_profiles(report, args.profile, args.report)
    output = args.output or (args.report.rsplit(".", 1)[0] + ".png")

    # A profile keeps its colour in every figure: by its place in the report.
    colours = {name: f"C{report['profiles'].index(name)}" for name in profiles}
    labels = {name: PAPER_LABEL if name == PAPER else name for name in profiles}
    fig, (left, right) = plt.subplots(1, 2, figsize=(13, 5.5))

    bars = profiles + ["host"]
    width = 0.8 / len(bars)
    for b, name in enumerate(bars):
        xs, ys = [], []
        for i, w in enumerate(workloads):
            value = host_value(w, args.per) if name == "host" else profile_value(w, name, args.per)
            if value and value > 0:
                xs.append(i + (b - (len(bars) - 1) / 2) * width)
                ys.append(value)
        if name == "host":
            sources = sorted({w["host"]["joules_source"] for w in workloads})
            left.bar(xs, ys, width, label=f"host ({'/'.join(sources)}), same work", color=HOST_COLOUR, hatch="//")
        else:
            left.bar(xs, ys, width, label=labels[name], color=colours[name])
    left.set_yscale("log")
    left.set_xticks(range(len(workloads)))
    left.set_xticklabels([w["name"] for w in workloads], rotation=20, ha="right")
    left.set_ylabel(PER[args.per])
    left.set_title(f"{PER[args.per].split(' (')[0]}: profiles (estimates) and host")
    left.legend(fontsize="small")
    left.grid(axis="y", which="major", alpha=0.3)

    w = workloads[0]
    parts = [part for part in PARTS if any(profile_value(w, name, args.per, part) for name in profiles)]
    width = 0.8 / len(profiles)
    for k, name in enumerate(profiles):
        xs, ys = [], []
        for i, part in enumerate(parts):
            value = profile_value(w, name, args.per, part)
            if value and value > 0:
                xs.append(i + (k - (len(profiles) - 1) / 2) * width)
                ys.append(value)
        right.bar(xs, ys, width, label=labels[name], color=colours[name])
    right.set_yscale("log")
    right.set_xticks(range(len(parts)))
    right.set_xticklabels(parts, rotation=20, ha="right")
    right.set_ylabel(PER[args.per])
    right.set_title(f"Where the energy goes, by count: {w['name']}")
    right.legend(fontsize="small")
    right.grid(axis="y", which="major", alpha=0.3)

    fig.text(0.5, 0.01, "\n".join(work_note(x) for x in workloads), ha="center", fontsize="x-small")
    fig.tight_layout(rect=(0, 0.02 + 0.025 * len(workloads), 1, 1))
    fig.savefig(output, dpi=80)
    print(output)


if __name__ == "__main__":
    main()
