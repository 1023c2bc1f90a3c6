#include "files.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>

namespace smcpc::security::detail {

namespace {

[[noreturn]] void throw_errno(const std::string& what, const std::filesystem::path& path,
                              int error) {
  throw std::runtime_error(what + " " + path.string() + ": " + std::strerror(error));
}

// Closes the descriptor on every path out of write_file, and removes the
// temporary file unless it was renamed into place.
class TempFile {
 public:
  TempFile(std::filesystem::path path, FileMode mode) : path_(std::move(path)) {
    // A temporary left by a writer that died is ours to replace: the
    // directory lock says no live writer owns it.
    if (::unlink(path_.c_str()) != 0 && errno != ENOENT) throw_errno("unlink", path_, errno);
    const mode_t bits = mode == FileMode::kSecret ? 0600 : 0644;
    fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, bits);
    if (fd_ < 0) throw_errno("open", path_, errno);
    // open() applies the umask, which could leave a key 0400 (or anything
    // below 0600); the layout promises exactly 0600, whoever wrote it.
    if (mode == FileMode::kSecret && ::fchmod(fd_, 0600) != 0) {
      const int error = errno;
      ::close(fd_);
      ::unlink(path_.c_str());
      throw_errno("fchmod", path_, error);
    }
  }
  ~TempFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!renamed_) ::unlink(path_.c_str());
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;

  void write(std::string_view content) {
    while (!content.empty()) {
      const ssize_t n = ::write(fd_, content.data(), content.size());
      if (n < 0) {
        if (errno == EINTR) continue;
        throw_errno("write", path_, errno);
      }
      content.remove_prefix(static_cast<std::size_t>(n));
    }
    if (::fsync(fd_) != 0) throw_errno("fsync", path_, errno);
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) throw_errno("close", path_, errno);
  }

  void rename_to(const std::filesystem::path& target) {
    if (::rename(path_.c_str(), target.c_str()) != 0) throw_errno("rename to", target, errno);
    renamed_ = true;
  }

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  bool renamed_ = false;
};

}  // namespace

void write_file(const std::filesystem::path& path, std::string_view content, FileMode mode) {
  // Hidden, beside the target: rename(2) is atomic only within one file system.
  std::string name = ".";
  name += path.filename().string();
  name += ".tmp";
  TempFile temp(path.parent_path() / name, mode);
  temp.write(content);
  temp.rename_to(path);
}

DirectoryLock::DirectoryLock(const std::filesystem::path& dir) : dir_(dir) {
  fd_ = ::open(dir_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd_ < 0) throw_errno("open", dir_, errno);
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    ::close(fd_);
    if (error == EWOULDBLOCK) {
      throw std::runtime_error("another process is writing the security directory " +
                               dir_.string());
    }
    throw_errno("flock", dir_, error);
  }
}

DirectoryLock::~DirectoryLock() {
  ::close(fd_);
}

void DirectoryLock::sync() const {
  if (::fsync(fd_) != 0) throw_errno("fsync", dir_, errno);
}

}  // namespace smcpc::security::detail
