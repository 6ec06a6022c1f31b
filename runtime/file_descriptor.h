// ganglion/runtime/file_descriptor.h — an owned POSIX file descriptor, closed when it goes out of scope.
//
// FileDescriptor(fd) takes ownership of `fd` (−1 for none); get() uses it, release() gives it back
// without closing. Move-only, so every descriptor is closed exactly once, on every path out of a
// function, including an exception.
#pragma once

#include <unistd.h>

#include <utility>

namespace ganglion::runtime {

class FileDescriptor {
 public:
  explicit FileDescriptor(int fd) : fd_(fd) {}
  ~FileDescriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  FileDescriptor(FileDescriptor&& other) noexcept : fd_(other.release()) {}
  FileDescriptor& operator=(FileDescriptor&& other) noexcept {
    std::swap(fd_, other.fd_);
    return *this;
  }
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  int get() const { return fd_; }
  int release() { return std::exchange(fd_, -1); }

 private:
  int fd_;
};

}  // namespace ganglion::runtime
