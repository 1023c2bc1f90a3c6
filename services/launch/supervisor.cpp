#include "supervisor.hpp"

#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "child_log.hpp"
#include "spawn.hpp"
#include "unique_fd.hpp"

extern char** environ;  // POSIX: the application declares it

namespace smcpc::launch {

namespace {

using std::chrono::milliseconds;

/// Without pidfds an exit is noticed by polling at this interval.
constexpr milliseconds reap_interval{20};
/// How long a SIGKILLed process may take to be reaped before stop_all()
/// gives up on it (a process in uninterruptible sleep).
constexpr milliseconds kill_wait{2000};
/// Most output read from one child per wake-up, so that a chatty child
/// cannot starve the others [bytes] (16 reads of 64 KiB).
constexpr int reads_per_wake = 16;

std::string signal_name(int sig) {
  if (const char* abbrev = ::sigabbrev_np(sig)) return "SIG" + std::string(abbrev);
  return "signal " + std::to_string(sig);
}

std::string describe_signal(int sig) {
  return "signal " + std::to_string(sig) + " (" + signal_name(sig) + ")";
}

std::string in_quotes(const std::string& s) {
  return "\"" + s + "\"";
}

}  // namespace

const char* to_string(ChildState state) {
  switch (state) {
    case ChildState::running:
      return "running";
    case ChildState::backing_off:
      return "backing_off";
    case ChildState::exited:
      return "exited";
    case ChildState::failed:
      return "failed";
  }
  return "?";
}

std::string to_string(const Event& event) {
  std::string s = in_quotes(event.name);
  switch (event.kind) {
    case Event::started:
      s += " started, pid " + std::to_string(event.pid);
      break;
    case Event::exited:
      s += " pid " + std::to_string(event.pid) + " exited with code " +
           std::to_string(event.exit_code);
      break;
    case Event::killed:
      s += " pid " + std::to_string(event.pid) + " killed by " + describe_signal(event.signal);
      break;
    case Event::restarted:
      s += " restarted (attempt " + std::to_string(event.attempt) + "), pid " +
           std::to_string(event.pid);
      break;
    case Event::gave_up:
      s += " failed, not restarted after " + std::to_string(event.attempt) + " restarts";
      break;
  }
  if (!event.detail.empty()) s += ": " + event.detail;
  return s;
}

struct Supervisor::Child {
  Child(ChildSpec s, ChildLog l) : spec(std::move(s)), log(std::move(l)) {}

  ChildSpec spec;
  ChildLog log;
  ChildState state = ChildState::running;
  pid_t pid = -1;
  UniqueFd output;
  UniqueFd pidfd;
  std::optional<int> exit_code;
  std::optional<int> signal;
  int restarts = 0;
  bool stop_sent = false;  ///< stop_all() signalled the current process
  std::string detail;      ///< for the end event of the current process
  Clock::time_point restart_at{};
};

Supervisor::Supervisor(std::filesystem::path log_dir, std::ostream* console)
    : log_dir_(std::move(log_dir)), console_(console) {
  std::filesystem::create_directories(log_dir_);
}

Supervisor::~Supervisor() {
  if (!any_running()) return;
  try {
    stop_all(milliseconds(0), SIGKILL);
  } catch (const std::exception& e) {
    std::cerr << "smcpc launch: killing the remaining children failed: " << e.what() << '\n';
  }
}

pid_t Supervisor::start(const ChildSpec& spec) {
  validate(spec);
  const std::string file = log_file_name(spec.name);
  for (const auto& c : children_) {
    if (c->spec.name == spec.name) {
      throw std::invalid_argument("child " + in_quotes(spec.name) + " was already started");
    }
    if (log_file_name(c->spec.name) == file) {
      throw std::invalid_argument("children " + in_quotes(spec.name) + " and " +
                                  in_quotes(c->spec.name) + " would share the log file " + file);
    }
  }
  auto child = std::make_unique<Child>(spec, ChildLog(log_dir_ / file, spec.name, console_));
  run(*child, "start");
  children_.push_back(std::move(child));
  const Child& c = *children_.back();
  pending_.push_back(Event{Event::started, c.spec.name, c.pid, 0, 0, 0, {}});
  return c.pid;
}

void Supervisor::run(Child& c, const std::string& what) {
  auto process = spawn(c.spec.argv, child_environment(environ, c.spec.env));
  c.pid = process.pid;
  c.output = std::move(process.output);
  c.pidfd = std::move(process.pidfd);
  if (!c.pidfd) have_pidfds_ = false;
  c.state = ChildState::running;
  c.stop_sent = false;
  c.detail.clear();
  c.log.note(what + ", pid " + std::to_string(c.pid) + ": " + quoted_command_line(c.spec.argv));
  if (process.exec_errno != 0) {
    c.detail = "cannot execute " + in_quotes(c.spec.argv.front()) + ": " +
               std::generic_category().message(process.exec_errno);
    c.log.note(c.detail);
  }
}

std::vector<Event> Supervisor::poll(milliseconds max_wait) {
  auto events = std::exchange(pending_, {});
  const auto wait = std::clamp<milliseconds>(max_wait, milliseconds(0), std::chrono::hours(24));
  const auto deadline = Clock::now() + wait;
  for (bool first = true;; first = false) {
    // The first pass takes only what is ready; later ones sleep until
    // output, an exit, a restart that is due, or the deadline.
    wait_for_io(first ? Clock::now() : std::min(deadline, next_restart()));
    reap(events);
    start_due_restarts(events);
    if (!events.empty() || Clock::now() >= deadline) return events;
  }
}

void Supervisor::wait_for_io(Clock::time_point until) {
  std::vector<pollfd> fds;
  std::vector<Child*> readers;  // null for a pidfd
  for (const auto& c : children_) {
    if (c->output) {
      fds.push_back(pollfd{c->output.get(), POLLIN, 0});
      readers.push_back(c.get());
    }
    if (c->state == ChildState::running && c->pidfd) {
      fds.push_back(pollfd{c->pidfd.get(), POLLIN, 0});
      readers.push_back(nullptr);
    }
  }
  auto timeout = std::max(until - Clock::now(), Clock::duration::zero());
  if (!have_pidfds_ && any_running()) timeout = std::min<Clock::duration>(timeout, reap_interval);
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count();
  const timespec ts{static_cast<time_t>(ns / 1'000'000'000), static_cast<long>(ns % 1'000'000'000)};
  if (::ppoll(fds.data(), fds.size(), &ts, nullptr) <= 0) return;  // timeout, or EINTR
  for (std::size_t i = 0; i < fds.size(); ++i) {
    if (readers[i] != nullptr && fds[i].revents != 0) read_output(*readers[i]);
  }
}

void Supervisor::read_output(Child& c) {
  char buffer[64 * 1024];
  for (int i = 0; i < reads_per_wake && c.output; ++i) {
    const ssize_t n = ::read(c.output.get(), buffer, sizeof buffer);
    if (n > 0) {
      c.log.output(std::string_view(buffer, static_cast<std::size_t>(n)));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return;
    if (n < 0) c.log.note("reading the output failed: " + std::generic_category().message(errno));
    c.output.reset();  // EOF, or an error: nothing more will come
    c.log.end_of_output();
  }
}

void Supervisor::reap(std::vector<Event>& events) {
  for (const auto& child : children_) {
    Child& c = *child;
    if (c.state != ChildState::running || c.pid < 0) continue;
    siginfo_t info{};
    // WNOWAIT: the pid stays a zombie, so it cannot be reused while its
    // process group is killed below.
    if (::waitid(P_PID, static_cast<id_t>(c.pid), &info, WEXITED | WNOHANG | WNOWAIT) != 0) {
      if (errno == EINTR) continue;
      c.detail = "cannot wait for pid " + std::to_string(c.pid) + ": " +
                 std::generic_category().message(errno) + " (SIGCHLD ignored, or reaped elsewhere)";
      ended(c, std::nullopt, events);
      continue;
    }
    if (info.si_pid == 0) continue;  // still running
    ::kill(-c.pid, SIGKILL);         // what it left in its process group
    int status = 0;
    while (::waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
    }
    ended(c, status, events);
  }
}

void Supervisor::ended(Child& c, std::optional<int> wait_status, std::vector<Event>& events) {
  // The process is gone: what it wrote is in the pipe, read it to the end.
  if (c.output) read_output(c);
  c.output.reset();
  c.pidfd.reset();
  c.log.end_of_output();

  Event e{Event::exited, c.spec.name, c.pid, 0, 0, 0, c.detail};
  bool failure = true;
  if (wait_status && WIFSIGNALED(*wait_status)) {
    e.kind = Event::killed;
    e.signal = WTERMSIG(*wait_status);
    c.signal = e.signal;
    c.exit_code.reset();
    failure = !c.stop_sent;
    c.log.note("pid " + std::to_string(c.pid) + " killed by " + describe_signal(e.signal));
  } else {
    e.exit_code = wait_status ? WEXITSTATUS(*wait_status) : -1;
    c.exit_code = e.exit_code;
    c.signal.reset();
    failure = e.exit_code != 0;
    c.log.note("pid " + std::to_string(c.pid) + " exited with code " + std::to_string(e.exit_code));
  }
  c.pid = -1;
  events.push_back(std::move(e));
  if (failure) {
    after_failure(c, events);
  } else {
    c.state = ChildState::exited;
  }
}

void Supervisor::after_failure(Child& c, std::vector<Event>& events) {
  const auto& policy = c.spec.restart;
  if (stopping_) {
    c.state = ChildState::failed;
    return;
  }
  if (policy.kind == RestartPolicy::on_failure && c.restarts < policy.max_restarts) {
    const double delay_s = restart_delay_s(policy, c.restarts + 1);
    c.state = ChildState::backing_off;
    c.restart_at = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(delay_s));
    std::ostringstream note;
    note << "restart " << c.restarts + 1 << " of " << policy.max_restarts << " in " << delay_s
         << " s";
    c.log.note(note.str());
    return;
  }
  c.state = ChildState::failed;
  if (policy.kind == RestartPolicy::on_failure) {
    c.log.note("failed, not restarted after " + std::to_string(c.restarts) + " restarts");
    events.push_back(Event{Event::gave_up, c.spec.name, -1, 0, 0, c.restarts,
                           "max_restarts is " + std::to_string(policy.max_restarts)});
  } else {
    c.log.note("failed, not restarted (restart policy: never)");
  }
}

void Supervisor::start_due_restarts(std::vector<Event>& events) {
  if (stopping_) return;
  const auto now = Clock::now();
  for (const auto& child : children_) {
    Child& c = *child;
    if (c.state != ChildState::backing_off || c.restart_at > now) continue;
    ++c.restarts;
    const std::string what = "restart " + std::to_string(c.restarts) + " of " +
                             std::to_string(c.spec.restart.max_restarts);
    try {
      run(c, what);
    } catch (const std::system_error& e) {
      // No process (fork or pipe failed): this attempt failed like a crash.
      c.log.note(what + " failed: " + e.what());
      c.pid = -1;
      after_failure(c, events);
      continue;
    }
    events.push_back(Event{Event::restarted, c.spec.name, c.pid, 0, 0, c.restarts, {}});
  }
}

Supervisor::Clock::time_point Supervisor::next_restart() const {
  auto next = Clock::time_point::max();
  for (const auto& c : children_) {
    if (c->state == ChildState::backing_off) next = std::min(next, c->restart_at);
  }
  return next;
}

bool Supervisor::any_running() const {
  return std::any_of(children_.begin(), children_.end(),
                     [](const auto& c) { return c->state == ChildState::running; });
}

std::vector<Event> Supervisor::stop_all(milliseconds grace, int signal) {
  auto events = std::exchange(pending_, {});
  grace = std::max(grace, milliseconds(0));
  stopping_ = true;
  for (const auto& c : children_) {
    if (c->state == ChildState::backing_off) {
      c->state = ChildState::failed;
      c->log.note("stopping: the pending restart is cancelled");
    }
  }
  std::vector<int> orders;
  for (const auto& c : children_) {
    if (c->state == ChildState::running) orders.push_back(c->spec.stop_order);
  }
  std::sort(orders.begin(), orders.end());
  orders.erase(std::unique(orders.begin(), orders.end()), orders.end());

  const auto group_running = [this](int order) {
    return std::any_of(children_.begin(), children_.end(), [order](const auto& c) {
      return c->state == ChildState::running && c->spec.stop_order == order;
    });
  };
  const auto wait_group = [&](int order, Clock::time_point until) {
    reap(events);
    while (group_running(order) && Clock::now() < until) {
      wait_for_io(until);
      reap(events);
    }
  };
  const auto signal_group = [this](int order, int sig, const std::string& why) {
    for (const auto& c : children_) {
      if (c->state != ChildState::running || c->spec.stop_order != order) continue;
      c->stop_sent = true;
      if (!why.empty()) c->detail = why;
      ::kill(-c->pid, sig);
      if (sig != SIGKILL) ::kill(-c->pid, SIGCONT);  // a stopped process acts on it at once
      c->log.note("stopping: " + describe_signal(sig) + " to process group " +
                  std::to_string(c->pid) + (why.empty() ? "" : " (" + why + ")"));
    }
  };

  for (const int order : orders) {
    signal_group(order, signal, "");
    wait_group(order, Clock::now() + grace);
    if (!group_running(order)) continue;
    signal_group(order, SIGKILL, "did not stop within " + std::to_string(grace.count()) + " ms");
    wait_group(order, Clock::now() + kill_wait);
  }
  reap(events);
  stopping_ = false;
  return events;
}

bool Supervisor::kill_child(const std::string& name, int signal) {
  Child& c = find(name);
  if (c.state != ChildState::running || c.pid < 0) return false;
  if (::kill(c.pid, signal) != 0) return false;
  c.log.note("kill_child: " + describe_signal(signal) + " to pid " + std::to_string(c.pid));
  return true;
}

Supervisor::Child& Supervisor::find(const std::string& name) const {
  for (const auto& c : children_) {
    if (c->spec.name == name) return *c;
  }
  std::string known;
  for (const auto& c : children_) known += (known.empty() ? "" : ", ") + in_quotes(c->spec.name);
  throw std::invalid_argument("no child named " + in_quotes(name) +
                              " (children: " + (known.empty() ? "none" : known) + ")");
}

ChildStatus Supervisor::status_of(const Child& c) const {
  return ChildStatus{c.spec.name, c.state,    c.pid,        c.exit_code,
                     c.signal,    c.restarts, c.log.path(), c.log.write_errors()};
}

ChildStatus Supervisor::status(const std::string& name) const {
  return status_of(find(name));
}

std::vector<ChildStatus> Supervisor::statuses() const {
  std::vector<ChildStatus> out;
  out.reserve(children_.size());
  for (const auto& c : children_) out.push_back(status_of(*c));
  return out;
}

bool Supervisor::all_exited() const {
  return std::all_of(children_.begin(), children_.end(), [](const auto& c) {
    return c->state == ChildState::exited || c->state == ChildState::failed;
  });
}

bool Supervisor::any_failed() const {
  return std::any_of(children_.begin(), children_.end(),
                     [](const auto& c) { return c->state == ChildState::failed; });
}

StopGuard::~StopGuard() {
  try {
    supervisor_.stop_all(grace_);
  } catch (const std::exception& e) {
    std::cerr << "smcpc launch: stopping the children failed: " << e.what() << '\n';
  }
}

}  // namespace smcpc::launch
