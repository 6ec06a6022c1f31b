// ganglion/runtime/data_directory.h — where a program finds the data that ships with ganglion.
//
// Contract
//   Shipped data (energy profiles, plots.py, plot_energy.py, the MuJoCo model) lives in one folder,
//   <prefix>/share/ganglion, with this layout:
//     profiles/*.json   energy profiles (runtime/profiles)
//     plots.py          the hexapod run-folder plots (apps/hexapod/plots.py)
//     plot_energy.py    ganglion-energy's plot script (apps/energy/plot_energy.py)
//     mujoco/raspclaws.xml  the RaspClaws model (devices/sim/mujoco/raspclaws.xml)
//
//   data_directories(flag) is the search order, first match wins:
//     1. `flag`, when not empty (a program's --data-dir DIR);
//     2. $GANGLION_DATA_DIR, when set and not empty;
//     3. <dir of the running executable>/../share/ganglion, the executable read from /proc/self/exe.
//   A build tree has the same layout: the build writes <build>/share/ganglion (links into the source
//   tree), and its programs sit in <build>/apps, <build>/tests and <build>/bench, so rule 3 finds the build
//   tree's data in a developer build and an installed program never looks there. No absolute path of
//   the build machine is compiled in.
//
//   find_data_file(relative, flag) is the first data directory holding `relative` (a regular file or a
//   folder); it throws ConfigError "shipped data 'RELATIVE': field 'path': not found (searched A, B, C)".
#pragma once

#include <filesystem>
#include <string_view>
#include <vector>

namespace ganglion::runtime {

// The environment variable of rule 2.
inline constexpr const char* kDataDirectoryVariable = "GANGLION_DATA_DIR";

// <executable's folder>/../share/ganglion, normalised; empty when /proc/self/exe cannot be read.
std::filesystem::path installed_data_directory();

std::vector<std::filesystem::path> data_directories(const std::filesystem::path& flag = {});

std::filesystem::path find_data_file(std::string_view relative, const std::filesystem::path& flag = {});

}  // namespace ganglion::runtime
