#include "kernels/nir/npy.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "nir_test_support.h"
#include "runtime/types.h"

namespace ganglion::nir {
namespace {

using ::testing::HasSubstr;
using testing::test_file;

TEST(Npy, ReadsFloat32WrittenByNumpy) {
  const NpyArray a = read_npy(test_file("f32.npy"));
  EXPECT_EQ(a.shape, (std::vector<std::uint64_t>{2, 3}));
  EXPECT_EQ(a.values, (std::vector<double>{0.0, 0.25, 0.5, 0.75, 1.0, 1.25}));
}

TEST(Npy, ReadsFloat64WrittenByNumpy) {
  const NpyArray a = read_npy(test_file("f64.npy"));
  EXPECT_EQ(a.shape, (std::vector<std::uint64_t>{4}));
  EXPECT_EQ(a.values, (std::vector<double>{0.0, 0.125, 0.25, 0.375}));
}

TEST(Npy, WrittenArrayReadsBackWithItsShape) {
  const auto path = testing::test_files() / "written.npy";
  const std::vector<std::uint64_t> shape{2, 1, 2};
  const std::vector<double> values{1.5, -2.0, 0.0, 7.25};
  write_npy(path, shape, values);
  const NpyArray a = read_npy(path);
  EXPECT_EQ(a.shape, shape);
  EXPECT_EQ(a.values, values);
}

void expect_rejected(const std::string& file, const std::string& part) {
  try {
    read_npy(test_file(file));
    ADD_FAILURE() << file << " was accepted";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr(part)) << file;
  }
}

TEST(Npy, RejectsFortranOrder) { expect_rejected("fortran.npy", "fortran_order is True"); }
TEST(Npy, RejectsBigEndian) { expect_rejected("big_endian.npy", "dtype '>f8'"); }
TEST(Npy, RejectsIntegers) { expect_rejected("int64.npy", "dtype '<i8'"); }
TEST(Npy, RejectsTruncatedData) { expect_rejected("truncated.npy", "29 data bytes; the header's shape and dtype need 32 (truncated file)"); }
TEST(Npy, RejectsHostileShapeBeforeAllocating) { expect_rejected("hostile.npy", "more than 268435456 elements"); }
TEST(Npy, RejectsNonNpy) { expect_rejected("not_hdf5.nir", "not a .npy file"); }

}  // namespace
}  // namespace ganglion::nir
