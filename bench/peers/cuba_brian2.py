#!/usr/bin/python3
"""Brian2 2.5.1 cpp_standalone run of the CUBA benchmark (Brette et al. 2007, benchmark 2).

The network is Brian2's examples/CUBA.py, unchanged apart from the run length, seed and size:
4000·K neurons (3200·K excitatory), p = 0.02/K (so 80 expected inputs a neuron at any K), we = 1.62 mV,
wi = -9 mV, tau_m 20 ms, tau_e 5 ms, tau_i 10 ms, Vt -50 mV, Vr -60 mV, El -49 mV, refractory 5 ms,
method='exact', dt 0.1 ms. K = --scale, 1 by default (the benchmark itself).

Spikes are counted with SpikeMonitor(record=False), the same work ganglion-cuba does without
--spikes. The project is generated and compiled once; then the compiled binary is run --repeat times.
Prints one `key: value` a line:
  brian2_simulation_seconds   Brian2's own timer around the run loop (device._last_run_time), the
                              fastest run; brian2_simulation_seconds_all lists them all. Without OpenMP
                              (--threads 1) the standalone main measures it with std::clock(), i.e. CPU
                              time; with OpenMP (--threads N > 1) with omp_get_wtime(), i.e. wall-clock
  brian2_simulation_clock     cpu or wall: which of the two the line above is
  brian2_process_wall_seconds_all, brian2_process_cpu_seconds_all
                              the binary's whole process, start to exit (network build, run, writing
                              results), each run: wall-clock around it, and its user + system CPU time
                              (getrusage of the child); code generation and compilation are not in it
  brian2_build_seconds        code generation + compilation, for information
  brian2_synapses, brian2_spikes, brian2_mean_rate_hz
  With --alternate-with "COMMAND", COMMAND runs (through /bin/sh, as `exec COMMAND`) after each run of
  the binary, so a peer is timed in the same moments as Brian2 on a shared machine; its output is
  printed between "alternate_output_begin" and "alternate_output_end" lines, one block per run, and
  each block ends with its own process_wall_seconds and process_cpu_seconds, measured the same way.
Usage: cuba_brian2.py --seconds S [--scale K] [--seed N] [--threads N] [--repeat R] [--directory DIR]
                      [--alternate-with COMMAND]
"""
import argparse
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
import warnings

warnings.filterwarnings("ignore")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seconds", type=float, default=1.0, help="model time to simulate (s)")
    parser.add_argument("--scale", type=int, default=1, help="network size: 4000·K neurons, p = 0.02/K (K in [1, 64])")
    parser.add_argument("--seed", type=int, default=1, help="Brian2 seed (initial v and connectivity)")
    parser.add_argument("--threads", type=int, default=1, help="OpenMP threads (1 = no OpenMP)")
    parser.add_argument("--repeat", type=int, default=1, help="runs of the compiled binary; the fastest is reported")
    parser.add_argument("--directory", help="standalone project directory (default: a temporary one, removed)")
    parser.add_argument("--alternate-with", help="shell command run after each run of the binary")
    args = parser.parse_args()
    if args.seconds <= 0:
        parser.error("--seconds must be positive")
    if args.repeat < 1:
        parser.error("--repeat must be at least 1")
    if not 1 <= args.scale <= 64:
        parser.error(f"--scale must be an integer in [1, 64], got {args.scale}")
    if args.threads < 1:
        parser.error(f"--threads must be at least 1, got {args.threads}")

    import brian2
    from brian2 import (NeuronGroup, Synapses, SpikeMonitor, defaultclock, device, mV, ms, prefs, run, second,
                        seed, set_device)

    directory = args.directory or tempfile.mkdtemp(prefix="ganglion-cuba-brian2-")
    # 0 means "no OpenMP" in Brian2; more than one thread is OpenMP.
    prefs.devices.cpp_standalone.openmp_threads = 0 if args.threads <= 1 else args.threads
    set_device("cpp_standalone", directory=directory, build_on_run=False)
    defaultclock.dt = 0.1 * ms
    seed(args.seed)

    taum = 20 * ms
    taue = 5 * ms
    taui = 10 * ms
    Vt = -50 * mV
    Vr = -60 * mV
    El = -49 * mV
    eqs = """
    dv/dt  = (ge+gi-(v-El))/taum : volt (unless refractory)
    dge/dt = -ge/taue : volt
    dgi/dt = -gi/taui : volt
    """
    neurons = 4000 * args.scale
    excitatory = 3200 * args.scale
    p = 0.02 / args.scale
    P = NeuronGroup(neurons, eqs, threshold="v>Vt", reset="v = Vr", refractory=5 * ms, method="exact")
    P.v = "Vr + rand() * (Vt - Vr)"
    P.ge = 0 * mV
    P.gi = 0 * mV
    we = (60 * 0.27 / 10) * mV  # excitatory synaptic weight (voltage)
    wi = (-20 * 4.5 / 10) * mV  # inhibitory synaptic weight
    Ce = Synapses(P, P, on_pre="ge += we")
    Ci = Synapses(P, P, on_pre="gi += wi")
    Ce.connect("i<excitatory", p=p)
    Ci.connect("i>=excitatory", p=p)
    monitor = SpikeMonitor(P, record=False)

    run(args.seconds * second)
    start = time.perf_counter()
    device.build(directory=directory, compile=True, run=False, with_output=False)
    build_seconds = time.perf_counter() - start

    def children_cpu_seconds():
        usage = resource.getrusage(resource.RUSAGE_CHILDREN)
        return usage.ru_utime + usage.ru_stime

    times = []
    process_walls = []
    process_cpus = []
    alternates = []
    for _ in range(args.repeat):
        # The same binary each time: same seed, same network, same spikes; only the timing varies.
        cpu = children_cpu_seconds()
        device.run(directory, False, [])
        process_cpus.append(children_cpu_seconds() - cpu)
        process_walls.append(float(device.timers["run_binary"]))  # wall-clock around the binary alone
        times.append(float(device._last_run_time))
        if args.alternate_with:
            cpu = children_cpu_seconds()
            start = time.perf_counter()
            output = subprocess.run("exec " + args.alternate_with, shell=True, check=True, capture_output=True,
                                    text=True).stdout
            wall = time.perf_counter() - start
            cpu = children_cpu_seconds() - cpu
            if not output.endswith("\n"):
                output += "\n"
            alternates.append(output + f"process_wall_seconds: {wall:.6f}\nprocess_cpu_seconds: {cpu:.6f}\n")
    spikes = int(monitor.num_spikes)
    simulation = min(times)
    print(f"brian2_version: {brian2.__version__}")
    print(f"brian2_synapses: {len(Ce) + len(Ci)}")
    print(f"brian2_spikes: {spikes}")
    print(f"brian2_neurons: {neurons}")
    print(f"brian2_mean_rate_hz: {spikes / (neurons * args.seconds):.6f}")
    print(f"brian2_simulation_seconds: {simulation:.6f}")
    print(f"brian2_simulation_seconds_all: {' '.join(f'{t:.6f}' for t in times)}")
    print(f"brian2_simulation_clock: {'wall' if args.threads > 1 else 'cpu'}")
    print(f"brian2_process_wall_seconds_all: {' '.join(f'{t:.6f}' for t in process_walls)}")
    print(f"brian2_process_cpu_seconds_all: {' '.join(f'{t:.6f}' for t in process_cpus)}")
    print(f"brian2_build_seconds: {build_seconds:.3f}")
    for block in alternates:
        print("alternate_output_begin")
        print(block, end="")
        print("alternate_output_end")
    if not args.directory:
        shutil.rmtree(directory, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
