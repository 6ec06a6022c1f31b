// ganglion/kernels/nir/run_nir.h — `ganglion-run MODEL.nir ...`: runs a NIR graph file.
//
//   ganglion-run MODEL.nir --dt SECONDS --ticks N --out DIR [--input FILE.npy | --input NAME=FILE.npy]...
//                [--threads T] [--seed S] [--reset value|subtract] [--current previous|updated]
//                [--integration euler|exact]
//                [--energy PROFILE]... [--quiet]
//
// Each input array has shape (N, *the Input node's shape), values 0 or 1; an unnamed --input drives the
// graph's only Input node. Writes into DIR: output.npy (float64, shape (N, *the Output node's shape)), or
// output_NAME.npy per Output node when there are several; energy.json (with NeuroBench's "metrics",
// runtime/workload_metrics.h; the Input nodes' relay groups are inputs, not activation layers) and
// config.json (the graph's groups and projections, the options and the run), as ganglion-run does for
// circuits. The network runs N +
// latency ticks, so that every step's output has left the pipeline (importer.h).
// Returns ganglion-run's exit codes: 0 ok, 1 run failed, 2 usage error, 3 model, input or profile rejected.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace ganglion::nir {

int run_nir_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace ganglion::nir
