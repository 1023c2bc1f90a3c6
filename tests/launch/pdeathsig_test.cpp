// Children die with their launcher even when it is killed with -9
// (PR_SET_PDEATHSIG): an intermediate process plays the launcher, this test
// process is the subreaper that inherits (and reaps) its orphan.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <exception>
#include <sstream>
#include <string>

#include "supervisor.hpp"
#include "test_support.hpp"

namespace smcpc::launch::test {
namespace {

using PdeathsigTest = LogDirTest;

// The parent pid of `pid` (field 4 of /proc/<pid>/stat), or -1.
pid_t parent_of(pid_t pid) {
  const std::string stat = read_text("/proc/" + std::to_string(pid) + "/stat");
  const auto paren = stat.rfind(')');
  if (paren == std::string::npos) return -1;
  std::istringstream rest(stat.substr(paren + 1));
  char state = 0;
  pid_t ppid = -1;
  rest >> state >> ppid;
  return ppid;
}

// Restores "not a subreaper" however the test ends.
class Subreaper {
 public:
  Subreaper() { ok_ = ::prctl(PR_SET_CHILD_SUBREAPER, 1) == 0; }
  Subreaper(const Subreaper&) = delete;
  Subreaper& operator=(const Subreaper&) = delete;
  ~Subreaper() { ::prctl(PR_SET_CHILD_SUBREAPER, 0); }
  bool ok() const { return ok_; }

 private:
  bool ok_ = false;
};

// The intermediate launcher: a Supervisor with one `sleep 30` child, whose
// pid goes to `out`; then it supervises until killed. Never returns.
[[noreturn]] void run_launcher(const std::filesystem::path& dir, int out) {
  try {
    Supervisor sv(dir);
    const pid_t pid = sv.start(ChildSpec{"sleeper", {"sleep", "30"}, {}, {}, 0});
    if (::write(out, &pid, sizeof pid) != static_cast<ssize_t>(sizeof pid)) ::_exit(2);
    for (;;) sv.poll(std::chrono::milliseconds(1000));
  } catch (const std::exception& e) {
    const std::string msg = std::string("launcher: ") + e.what() + "\n";
    [[maybe_unused]] const auto n = ::write(STDERR_FILENO, msg.data(), msg.size());
  }
  ::_exit(3);
}

TEST_F(PdeathsigTest, ChildDiesWhenItsLauncherIsKilledWithSigkill) {
  const Subreaper subreaper;
  ASSERT_TRUE(subreaper.ok()) << "prctl(PR_SET_CHILD_SUBREAPER) failed";
  std::filesystem::create_directories(dir_);
  int fds[2];
  ASSERT_EQ(::pipe2(fds, O_CLOEXEC), 0);
  const pid_t launcher = ::fork();
  ASSERT_GE(launcher, 0);
  if (launcher == 0) {
    ::close(fds[0]);
    run_launcher(dir_, fds[1]);
  }
  ::close(fds[1]);

  pid_t child = -1;
  pollfd pfd{fds[0], POLLIN, 0};
  const bool ready = ::poll(&pfd, 1, 10'000) == 1 &&
                     ::read(fds[0], &child, sizeof child) == static_cast<ssize_t>(sizeof child);
  ::close(fds[0]);
  if (!ready || child <= 0) {
    ::kill(launcher, SIGKILL);
    ::waitpid(launcher, nullptr, 0);
    FAIL() << "the launcher did not report its child within 10 s";
  }
  EXPECT_EQ(parent_of(child), launcher);
  EXPECT_FALSE(gone(child));

  ASSERT_EQ(::kill(launcher, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(launcher, &status, 0), launcher);
  ASSERT_TRUE(WIFSIGNALED(status));

  // The orphan is ours now (subreaper): reap it, and see what killed it.
  const auto end = Clock::now() + 2s;
  pid_t reaped = 0;
  while (reaped == 0 && Clock::now() < end) {
    reaped = ::waitpid(child, &status, WNOHANG);
    if (reaped == 0) ::usleep(10'000);
  }
  if (reaped != child) {
    ::kill(child, SIGKILL);
    ::waitpid(child, nullptr, 0);
    FAIL() << "pid " << child << " outlived its launcher by 2 s";
  }
  EXPECT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGKILL);
  EXPECT_TRUE(gone(child));
}

}  // namespace
}  // namespace smcpc::launch::test
