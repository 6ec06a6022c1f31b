#include "kernels/circuit/plugin_loader.h"

#include <dlfcn.h>
#include <elf.h>
#include <fcntl.h>
#include <link.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstring>
#include <system_error>

#include "runtime/file_descriptor.h"
#include "runtime/plugin_api.h"

namespace ganglion::circuit {

std::string plugin_file_key(const std::filesystem::path& path) {
  std::error_code ec;
  const std::filesystem::path canonical = std::filesystem::weakly_canonical(path, ec);
  return ec ? path.lexically_normal().string() : canonical.string();
}

namespace {

#if defined(__x86_64__)
constexpr std::uint16_t kHostMachine = EM_X86_64;
#elif defined(__aarch64__)
constexpr std::uint16_t kHostMachine = EM_AARCH64;
#elif defined(__arm__)
constexpr std::uint16_t kHostMachine = EM_ARM;
#elif defined(__i386__)
constexpr std::uint16_t kHostMachine = EM_386;
#else
#error "kHostMachine: add this architecture's ELF machine number"
#endif

// Refuses, before dlopen maps it, a file that is not a complete ELF shared object for this machine: dlopen
// maps the file's segments, and touching a segment that a truncated file does not hold is a SIGBUS.
void check_shared_object(const std::filesystem::path& path, const std::string& where) {
  const runtime::FileDescriptor fd(::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY));
  if (fd.get() < 0) throw ConfigError(where, "path", std::string("cannot be loaded: ") + std::strerror(errno));
  const auto refuse = [&](const std::string& what) { throw ConfigError(where, "path", what); };
  struct stat status {};
  if (::fstat(fd.get(), &status) != 0 || !S_ISREG(status.st_mode)) refuse("is not a regular file");
  const auto size = static_cast<std::uint64_t>(status.st_size);
  const auto read_at = [&](void* into, std::size_t n, std::uint64_t offset) {
    return offset <= size && n <= size - offset &&
           ::pread(fd.get(), into, n, static_cast<off_t>(offset)) == static_cast<ssize_t>(n);
  };
  ElfW(Ehdr) header{};
  if (!read_at(&header, sizeof header, 0) || std::memcmp(header.e_ident, ELFMAG, SELFMAG) != 0) {
    refuse("is not an ELF file (" + std::to_string(size) + " bytes, no ELF header)");
  }
  constexpr unsigned char host_class = sizeof(void*) == 8 ? ELFCLASS64 : ELFCLASS32;
  constexpr unsigned char host_data = std::endian::native == std::endian::little ? ELFDATA2LSB : ELFDATA2MSB;
  if (header.e_ident[EI_CLASS] != host_class || header.e_ident[EI_DATA] != host_data || header.e_machine != kHostMachine) {
    refuse("is an ELF file for another machine (class " + std::to_string(header.e_ident[EI_CLASS]) + ", machine " +
           std::to_string(header.e_machine) + "; this host is class " + std::to_string(host_class) + ", machine " +
           std::to_string(kHostMachine) + ")");
  }
  if (header.e_type != ET_DYN) refuse("is not an ELF shared object (ELF type " + std::to_string(header.e_type) + ")");
  if (header.e_phentsize != sizeof(ElfW(Phdr)) || header.e_phnum == 0) refuse("has no valid program headers");
  const std::uint64_t sections_end =
      static_cast<std::uint64_t>(header.e_shoff) + std::uint64_t{header.e_shnum} * header.e_shentsize;
  std::uint64_t needed = sections_end;
  for (std::uint16_t i = 0; i < header.e_phnum; ++i) {
    ElfW(Phdr) segment{};
    if (!read_at(&segment, sizeof segment, header.e_phoff + std::uint64_t{i} * sizeof segment)) {
      refuse("is truncated: " + std::to_string(size) + " bytes, its program headers end past it");
    }
    if (segment.p_type == PT_LOAD) needed = std::max<std::uint64_t>(needed, segment.p_offset + segment.p_filesz);
  }
  if (needed > size) {
    refuse("is truncated: " + std::to_string(size) + " bytes, its ELF headers need " + std::to_string(needed));
  }
}

}  // namespace

PluginInfo load_plugin(const std::filesystem::path& path, runtime::Registry& registry) {
  const std::string where = "plug-in '" + path.string() + "'";
  // dlopen searches the library path for names without '/'; a plug-in is always a file path.
  const std::string file = path.has_parent_path() ? path.string() : "./" + path.string();
  check_shared_object(file, where);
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
