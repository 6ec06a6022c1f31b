// ganglion/apps/run/nir_command.h — the flags of `ganglion-run MODEL.nir ...` (docs/nir.md).
//
// Contract
//   run_nir_command(args, out, err, ranks) reads the arguments after the program name into nir::NirRunOptions
//   (kernels/nir/run_nir.h) and runs them, across the job's MPI ranks when `ranks` is not null:
//     ganglion-run MODEL.nir --dt SECONDS --ticks N --out DIR [--input FILE.npy | --input NAME=FILE.npy]...
//                  [--threads T|auto] [--seed S] [--reset value|subtract] [--current previous|updated]
//                  [--integration euler|exact] [--energy PROFILE]... [--force] [--quiet]
//   --dt in (0, 1000000] seconds, --ticks in [1, 2^32], --threads in [1, runtime::kMaxThreads] or auto,
//   --seed in [0, 2^63 - 1] (default 1). A refusal is printed in apps/common/cli.h's form and is exit 2,
//   as is --current updated with --integration exact (an Euler order, which the exact solution has not).
//   --help prints the flags and --version the version to `out` (exit 0). Otherwise the exit code is nir::run_nir's.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "runtime/rank_exchange.h"

namespace ganglion::apps::run {

int run_nir_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
                    runtime::RankExchange* ranks);

}  // namespace ganglion::apps::run
