#pragma once
// Writing a security directory's files: whole or not at all, keys private
// from their first byte, one writer at a time.

#include <filesystem>
#include <string_view>

namespace smcpc::security::detail {

enum class FileMode {
  kPublic,  ///< 0644 less the umask
  kSecret,  ///< exactly 0600, whatever the umask
};

/// Writes `content` to a temporary file beside `path` (created with
/// O_CREAT|O_EXCL in its final mode, so a key never sits in a file others
/// can read), flushes it to disk, then renames it onto `path`. A reader sees
/// the old file or the whole new one. Throws std::runtime_error naming the
/// file and the failing call.
void write_file(const std::filesystem::path& path, std::string_view content, FileMode mode);

/// An exclusive flock on a directory, for as long as this object lives: two
/// writers of one directory would mix two CAs' files. The kernel drops the
/// lock when the process dies, so a crash leaves nothing stale behind.
class DirectoryLock {
 public:
  explicit DirectoryLock(const std::filesystem::path& dir);
  ~DirectoryLock();
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

  /// fsync on the directory: the renames into it reach the disk.
  void sync() const;

 private:
  std::filesystem::path dir_;
  int fd_ = -1;
};

}  // namespace smcpc::security::detail
