#pragma once
// The process supervisor behind `smcpc launch` (Linux): starts the children
// of a topology, logs their output, restarts them by policy, and stops them
// in order, so that none outlives the launcher.
//
// One thread drives a Supervisor (it is not thread-safe), and it must be a
// thread that outlives the children, in practice the main thread: the
// children get SIGKILL when the thread that started them ends
// (PR_SET_PDEATHSIG, see spawn.hpp). SIGCHLD must not be ignored. Output is
// read only inside poll() and stop_all(): call poll() regularly, or a child
// that fills its pipe (64 KiB) blocks in write().
//
// Output: each child's stdout and stderr, line by line, to
// `<log_dir>/<name with '/' replaced by '_'>.log` (appended to across
// restarts and runs, with a "-- supervisor <UTC time>: ..." line at each
// start, restart, end and stop), and as "[name] line" to the console stream
// when one is given.
//
// Ends of a child:
//  - exit code 0, or a death by a signal that stop_all() sent: `exited`;
//  - otherwise (non-zero code, or any other signal, kill_child()'s included,
//    which injects faults) it has failed: under RestartPolicy::on_failure it
//    is `backing_off` and restarted after restart_delay_s() (poll() never
//    sleeps for it), up to max_restarts times, and then `failed` with a
//    gave_up event; under RestartPolicy::never it is `failed` at once.
// What a child leaves in its process group when it ends is killed with it
// (descendants of a `/bin/sh -c` script, say).

#include <sys/types.h>

#include <chrono>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "child_spec.hpp"

namespace smcpc::launch {

enum class ChildState {
  running,      ///< a process runs
  backing_off,  ///< ended with a failure, restarts when its back-off is over
  exited,       ///< ended cleanly (code 0, or stopped by stop_all), not restarted
  failed,       ///< ended with a failure and is not restarted
};
const char* to_string(ChildState state);

struct ChildStatus {
  std::string name;
  ChildState state = ChildState::running;
  pid_t pid = -1;                ///< the running process; -1 when none
  std::optional<int> exit_code;  ///< of the last process, when it exited
  std::optional<int> signal;     ///< that killed the last process
  int restarts = 0;              ///< [restarts] done so far
  std::filesystem::path log_file;
  std::uint64_t log_write_errors = 0;
};

/// What poll() and stop_all() report, in the order it happened.
struct Event {
  enum Kind {
    started,    ///< start() ran the process `pid`
    exited,     ///< the process `pid` exited with `exit_code`
    killed,     ///< the process `pid` was killed by `signal`
    restarted,  ///< restart number `attempt` (1-based) runs as `pid`
    gave_up,    ///< failed after `attempt` restarts: no more (on_failure only)
  };
  Kind kind = started;
  std::string name;
  pid_t pid = -1;
  int exit_code = 0;  ///< exited
  int signal = 0;     ///< killed
  int attempt = 0;    ///< restarted, gave_up
  /// Why, when there is more to say: "cannot execute \"x\": No such file
  /// or directory", "did not stop within 300 ms".
  std::string detail;
};
/// One line for a log: "\"plant\" exited with code 1 (pid 4321)".
std::string to_string(const Event& event);

class Supervisor {
 public:
  using Clock = std::chrono::steady_clock;

  /// Creates `log_dir` when missing (throws std::filesystem::filesystem_error
  /// when it cannot). `console` may be null; it must outlive the Supervisor.
  explicit Supervisor(std::filesystem::path log_dir, std::ostream* console = nullptr);
  /// SIGKILLs and reaps whatever still runs (call stop_all() first for a
  /// graceful stop).
  ~Supervisor();
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;
  Supervisor(Supervisor&&) = delete;
  Supervisor& operator=(Supervisor&&) = delete;

  /// Validates `spec` (validate()), opens its log file and runs it; the
  /// started event comes with the next poll(). Returns the pid. A program
  /// that cannot be executed is not an error here: the process exits with
  /// 127 and the reason goes to the log file and the event's detail.
  /// Throws std::invalid_argument for an invalid spec or a name (or log file
  /// name) already used, std::system_error when the log file, the pipes or
  /// the fork cannot be made.
  pid_t start(const ChildSpec& spec);

  /// Reads the children's output, reaps those that ended, and starts the
  /// restarts that are due. Returns as soon as there are events, or after
  /// `max_wait` without any (0: only what is ready now). Never blocks longer
  /// than `max_wait`; does not throw except std::bad_alloc.
  std::vector<Event> poll(std::chrono::milliseconds max_wait);

  /// Stops every child: groups by ascending stop_order, each group sent
  /// `signal` (to each child's process group) and given up to `grace` to
  /// end, then SIGKILL. Pending restarts are cancelled (those children stay
  /// `failed`) and none starts meanwhile. Output is read to the end. Returns
  /// the events meanwhile. Bounded: at most (grace + 2 s) per group, the
  /// 2 s only when a process survives SIGKILL for a while (uninterruptible
  /// sleep); all children are reaped when it returns, except such a one.
  std::vector<Event> stop_all(std::chrono::milliseconds grace, int signal = SIGTERM);

  /// Sends `signal` to the process of child `name` (not its group): fault
  /// injection; its death counts as a failure. False when the child has no
  /// running process. Throws std::invalid_argument for an unknown name.
  bool kill_child(const std::string& name, int signal);

  /// Throws std::invalid_argument for an unknown name, listing the known.
  ChildStatus status(const std::string& name) const;
  /// Every child, in the order started.
  std::vector<ChildStatus> statuses() const;
  /// No child running or backing off (true with no children).
  bool all_exited() const;
  bool any_failed() const;
  const std::filesystem::path& log_dir() const { return log_dir_; }

 private:
  struct Child;

  Child& find(const std::string& name) const;
  ChildStatus status_of(const Child& child) const;
  void run(Child& child, const std::string& what);
  void wait_for_io(Clock::time_point until);
  void read_output(Child& child);
  void reap(std::vector<Event>& events);
  void ended(Child& child, std::optional<int> wait_status, std::vector<Event>& events);
  void after_failure(Child& child, std::vector<Event>& events);
  void start_due_restarts(std::vector<Event>& events);
  Clock::time_point next_restart() const;
  bool any_running() const;

  std::filesystem::path log_dir_;
  std::ostream* console_;
  std::vector<std::unique_ptr<Child>> children_;
  std::vector<Event> pending_;
  bool stopping_ = false;
  bool have_pidfds_ = true;
};

/// Stops every child of `supervisor` with a short grace when it goes out of
/// scope, so that an exception in the launcher leaves no orphan behind. A
/// failure while stopping is printed to stderr (a destructor cannot throw).
class StopGuard {
 public:
  explicit StopGuard(Supervisor& supervisor,
                     std::chrono::milliseconds grace = std::chrono::milliseconds(1000))
      : supervisor_(supervisor), grace_(grace) {}
  ~StopGuard();
  StopGuard(const StopGuard&) = delete;
  StopGuard& operator=(const StopGuard&) = delete;

 private:
  Supervisor& supervisor_;
  std::chrono::milliseconds grace_;
};

}  // namespace smcpc::launch
