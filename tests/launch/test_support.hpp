#pragma once
// What the supervisor tests share: a log directory per test, /bin/sh
// children, bounded polling, and reading the logs back.

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "supervisor.hpp"

namespace smcpc::launch::test {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

/// A fresh log directory per test, removed afterwards.
class LogDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("smcpc-launch-" + std::to_string(::getpid()) + "-" + info->test_suite_name() + "-" +
            info->name());
    std::filesystem::remove_all(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  std::filesystem::path dir_;
};

inline ChildSpec sh(const std::string& name, const std::string& script, RestartPolicy restart = {},
                    int stop_order = 0) {
  return ChildSpec{name, {"/bin/sh", "-c", script}, {}, restart, stop_order};
}

inline RestartPolicy on_failure(int max_restarts, double backoff_s) {
  return RestartPolicy{RestartPolicy::on_failure, max_restarts, backoff_s};
}

struct TimedEvent {
  Event event;
  Clock::time_point at;
};
using Events = std::vector<TimedEvent>;

/// Polls until `done(events so far)` or `timeout`; every event, stamped.
inline Events poll_until(Supervisor& sv, const std::function<bool(const Events&)>& done,
                         std::chrono::milliseconds timeout) {
  Events events;
  const auto end = Clock::now() + timeout;
  while (!done(events) && Clock::now() < end) {
    for (auto& e : sv.poll(20ms)) events.push_back(TimedEvent{std::move(e), Clock::now()});
  }
  return events;
}

inline std::function<bool(const Events&)> seen(Event::Kind kind, const std::string& name,
                                               int count = 1) {
  return [=](const Events& events) {
    return std::count_if(events.begin(), events.end(), [&](const TimedEvent& t) {
             return t.event.kind == kind && t.event.name == name;
           }) >= count;
  };
}

inline std::vector<Event::Kind> kinds(const Events& events) {
  std::vector<Event::Kind> out;
  for (const auto& t : events) out.push_back(t.event.kind);
  return out;
}

inline std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// The child's own lines of a log file (the supervisor's left out).
inline std::vector<std::string> child_lines(const std::filesystem::path& file) {
  std::istringstream in(read_text(file));
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("-- supervisor ", 0) != 0) lines.push_back(line);
  }
  return lines;
}

/// Polls `sv` until the child has written `line` (a whole line) into its
/// log file; false after `timeout`.
inline bool wait_for_line(Supervisor& sv, const std::filesystem::path& file,
                          const std::string& line, std::chrono::milliseconds timeout) {
  const auto end = Clock::now() + timeout;
  for (;;) {
    const auto lines = child_lines(file);
    if (std::find(lines.begin(), lines.end(), line) != lines.end()) return true;
    if (Clock::now() >= end) return false;
    sv.poll(20ms);
  }
}

/// Polls `sv` until the child has written `n` lines; what it wrote.
inline std::vector<std::string> wait_for_lines(Supervisor& sv, const std::filesystem::path& file,
                                               std::size_t n, std::chrono::milliseconds timeout) {
  const auto end = Clock::now() + timeout;
  for (;;) {
    auto lines = child_lines(file);
    if (lines.size() >= n || Clock::now() >= end) return lines;
    sv.poll(20ms);
  }
}

/// No such process, or a zombie waiting for another parent to reap it.
inline bool gone(pid_t pid) {
  if (::kill(pid, 0) != 0) return errno == ESRCH;
  const std::string stat = read_text("/proc/" + std::to_string(pid) + "/stat");
  const auto paren = stat.rfind(')');
  return paren != std::string::npos && paren + 2 < stat.size() && stat[paren + 2] == 'Z';
}

inline bool gone_within(pid_t pid, std::chrono::milliseconds timeout) {
  const auto end = Clock::now() + timeout;
  while (!gone(pid)) {
    if (Clock::now() >= end) return false;
    ::usleep(10'000);
  }
  return true;
}

inline double seconds(Clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

}  // namespace smcpc::launch::test
