// What a child is: the back-off schedule, log file names, the validation
// of a spec, command lines for messages, and the child's environment.

#include "child_spec.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "spawn.hpp"

namespace smcpc::launch {
namespace {

TEST(RestartDelay, DoublesFromTheBackOffUpTo30Seconds) {
  const RestartPolicy p{RestartPolicy::on_failure, 10, 0.5};
  EXPECT_DOUBLE_EQ(restart_delay_s(p, 1), 0.5);
  EXPECT_DOUBLE_EQ(restart_delay_s(p, 2), 1.0);
  EXPECT_DOUBLE_EQ(restart_delay_s(p, 3), 2.0);
  EXPECT_DOUBLE_EQ(restart_delay_s(p, 7), 30.0);  // 32 s capped
  EXPECT_DOUBLE_EQ(restart_delay_s(p, 100000), 30.0);
  EXPECT_DOUBLE_EQ(restart_delay_s(RestartPolicy{RestartPolicy::on_failure, 1, 0.0}, 50), 0.0);
  EXPECT_DOUBLE_EQ(restart_delay_s(RestartPolicy{RestartPolicy::on_failure, 1, 45.0}, 1), 30.0);
}

TEST(LogFileName, ReplacesSlashes) {
  EXPECT_EQ(log_file_name("plant"), "plant.log");
  EXPECT_EQ(log_file_name("cloud/a/b"), "cloud_a_b.log");
}

void expect_invalid(const ChildSpec& spec, const std::string& message) {
  try {
    validate(spec);
    FAIL() << "accepted; expected: " << message;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
  }
}

TEST(ValidateChildSpec, NamesTheChildAndTheValue) {
  const ChildSpec ok{"plant", {"/bin/true"}, {{"A", "1"}}, {}, 0};
  EXPECT_NO_THROW(validate(ok));

  auto s = ok;
  s.name.clear();
  expect_invalid(s, "the name is empty");
  s = ok;
  s.argv.clear();
  expect_invalid(s, "child \"plant\": argv is empty");
  s = ok;
  s.argv = {""};
  expect_invalid(s, "argv[0] (the program) is empty");
  s = ok;
  s.argv = {"/bin/echo", std::string("a\0b", 3)};
  expect_invalid(s, "argv[1] contains a NUL byte");
  s = ok;
  s.env = {{"A=B", "1"}};
  expect_invalid(s, "environment variable name \"A=B\" contains '='");
  s = ok;
  s.env = {{"", "1"}};
  expect_invalid(s, "an environment variable has an empty name");
  s = ok;
  s.restart = {RestartPolicy::on_failure, -1, 1.0};
  expect_invalid(s, "restart.max_restarts is -1, must be >= 0");
  s = ok;
  s.restart = {RestartPolicy::on_failure, 1, -0.5};
  expect_invalid(s, "restart.backoff_s is -0.500000 s");
  s = ok;
  s.restart = {RestartPolicy::on_failure, 1, std::numeric_limits<double>::infinity()};
  expect_invalid(s, "must be finite");
}

TEST(QuotedCommandLine, QuotesWhatAShellWouldSplit) {
  EXPECT_EQ(quoted_command_line({"smcpc-plant", "--config", "a.yaml"}),
            "smcpc-plant --config a.yaml");
  EXPECT_EQ(quoted_command_line({"/bin/sh", "-c", "echo \"$X\"; exit 1", ""}),
            "/bin/sh -c \"echo \\\"\\$X\\\"; exit 1\" \"\"");
}

TEST(ChildEnvironment, OverridesInPlaceAndAppendsNewNames) {
  const char* base[] = {"A=1", "B=2", "BB=x", nullptr};
  EXPECT_EQ(child_environment(base, {{"B", "3"}, {"C", "4 5"}}),
            (std::vector<std::string>{"A=1", "B=3", "BB=x", "C=4 5"}));
  EXPECT_EQ(child_environment(nullptr, {{"C", ""}}), (std::vector<std::string>{"C="}));
}

}  // namespace
}  // namespace smcpc::launch
