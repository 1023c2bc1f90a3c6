// The supervisor with real /bin/sh children: output to the log files and the
// console, restart policies with their back-off, ordered shutdown with a
// grace period, exec failures, and nothing left running afterwards.

#include "supervisor.hpp"

#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace smcpc::launch::test {
namespace {

using SupervisorTest = LogDirTest;

TEST_F(SupervisorTest, OutputLinesArePrefixedOnTheConsoleAndStoredInTheLog) {
  std::ostringstream console;
  Supervisor sv(dir_, &console);
  sv.start(sh("group/out", "printf 'one\\n'; echo 'two two' >&2; printf 'last'"));
  const auto events = poll_until(sv, seen(Event::exited, "group/out"), 10s);
  ASSERT_TRUE(seen(Event::exited, "group/out")(events)) << "the child did not end within 10 s";

  EXPECT_EQ(console.str(), "[group/out] one\n[group/out] two two\n[group/out] last\n");
  const auto log = dir_ / "group_out.log";
  EXPECT_EQ(sv.status("group/out").log_file, log);
  EXPECT_EQ(child_lines(log), (std::vector<std::string>{"one", "two two", "last"}));
  const std::string text = read_text(log);
  EXPECT_NE(text.find("-- supervisor "), std::string::npos) << text;
  EXPECT_NE(text.find("exited with code 0"), std::string::npos) << text;

  const auto st = sv.status("group/out");
  EXPECT_EQ(st.state, ChildState::exited);
  EXPECT_EQ(st.exit_code, 0);
  EXPECT_EQ(st.pid, -1);
  EXPECT_EQ(st.log_write_errors, 0u);
  EXPECT_TRUE(sv.all_exited());
  EXPECT_FALSE(sv.any_failed());
}

TEST_F(SupervisorTest, OnFailureRestartsWithDoublingBackOffThenGivesUp) {
  Supervisor sv(dir_);
  sv.start(sh("crash", "echo run; exit 3", on_failure(2, 0.2)));
  const auto events = poll_until(sv, seen(Event::gave_up, "crash"), 10s);

  ASSERT_EQ(kinds(events), (std::vector<Event::Kind>{
                               Event::started, Event::exited, Event::restarted, Event::exited,
                               Event::restarted, Event::exited, Event::gave_up}))
      << "events within 10 s: " << events.size();
  for (const int i : {1, 3, 5}) EXPECT_EQ(events[i].event.exit_code, 3);
  EXPECT_EQ(events[2].event.attempt, 1);
  EXPECT_EQ(events[4].event.attempt, 2);
  EXPECT_EQ(events[6].event.attempt, 2);
  EXPECT_NE(events[2].event.pid, events[0].event.pid);
  // Back-off 0.2 s, then 0.4 s (less the 20 ms poll granularity).
  EXPECT_GE(seconds(events[2].at - events[1].at), 0.18);
  EXPECT_GE(seconds(events[4].at - events[3].at), 0.38);
  EXPECT_LT(seconds(events[4].at - events[3].at), 3.0);

  const auto st = sv.status("crash");
  EXPECT_EQ(st.state, ChildState::failed);
  EXPECT_EQ(st.restarts, 2);
  EXPECT_EQ(st.exit_code, 3);
  EXPECT_TRUE(sv.any_failed());
  EXPECT_TRUE(sv.all_exited());

  // One log across the restarts, with a line for each.
  const auto log = dir_ / "crash.log";
  EXPECT_EQ(child_lines(log), (std::vector<std::string>{"run", "run", "run"}));
  const std::string text = read_text(log);
  EXPECT_NE(text.find("restart 1 of 2, pid"), std::string::npos) << text;
  EXPECT_NE(text.find("restart 2 of 2, pid"), std::string::npos) << text;
  EXPECT_NE(text.find("failed, not restarted after 2 restarts"), std::string::npos) << text;
}

TEST_F(SupervisorTest, BackOffDoesNotBlockPoll) {
  Supervisor sv(dir_);
  sv.start(sh("crash", "exit 1", on_failure(1, 20.0)));
  const auto events = poll_until(sv, seen(Event::exited, "crash"), 10s);
  ASSERT_TRUE(seen(Event::exited, "crash")(events));
  ASSERT_EQ(sv.status("crash").state, ChildState::backing_off);

  auto t0 = Clock::now();
  EXPECT_TRUE(sv.poll(0ms).empty());
  EXPECT_LT(seconds(Clock::now() - t0), 0.05);
  t0 = Clock::now();
  EXPECT_TRUE(sv.poll(100ms).empty());
  const double waited = seconds(Clock::now() - t0);
  EXPECT_GE(waited, 0.095);
  EXPECT_LT(waited, 1.0);

  // Stopping cancels the pending restart: the child has failed.
  t0 = Clock::now();
  sv.stop_all(1s);
  EXPECT_LT(seconds(Clock::now() - t0), 0.5);
  EXPECT_EQ(sv.status("crash").state, ChildState::failed);
  EXPECT_EQ(sv.status("crash").restarts, 0);
  EXPECT_TRUE(sv.all_exited());
}

TEST_F(SupervisorTest, CleanExitIsNotRestarted) {
  Supervisor sv(dir_);
  sv.start(sh("clean", "exit 0", on_failure(3, 0.01)));
  auto events = poll_until(sv, seen(Event::exited, "clean"), 10s);
  ASSERT_TRUE(seen(Event::exited, "clean")(events));
  events = poll_until(
      sv, [](const Events&) { return false; }, 300ms);
  EXPECT_TRUE(events.empty()) << to_string(events.front().event);
  const auto st = sv.status("clean");
  EXPECT_EQ(st.state, ChildState::exited);
  EXPECT_EQ(st.exit_code, 0);
  EXPECT_EQ(st.restarts, 0);
  EXPECT_FALSE(sv.any_failed());
}

TEST_F(SupervisorTest, NeverPolicyIsNotRestarted) {
  Supervisor sv(dir_);
  sv.start(sh("once", "exit 1"));
  auto events = poll_until(sv, seen(Event::exited, "once"), 10s);
  ASSERT_TRUE(seen(Event::exited, "once")(events));
  events = poll_until(
      sv, [](const Events&) { return false; }, 300ms);
  EXPECT_TRUE(events.empty()) << to_string(events.front().event);
  const auto st = sv.status("once");
  EXPECT_EQ(st.state, ChildState::failed);
  EXPECT_EQ(st.exit_code, 1);
  EXPECT_EQ(st.restarts, 0);
  EXPECT_TRUE(sv.any_failed());
  EXPECT_TRUE(sv.all_exited());
}

TEST_F(SupervisorTest, InjectedKillIsAFailureAndRestarts) {
  Supervisor sv(dir_);
  const pid_t first = sv.start(sh("victim", "exec sleep 30", on_failure(1, 0.05)));
  ASSERT_TRUE(sv.kill_child("victim", SIGKILL));
  const auto events = poll_until(sv, seen(Event::restarted, "victim"), 10s);
  ASSERT_EQ(kinds(events),
            (std::vector<Event::Kind>{Event::started, Event::killed, Event::restarted}));
  EXPECT_EQ(events[1].event.signal, SIGKILL);
  EXPECT_EQ(events[1].event.pid, first);
  const auto st = sv.status("victim");
  EXPECT_EQ(st.state, ChildState::running);
  EXPECT_EQ(st.restarts, 1);
  EXPECT_NE(st.pid, first);
  EXPECT_GT(st.pid, 0);

  // Stopped by stop_all(): not a failure.
  const auto stop = sv.stop_all(2s);
  ASSERT_EQ(stop.size(), 1u);
  EXPECT_EQ(stop[0].kind, Event::killed);
  EXPECT_EQ(stop[0].signal, SIGTERM);
  EXPECT_EQ(sv.status("victim").state, ChildState::exited);
  EXPECT_FALSE(sv.any_failed());
  EXPECT_FALSE(sv.kill_child("victim", SIGKILL));
}

TEST_F(SupervisorTest, IgnoredSigtermIsKilledAfterTheGrace) {
  Supervisor sv(dir_);
  const pid_t pid =
      sv.start(sh("stubborn", "trap '' TERM; echo ready; while :; do sleep 0.05; done"));
  ASSERT_TRUE(wait_for_line(sv, dir_ / "stubborn.log", "ready", 10s));

  const auto t0 = Clock::now();
  const auto events = sv.stop_all(300ms);
  const double took = seconds(Clock::now() - t0);
  EXPECT_GE(took, 0.29);
  EXPECT_LT(took, 1.3) << "stop_all must end within grace + 1 s";

  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, Event::killed);
  EXPECT_EQ(events[0].signal, SIGKILL);
  EXPECT_EQ(events[0].detail, "did not stop within 300 ms");
  EXPECT_NE(to_string(events[0]).find("SIGKILL"), std::string::npos) << to_string(events[0]);
  const auto st = sv.status("stubborn");
  EXPECT_EQ(st.state, ChildState::exited);
  EXPECT_EQ(st.signal, SIGKILL);
  EXPECT_TRUE(sv.all_exited());
  EXPECT_TRUE(gone(pid));
  const std::string text = read_text(dir_ / "stubborn.log");
  EXPECT_NE(text.find("signal 15 (SIGTERM) to process group"), std::string::npos) << text;
  EXPECT_NE(text.find("signal 9 (SIGKILL) to process group"), std::string::npos) << text;
}

// Each child stamps [ns since 1970] when it has handled SIGTERM; those of
// order 0 and 1 take 0.3 s to do so.
std::string stamping_child(double stop_delay_s) {
  return "trap 'sleep " + std::to_string(stop_delay_s) +
         "; date +%s%N; exit 0' TERM; echo ready; while :; do sleep 0.05; done";
}

double stopped_at(const std::filesystem::path& log) {
  const auto lines = child_lines(log);
  return lines.empty() ? 0.0 : std::strtod(lines.back().c_str(), nullptr) * 1e-9;
}

TEST_F(SupervisorTest, StopOrderIsRespectedAndEqualOrdersStopTogether) {
  Supervisor sv(dir_);
  // Started in the reverse of the stop order.
  sv.start(sh("last", stamping_child(0.0), {}, 2));
  sv.start(sh("middle-a", stamping_child(0.3), {}, 1));
  sv.start(sh("middle-b", stamping_child(0.3), {}, 1));
  sv.start(sh("first", stamping_child(0.3), {}, 0));
  for (const char* name : {"last", "middle-a", "middle-b", "first"}) {
    ASSERT_TRUE(wait_for_line(sv, dir_ / (std::string(name) + ".log"), "ready", 10s)) << name;
  }

  const auto t0 = Clock::now();
  const auto events = sv.stop_all(5s);
  const double took = seconds(Clock::now() - t0);
  std::vector<std::string> ended;
  for (const auto& e : events) {
    if (e.kind == Event::exited) {
      EXPECT_EQ(e.exit_code, 0) << e.name;
      ended.push_back(e.name);
    }
  }
  ASSERT_EQ(ended.size(), 4u);
  EXPECT_EQ(ended[0], "first");
  EXPECT_TRUE((ended[1] == "middle-a" && ended[2] == "middle-b") ||
              (ended[1] == "middle-b" && ended[2] == "middle-a"));
  EXPECT_EQ(ended[3], "last");

  const double first = stopped_at(dir_ / "first.log");
  const double a = stopped_at(dir_ / "middle-a.log");
  const double b = stopped_at(dir_ / "middle-b.log");
  const double last = stopped_at(dir_ / "last.log");
  EXPECT_GE(a - first, 0.25) << "order 1 was signalled before order 0 had stopped";
  EXPECT_GE(b - first, 0.25) << "order 1 was signalled before order 0 had stopped";
  EXPECT_LT(std::abs(a - b), 0.2) << "the children of order 1 were not stopped together";
  EXPECT_GE(last, std::max(a, b));
  EXPECT_GE(took, 0.6);
  EXPECT_LT(took, 3.0);
  EXPECT_TRUE(sv.all_exited());
  EXPECT_FALSE(sv.any_failed());
}

TEST_F(SupervisorTest, ArgvWithSpacesIsPassedIntact) {
  Supervisor sv(dir_);
  sv.start(ChildSpec{"args",
                     {"/bin/sh", "-c", "for a in \"$@\"; do echo \"<$a>\"; done", "sh", "a b",
                      "  two  spaces  ", "", "quote\"d 'x'"},
                     {},
                     {},
                     0});
  const auto events = poll_until(sv, seen(Event::exited, "args"), 10s);
  ASSERT_TRUE(seen(Event::exited, "args")(events));
  EXPECT_EQ(child_lines(dir_ / "args.log"),
            (std::vector<std::string>{"<a b>", "<  two  spaces  >", "<>", "<quote\"d 'x'>"}));
}

TEST_F(SupervisorTest, EnvironmentIsAddedToAndOverridden) {
  ::setenv("SMCPC_LAUNCH_TEST_KEPT", "kept", 1);
  ::setenv("SMCPC_LAUNCH_TEST_OVERRIDDEN", "old", 1);
  Supervisor sv(dir_);
  sv.start(ChildSpec{
      "env",
      {"/bin/sh", "-c",
       "echo \"$SMCPC_LAUNCH_TEST_KEPT|$SMCPC_LAUNCH_TEST_OVERRIDDEN|$SMCPC_LAUNCH_TEST_NEW\""},
      {{"SMCPC_LAUNCH_TEST_OVERRIDDEN", "new value"}, {"SMCPC_LAUNCH_TEST_NEW", "a=b c"}},
      {},
      0});
  const auto events = poll_until(sv, seen(Event::exited, "env"), 10s);
  ::unsetenv("SMCPC_LAUNCH_TEST_KEPT");
  ::unsetenv("SMCPC_LAUNCH_TEST_OVERRIDDEN");
  ASSERT_TRUE(seen(Event::exited, "env")(events));
  EXPECT_EQ(child_lines(dir_ / "env.log"), (std::vector<std::string>{"kept|new value|a=b c"}));
}

TEST_F(SupervisorTest, ExecFailureIsReportedWithCode127AndAMessage) {
  Supervisor sv(dir_);
  sv.start(ChildSpec{"by-path", {"/nonexistent/smcpc-no-such-program", "x"}, {}, {}, 0});
  sv.start(ChildSpec{"by-name", {"smcpc-no-such-program"}, {}, {}, 0});
  const auto events = poll_until(
      sv,
      [](const Events& e) {
        return seen(Event::exited, "by-path")(e) && seen(Event::exited, "by-name")(e);
      },
      10s);
  for (const char* name : {"by-path", "by-name"}) {
    const auto it = std::find_if(events.begin(), events.end(), [&](const TimedEvent& t) {
      return t.event.kind == Event::exited && t.event.name == name;
    });
    ASSERT_NE(it, events.end()) << name;
    EXPECT_EQ(it->event.exit_code, 127) << name;
    EXPECT_NE(it->event.detail.find("No such file or directory"), std::string::npos)
        << it->event.detail;
    const auto st = sv.status(name);
    EXPECT_EQ(st.state, ChildState::failed);
    EXPECT_EQ(st.exit_code, 127);
    const std::string text = read_text(st.log_file);
    EXPECT_NE(text.find("cannot execute \""), std::string::npos) << text;
    EXPECT_NE(text.find("No such file or directory"), std::string::npos) << text;
  }
}

TEST_F(SupervisorTest, ProgramIsFoundInThePathOfTheChildEnvironment) {
  Supervisor sv(dir_);
  sv.start(ChildSpec{"echo", {"echo", "found"}, {{"PATH", "/nonexistent:/usr/bin:/bin"}}, {}, 0});
  const auto events = poll_until(sv, seen(Event::exited, "echo"), 10s);
  ASSERT_TRUE(seen(Event::exited, "echo")(events));
  EXPECT_EQ(sv.status("echo").exit_code, 0);
  EXPECT_EQ(child_lines(dir_ / "echo.log"), (std::vector<std::string>{"found"}));
}

TEST_F(SupervisorTest, WhatAChildLeavesInItsProcessGroupIsStoppedWithIt) {
  Supervisor sv(dir_);
  sv.start(sh("parent", "sleep 30 & echo $!; wait"));
  const auto log = dir_ / "parent.log";
  const auto lines = wait_for_lines(sv, log, 1, 10s);
  ASSERT_EQ(lines.size(), 1u);
  const pid_t background = std::atoi(lines[0].c_str());
  ASSERT_GT(background, 0);
  EXPECT_FALSE(gone(background));

  sv.stop_all(2s);
  EXPECT_TRUE(sv.all_exited());
  EXPECT_TRUE(gone_within(background, 2s)) << "pid " << background << " survived stop_all()";
}

TEST_F(SupervisorTest, PollReturnsWithinMaxWait) {
  Supervisor sv(dir_);
  sv.start(sh("sleeper", "exec sleep 30"));
  const auto started = sv.poll(0ms);
  ASSERT_EQ(started.size(), 1u);
  EXPECT_EQ(started[0].kind, Event::started);
  const auto t0 = Clock::now();
  EXPECT_TRUE(sv.poll(100ms).empty());
  const double waited = seconds(Clock::now() - t0);
  EXPECT_GE(waited, 0.095);
  EXPECT_LT(waited, 0.6);
  EXPECT_EQ(sv.status("sleeper").state, ChildState::running);
  EXPECT_FALSE(sv.all_exited());
}

TEST_F(SupervisorTest, StopGuardStopsTheChildrenWhenAnExceptionLeaves) {
  Supervisor sv(dir_);
  pid_t pid = -1;
  try {
    const StopGuard guard(sv, 500ms);
    pid = sv.start(sh("orphan?", "exec sleep 30"));
    throw std::runtime_error("launcher failed");
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "launcher failed");
  }
  ASSERT_GT(pid, 0);
  EXPECT_TRUE(sv.all_exited());
  EXPECT_TRUE(gone(pid));
}

TEST_F(SupervisorTest, DestructorKillsWhatStillRuns) {
  pid_t pid = -1;
  {
    Supervisor sv(dir_);
    pid = sv.start(sh("left", "trap '' TERM; exec sleep 30"));
  }
  ASSERT_GT(pid, 0);
  EXPECT_TRUE(gone(pid));
}

TEST_F(SupervisorTest, SetUpErrorsNameTheValues) {
  Supervisor sv(dir_);
  sv.start(sh("a/b", "exec sleep 30"));
  try {
    sv.start(sh("a/b", "true"));
    FAIL() << "a duplicate name was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("\"a/b\" was already started"), std::string::npos)
        << e.what();
  }
  try {
    sv.start(sh("a_b", "true"));
    FAIL() << "a second child was given the same log file";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("a_b.log"), std::string::npos) << e.what();
  }
  try {
    sv.kill_child("nope", SIGTERM);
    FAIL() << "an unknown name was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no child named \"nope\" (children: \"a/b\")"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(sv.status("nope"), std::invalid_argument);
  EXPECT_THROW(sv.start(ChildSpec{"empty", {}, {}, {}, 0}), std::invalid_argument);
  EXPECT_EQ(sv.statuses().size(), 1u);
  sv.stop_all(1s);
  EXPECT_TRUE(sv.all_exited());
}

TEST(SupervisorEvent, ToStringSaysWhatHappened) {
  EXPECT_EQ(to_string(Event{Event::exited, "plant", 42, 1, 0, 0, {}}),
            "\"plant\" pid 42 exited with code 1");
  EXPECT_EQ(to_string(Event{Event::killed, "plant", 42, 0, SIGKILL, 0, "did not stop"}),
            "\"plant\" pid 42 killed by signal 9 (SIGKILL): did not stop");
  EXPECT_EQ(to_string(Event{Event::restarted, "plant", 43, 0, 0, 2, {}}),
            "\"plant\" restarted (attempt 2), pid 43");
  EXPECT_EQ(to_string(Event{Event::gave_up, "plant", -1, 0, 0, 3, {}}),
            "\"plant\" failed, not restarted after 3 restarts");
  EXPECT_STREQ(to_string(ChildState::backing_off), "backing_off");
}

}  // namespace
}  // namespace smcpc::launch::test
