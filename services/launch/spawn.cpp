#include "spawn.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <string_view>
#include <system_error>

namespace smcpc::launch {

namespace {

constexpr std::string_view default_path = "/usr/local/bin:/usr/bin:/bin";
/// Exit code of a child whose launcher died before prctl() took effect.
constexpr int parent_gone_exit = 125;
constexpr int exec_failed_exit = 127;

[[noreturn]] void throw_errno(const std::string& what) {
  throw std::system_error(errno, std::generic_category(), what);
}

// A descriptor above 0..2, so that the dup2() onto stdio in the child never
// meets itself (a launcher started with a closed stdin or stdout).
UniqueFd above_stdio(UniqueFd fd) {
  if (fd.get() > 2) return fd;
  const int moved = ::fcntl(fd.get(), F_DUPFD_CLOEXEC, 3);
  if (moved < 0) throw_errno("fcntl(F_DUPFD_CLOEXEC)");
  return UniqueFd(moved);
}

struct Pipe {
  UniqueFd read;
  UniqueFd write;
};

Pipe make_pipe(const char* what) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw_errno(std::string("pipe2 (") + what + ")");
  Pipe p{UniqueFd(fds[0]), UniqueFd(fds[1])};
  p.read = above_stdio(std::move(p.read));
  p.write = above_stdio(std::move(p.write));
  return p;
}

// The files execve() tries, in order (execvp's rules: a name with '/' is a
// path; an empty PATH entry is the current directory).
std::vector<std::string> candidates(const std::string& program,
                                    const std::vector<std::string>& environment) {
  if (program.find('/') != std::string::npos) return {program};
  std::string_view path = default_path;
  for (const auto& entry : environment) {
    if (entry.rfind("PATH=", 0) == 0) path = std::string_view(entry).substr(5);
  }
  std::vector<std::string> files;
  for (;;) {
    const auto colon = path.find(':');
    const auto dir = path.substr(0, colon);
    files.push_back((dir.empty() ? std::string(".") : std::string(dir)) + "/" + program);
    if (colon == std::string_view::npos) break;
    path.remove_prefix(colon + 1);
  }
  return files;
}

std::vector<char*> c_strings(std::vector<std::string>& strings) {
  std::vector<char*> out;
  out.reserve(strings.size() + 1);
  for (auto& s : strings) out.push_back(s.data());
  out.push_back(nullptr);
  return out;
}

void write_errno(int fd, int err) {
  // One int into an empty pipe: atomic, never partial.
  while (::write(fd, &err, sizeof err) < 0 && errno == EINTR) {
  }
}

// Between fork and exec: async-signal-safe calls only.
[[noreturn]] void exec_child(pid_t launcher, int out_fd, int null_fd, int error_fd,
                             char* const* argv, char* const* envp,
                             const std::vector<char*>& files) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != launcher) ::_exit(parent_gone_exit);
  ::setpgid(0, 0);

  // Default dispositions first, then unblock: a signal sent before exec
  // takes its default action instead of running a handler of the launcher.
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  for (int sig = 1; sig < NSIG; ++sig) {
    if (sig != SIGKILL && sig != SIGSTOP) ::sigaction(sig, &dfl, nullptr);
  }
  sigset_t none;
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);

  if (::dup2(null_fd, STDIN_FILENO) < 0 || ::dup2(out_fd, STDOUT_FILENO) < 0 ||
      ::dup2(out_fd, STDERR_FILENO) < 0) {
    write_errno(error_fd, errno);
    ::_exit(exec_failed_exit);
  }

  int err = ENOENT;
  bool denied = false;
  for (char* file : files) {
    if (file == nullptr) break;
    ::execve(file, argv, envp);
    err = errno;
    if (err == EACCES) {
      denied = true;
    } else if (err != ENOENT && err != ENOTDIR) {
      break;  // found but not executable for another reason: report that
    }
  }
  if (denied && (err == ENOENT || err == ENOTDIR)) err = EACCES;
  write_errno(error_fd, err);
  ::_exit(exec_failed_exit);
}

// glibc 2.36's <sys/pidfd.h> lacks extern "C": the system call itself.
int pidfd_open(pid_t pid) {
  return static_cast<int>(::syscall(SYS_pidfd_open, pid, 0));
}

// Blocks every signal for the lifetime of the object (this thread).
class BlockSignals {
 public:
  BlockSignals() {
    sigset_t all;
    sigfillset(&all);
    ::pthread_sigmask(SIG_SETMASK, &all, &saved_);
  }
  BlockSignals(const BlockSignals&) = delete;
  BlockSignals& operator=(const BlockSignals&) = delete;
  ~BlockSignals() { ::pthread_sigmask(SIG_SETMASK, &saved_, nullptr); }

 private:
  sigset_t saved_{};
};

}  // namespace

SpawnedProcess spawn(const std::vector<std::string>& argv,
                     const std::vector<std::string>& environment) {
  // Everything the child needs is allocated before fork.
  std::vector<std::string> args = argv;
  std::vector<std::string> env = environment;
  std::vector<std::string> files = candidates(argv.at(0), environment);
  const auto c_args = c_strings(args);
  const auto c_env = c_strings(env);
  const auto c_files = c_strings(files);

  Pipe output = make_pipe("child output");
  Pipe error = make_pipe("exec status");
  UniqueFd null_fd(::open("/dev/null", O_RDONLY | O_CLOEXEC));
  if (!null_fd) throw_errno("open /dev/null");
  null_fd = above_stdio(std::move(null_fd));
  if (::fcntl(output.read.get(), F_SETFL, O_NONBLOCK) != 0) throw_errno("fcntl(O_NONBLOCK)");

  const pid_t launcher = ::getpid();
  pid_t pid = -1;
  {
    const BlockSignals blocked;
    pid = ::fork();
    if (pid == 0) {
      exec_child(launcher, output.write.get(), null_fd.get(), error.write.get(), c_args.data(),
                 c_env.data(), c_files);
    }
  }
  if (pid < 0) throw_errno("fork for \"" + argv.front() + "\"");

  SpawnedProcess child;
  child.pid = pid;
  child.pidfd.reset(pidfd_open(pid));  // before anything can reap it
  // Also from this side, so that the group exists when spawn() returns.
  // EACCES: the child has already executed (and set it itself).
  ::setpgid(pid, pid);
  output.write.reset();
  error.write.reset();
  child.output = std::move(output.read);

  // EOF when execve succeeded (close-on-exec), an errno when it failed.
  int err = 0;
  ssize_t n = -1;
  do {
    n = ::read(error.read.get(), &err, sizeof err);
  } while (n < 0 && errno == EINTR);
  if (n == static_cast<ssize_t>(sizeof err)) child.exec_errno = err;
  return child;
}

std::vector<std::string> child_environment(
    const char* const* base, const std::vector<std::pair<std::string, std::string>>& overrides) {
  std::vector<std::string> env;
  for (const char* const* e = base; e != nullptr && *e != nullptr; ++e) env.emplace_back(*e);
  for (const auto& [key, value] : overrides) {
    const std::string prefix = key + "=";
    bool replaced = false;
    for (auto& entry : env) {
      if (entry.rfind(prefix, 0) == 0) {
        entry = prefix + value;
        replaced = true;
      }
    }
    if (!replaced) env.push_back(prefix + value);
  }
  return env;
}

}  // namespace smcpc::launch
