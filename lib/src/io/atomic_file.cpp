#include "dissel/io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "dissel/core/error.h"

namespace dissel {
namespace {

[[noreturn]] void fail_write(const std::string& path, int error) {
  throw InputError(path, "", "a writable file", std::strerror(error));
}

[[noreturn]] void fail_read(const std::string& path, const std::string& why) {
  throw InputError(path, "", "a readable file", why);
}

// Closes the descriptor when the scope is left, whatever the route.
class FileDescriptor {
 public:
  explicit FileDescriptor(int fd) : fd_(fd) {}
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  ~FileDescriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  int get() const { return fd_; }
  // Closes now and reports the error, since close() is where some file systems (NFS)
  // report a failed write.
  int close() {
    const int result = ::close(fd_);
    fd_ = -1;
    return result == 0 ? 0 : errno;
  }

 private:
  int fd_;
};

// Writes the temporary file completely; returns 0 or the errno of the failing call.
int write_all(const std::string& temp, std::string_view content) {
  FileDescriptor fd(::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666));
  if (fd.get() < 0) return errno;
  const char* data = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd.get(), data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  // Without fsync a crash after the rename could leave an empty file under the new name.
  if (::fsync(fd.get()) != 0) return errno;
  return fd.close();
}

std::string parent_folder(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

}  // namespace

void write_file_atomic(const std::string& path, std::string_view content) {
  const std::string temp = path + ".tmp-" + std::to_string(static_cast<long>(::getpid()));
  if (const int error = write_all(temp, content); error != 0) {
    ::unlink(temp.c_str());
    fail_write(path, error);
  }
  if (::rename(temp.c_str(), path.c_str()) != 0) {
    const int error = errno;
    ::unlink(temp.c_str());
    fail_write(path, error);
  }
  // Persist the rename itself; a failure here does not make the content wrong, so it is
  // not reported.
  const int dir = ::open(parent_folder(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

std::string read_file(const std::string& path) {
  FileDescriptor fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
  if (fd.get() < 0) fail_read(path, std::strerror(errno));
  struct stat info;
  if (::fstat(fd.get(), &info) != 0) fail_read(path, std::strerror(errno));
  if (!S_ISREG(info.st_mode)) {
    fail_read(path, S_ISDIR(info.st_mode) ? "a directory" : "not a regular file");
  }
  std::string bytes;
  bytes.reserve(static_cast<std::size_t>(info.st_size));
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd.get(), buffer, sizeof buffer);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail_read(path, std::strerror(errno));
    }
    if (n == 0) break;
    bytes.append(buffer, static_cast<std::size_t>(n));
  }
  return bytes;
}

}  // namespace dissel
