#include "kernels/circuit/plugin_loader.h"

#include <dlfcn.h>

#include <system_error>

#include "runtime/plugin_api.h"

namespace ganglion::circuit {

std::string plugin_file_key(const std::filesystem::path& path) {
  std::error_code ec;
  const std::filesystem::path canonical = std::filesystem::weakly_canonical(path, ec);
  return ec ? path.lexically_normal().string() : canonical.string();
}

PluginInfo load_plugin(const std::filesystem::path& path, runtime::Registry& registry) {
  const std::string where = "plug-in '" + path.string() + "'";
  // dlopen searches the library path for names without '/'; a plug-in is always a file path.
  const std::string file = path.has_parent_path() ? path.string() : "./" + path.string();
  void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* reason = dlerror();
    throw ConfigError(where, "path", std::string("cannot be loaded: ") + (reason != nullptr ? reason : "unknown reason"));
  }
  dlerror();
  void* symbol = dlsym(handle, runtime::kPluginEntrySymbol);
  if (symbol == nullptr) {
    throw ConfigError(where, runtime::kPluginEntrySymbol,
                      "is not exported: this is not a ganglion plug-in (declare the entry with GANGLION_PLUGIN_ENTRY)");
  }
  using Entry = const ganglion_plugin_info_v1* (*)(std::uint32_t);
  const auto entry = reinterpret_cast<Entry>(symbol);
  const ganglion_plugin_info_v1* info = entry(runtime::kPluginApiVersion);
  if (info == nullptr) throw ConfigError(where, runtime::kPluginEntrySymbol, "returned no plug-in description");
  if (info->api_version != runtime::kPluginApiVersion) {
    throw ConfigError(where, "api_version",
                      "was built for plug-in API version " + std::to_string(info->api_version) +
                          "; this ganglion expects version " + std::to_string(runtime::kPluginApiVersion) +
                          " (rebuild the plug-in against this ganglion)");
  }
  if (info->register_into == nullptr) throw ConfigError(where, "register_into", "is null");
  PluginInfo out{path.string(), info->name != nullptr ? info->name : "", info->plugin_version != nullptr ? info->plugin_version : "",
                 info->ganglion_version != nullptr ? info->ganglion_version : ""};
  const std::string key = plugin_file_key(path);
  if (registry.has_plugin_file(key)) return out;
  info->register_into(registry);
  registry.add_plugin_file(key);
  return out;
}

}  // namespace ganglion::circuit
