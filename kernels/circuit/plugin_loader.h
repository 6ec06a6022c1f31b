// ganglion/kernels/circuit/plugin_loader.h — loads plug-ins (runtime/plugin_api.h) into a Registry.
//
// A plug-in is trusted code: loading it runs its constructors and entry point in this process, with all
// its rights (docs/reliability.md). What is checked first is only that the file is whole: a regular file
// holding an ELF shared object for this machine (class, byte order, e_machine, type ET_DYN) whose program
// and section headers and loadable segments lie within its size, so a truncated or foreign file is a
// ConfigError ("plug-in 'P': field 'path': is truncated: 4096 bytes, its ELF headers need 16384") rather
// than a SIGBUS when dlopen maps it.
// load_plugin(path, registry) dlopens the library (RTLD_NOW | RTLD_LOCAL), finds ganglion_plugin_v1,
// calls it with kPluginApiVersion and checks the api_version it returns. Then, and only then, it calls
// register_into(registry) with the plug-in's path as the origin of what it registers. Every failure is
// a ConfigError naming the path: the library cannot be opened (dlerror's reason), has no entry point,
// returns null, or was built for another API version ("plug-in 'P' was built for plug-in API version 7;
// this ganglion expects version 3", the number being kPluginApiVersion). Libraries are never unloaded
// (what they registered lives on). The registry records the library's canonical path
// (Registry::add_plugin_file); loading the same file into the same registry again checks it as above and
// registers nothing twice. plugin_file_key(path) is that recorded form: the canonical path where the file exists.
#pragma once

#include <filesystem>
#include <string>

#include "runtime/registry.h"

namespace ganglion::circuit {

struct PluginInfo {
  std::string path;
  std::string name;
  std::string plugin_version;
  std::string ganglion_version;
};

PluginInfo load_plugin(const std::filesystem::path& path, runtime::Registry& registry);
std::string plugin_file_key(const std::filesystem::path& path);

}  // namespace ganglion::circuit
