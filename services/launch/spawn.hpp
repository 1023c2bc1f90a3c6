#pragma once
// Starting one child process with fork + execve, so that it cannot outlive
// the launcher (Linux only).
//
// The child:
//  - gets SIGKILL when the thread that called spawn() ends, the launcher
//    killed with -9 included (PR_SET_PDEATHSIG). A launcher that died between
//    fork() and prctl() is caught by comparing getppid() with its pid;
//  - leads its own process group (pgid = pid): a terminal's Ctrl-C reaches
//    the launcher alone, which then stops the children in order, and a
//    child's descendants can be signalled with it;
//  - reads /dev/null, and writes its stdout and stderr into one pipe;
//  - starts with no signal blocked and every disposition at its default.

#include <sys/types.h>

#include <string>
#include <utility>
#include <vector>

#include "unique_fd.hpp"

namespace smcpc::launch {

struct SpawnedProcess {
  pid_t pid = -1;
  /// Read end of the child's stdout + stderr: non-blocking, close-on-exec.
  UniqueFd output;
  /// Readable once the process has ended; empty when the kernel has no
  /// pidfd_open (Linux < 5.3).
  UniqueFd pidfd;
  /// Non-zero when the program could not be executed (errno of execve, or
  /// ENOENT when not found in PATH): the process has then exited with 127.
  int exec_errno = 0;
};

/// Starts argv (argv[0]: a path when it contains '/', else searched in the
/// PATH of `environment`, "/usr/local/bin:/usr/bin:/bin" without one) with
/// exactly `environment` ("NAME=value" entries). Returns once the child has
/// executed the program or failed to. Throws std::system_error when the
/// pipes or the fork cannot be made. Async-signal-safe calls only between
/// fork and exec, so it may be called from a multi-threaded process.
SpawnedProcess spawn(const std::vector<std::string>& argv,
                     const std::vector<std::string>& environment);

/// `base` ("NAME=value" entries, null-terminated like environ) with
/// `overrides` applied: a name already there takes the new value in place,
/// a new name is appended.
std::vector<std::string> child_environment(
    const char* const* base, const std::vector<std::pair<std::string, std::string>>& overrides);

}  // namespace smcpc::launch
