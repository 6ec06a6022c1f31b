// ganglion/kernels/circuit/plugin_loader.h — loads plug-ins (runtime/plugin_api.h) into a Registry.
//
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
