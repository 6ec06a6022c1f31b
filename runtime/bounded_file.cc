#include "runtime/bounded_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "runtime/file_descriptor.h"
#include "runtime/types.h"

namespace ganglion::runtime {
namespace {

[[noreturn]] void refuse(const std::filesystem::path& path, const FileBound& bound, const std::string& why) {
  throw ConfigError(path.string() + ": cannot read " + std::string(bound.kind) + ": " + why);
}

const char* type_name(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

template <class Buffer>
Buffer read_into(const std::filesystem::path& path, const FileBound& bound) {
  // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer.
  FileDescriptor fd(::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY));
  if (fd.get() < 0) refuse(path, bound, std::strerror(errno));
  struct stat status {};
  if (::fstat(fd.get(), &status) != 0) refuse(path, bound, std::strerror(errno));
  if (!S_ISREG(status.st_mode)) refuse(path, bound, std::string("is ") + type_name(status.st_mode) + ", not a regular file");
  const auto size = static_cast<std::uint64_t>(status.st_size);
  const std::string limit = "over the limit of " + std::to_string(bound.max_bytes) + " bytes";
  if (size > bound.max_bytes) refuse(path, bound, std::to_string(size) + " bytes, " + limit);
  // One byte more than fstat said, to see a file that grew since.
  Buffer buffer(static_cast<std::size_t>(size) + 1, {});
  std::size_t used = 0;
  while (true) {
    const ssize_t n = ::read(fd.get(), buffer.data() + used, buffer.size() - used);
    if (n < 0) {
      if (errno == EINTR) continue;
      refuse(path, bound, std::string("read failed: ") + std::strerror(errno));
    }
    if (n == 0) break;
    used += static_cast<std::size_t>(n);
    if (used > bound.max_bytes) refuse(path, bound, "it grew while read, " + limit);
    if (used == buffer.size()) buffer.resize(std::min<std::size_t>(buffer.size() * 2, bound.max_bytes + 1));
  }
  buffer.resize(used);
  return buffer;
}

}  // namespace

std::string read_bounded_file(const std::filesystem::path& path, const FileBound& bound) {
  return read_into<std::string>(path, bound);
}

std::vector<std::byte> read_bounded_bytes(const std::filesystem::path& path, const FileBound& bound) {
  return read_into<std::vector<std::byte>>(path, bound);
}

nlohmann::json parse_bounded_json(std::string_view text, const std::string& name, std::uint32_t max_depth) {
  const auto depth_check = [&](int depth, nlohmann::json::parse_event_t event, nlohmann::json&) {
    if ((event == nlohmann::json::parse_event_t::object_start || event == nlohmann::json::parse_event_t::array_start) &&
        depth >= static_cast<int>(max_depth)) {
      throw ConfigError(name + ": JSON nested deeper than " + std::to_string(max_depth) + " levels");
    }
    return true;
  };
  try {
    return nlohmann::json::parse(text.begin(), text.end(), depth_check);
  } catch (const nlohmann::json::parse_error& e) {
    throw ConfigError(name + ": " + json_error_text(e));  // "parse error at line 1, column 2: ..."
  }
}

std::string json_error_text(const nlohmann::json::exception& error) {
  const std::string what = error.what();
  const auto start = what.rfind("[json.exception.", 0) == 0 ? what.find("] ") : std::string::npos;
  return start == std::string::npos ? what : what.substr(start + 2);
}

nlohmann::json read_bounded_json(const std::filesystem::path& path, const FileBound& bound, std::uint32_t max_depth) {
  return parse_bounded_json(read_bounded_file(path, bound), path.string(), max_depth);
}

}  // namespace ganglion::runtime
