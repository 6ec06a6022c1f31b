// ganglion/kernels/nir/npy.h — NumPy .npy arrays (format versions 1.0, 2.0 and 3.0, numpy
// `numpy/lib/format.py`): float32 or float64, C order, little-endian. Bounded: a hostile header or size
// cannot make it allocate.
//
// Contract
//   read_npy(path, limits) returns the shape and the values as double. The header must be a dict with
//   'descr' '<f4' or '<f8' ('<' or '=' on this little-endian host), 'fortran_order' False and a 'shape'
//   tuple of non-negative integers; the data must be exactly shape × item size bytes. Anything else is a
//   ConfigError "FILE: what was expected".
//   write_npy(path, shape, values) writes float64 ('<f8') with runtime/recording.h's writer (format 1.0,
//   atomically).
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace ganglion::nir {

struct NpyLimits {
  std::uint64_t max_elements = 1ULL << 28;
  std::uint32_t max_rank = 8;
  std::uint32_t max_header_bytes = 1 << 16;
};

struct NpyArray {
  std::vector<std::uint64_t> shape;
  std::vector<double> values;  // C order
};

NpyArray read_npy(const std::filesystem::path& path, const NpyLimits& limits = {});
// The same from bytes in memory; `name` is used in errors.
NpyArray parse_npy(std::span<const std::byte> bytes, const std::string& name, const NpyLimits& limits = {});
void write_npy(const std::filesystem::path& path, std::span<const std::uint64_t> shape, std::span<const double> values);

}  // namespace ganglion::nir
