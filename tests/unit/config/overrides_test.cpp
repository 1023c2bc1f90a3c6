// --set overrides: they take effect, and problems they cause point at them.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "smcpc/config/load.hpp"

namespace smcpc::config {
namespace {

const std::string kExperiment = std::string(SMCPC_CONFIG_DIR) + "/paper-experiment.yaml";

// The diagnostics of a load that must fail.
std::vector<Diagnostic> failure(const std::vector<std::string>& overrides) {
  try {
    load_scenario(kExperiment, overrides);
  } catch (const ConfigError& e) {
    return e.diagnostics();
  }
  ADD_FAILURE() << "expected ConfigError";
  return {};
}

// The single diagnostic, which must come from `argument`.
Diagnostic only_from(const std::vector<Diagnostic>& diagnostics, const std::string& argument) {
  EXPECT_EQ(diagnostics.size(), 1U);
  if (diagnostics.empty()) {
    return {};
  }
  EXPECT_EQ(diagnostics[0].mark.source, "--set " + argument);
  EXPECT_EQ(diagnostics[0].mark.line, 1);
  EXPECT_EQ(diagnostics[0].mark.column, 1);
  return diagnostics[0];
}

TEST(Overrides, HorizonNyTakesEffectForEveryAgent) {
  const Scenario s = load_scenario(kExperiment, {"controller.horizon.Ny=5"});
  for (const Agent& a : s.agents) {
    EXPECT_EQ(a.controller.Ny, 5);
    EXPECT_EQ(a.controller.Nu, 2);
  }
}

TEST(Overrides, AgentSelectedByName) {
  const Scenario s = load_scenario(kExperiment, {"agents.abs2.sensor_delay=2"});
  EXPECT_EQ(s.agents[1].sensor_delay, 2);
  EXPECT_EQ(s.agents[0].sensor_delay, 1);
}

TEST(Overrides, ElementSelectedByIndexListValueAndLaterWins) {
  const Scenario s = load_scenario(
      kExperiment, {"clouds.cloud-a.intra_delay=2", "links.0.delay=4", "controller.q=[0.1,0.1,0.1]",
                    "timing.duration=10", "timing.duration=20"});
  EXPECT_EQ(s.clouds[0].intra_delay, 2);
  EXPECT_EQ(s.links[0].delay, 4);
  EXPECT_DOUBLE_EQ(s.agents[2].controller.q[2], 0.1);
  EXPECT_EQ(s.timing.steps(), 100);
}

TEST(Overrides, PerAgentControllerKeyIsCreated) {
  const Scenario s = load_scenario(kExperiment, {"agents.abs3.controller.horizon.Ny=4"});
  EXPECT_EQ(s.agents[2].controller.Ny, 4);
  EXPECT_EQ(s.agents[2].controller.Nu, 2);
  EXPECT_EQ(s.agents[0].controller.Ny, 3);
}

TEST(Overrides, TypoInKeyGivesDidYouMeanFromTheOverride) {
  const std::string arg = "controller.horizon.Nyy=5";
  const Diagnostic d = only_from(failure({arg}), arg);
  EXPECT_NE(d.message.find("unknown key 'Nyy'"), std::string::npos) << d.message;
  EXPECT_NE(d.message.find("did you mean 'Ny'?"), std::string::npos) << d.message;
}

TEST(Overrides, TopLevelTypo) {
  const std::string arg = "timing.samples_time=0.1";
  const Diagnostic d = only_from(failure({arg}), arg);
  EXPECT_NE(d.message.find("did you mean 'sample_time'?"), std::string::npos) << d.message;
}

TEST(Overrides, UnknownAgentIsAnError) {
  const std::string arg = "agents.abs7.sensor_delay=2";
  const Diagnostic d = only_from(failure({arg}), arg);
  EXPECT_NE(d.message.find("no agent named 'abs7'"), std::string::npos) << d.message;
}

TEST(Overrides, WrongTypeValuePointsAtTheOverride) {
  const std::string arg = "agents.abs2.sensor_delay=1.5";
  const Diagnostic d = only_from(failure({arg}), arg);
  EXPECT_NE(d.message.find("expected a non-negative integer [steps]"), std::string::npos)
      << d.message;
  const std::string list_arg = "controller.q=[0.1,0.1]";
  const Diagnostic l = only_from(failure({list_arg}), list_arg);
  EXPECT_NE(l.message.find("expected a list of 3"), std::string::npos) << l.message;
}

TEST(Overrides, ProblemsInsideAReplacedSubtreePointAtTheOverride) {
  const std::string arg = "controller.horizon={Nu: 1, Ny: 0}";
  const Diagnostic d = only_from(failure({arg}), arg);
  EXPECT_NE(d.message.find("controller.horizon.Ny: expected an integer >= 1"), std::string::npos)
      << d.message;
}

TEST(Overrides, FileProblemsKeepTheFileAsSource) {
  // The override is fine; the consequence (qT >= 1 for the file's q) is at the file's q.
  const std::vector<Diagnostic> ds = failure({"timing.sample_time=4"});
  ASSERT_FALSE(ds.empty());
  bool found = false;
  for (const Diagnostic& d : ds) {
    if (d.message.find("1 - q T must be positive") != std::string::npos) {
      found = true;
      EXPECT_EQ(d.mark.source, kExperiment);
      EXPECT_EQ(d.mark.line, 15);
    }
  }
  EXPECT_TRUE(found);
}

TEST(Overrides, MalformedOverrides) {
  for (const std::string arg : {"controller.horizon.Ny", "=5", "controller..Ny=5",
                                "timing.duration.x=1", "controller.q=[1, 2"}) {
    const std::vector<Diagnostic> ds = failure({arg});
    ASSERT_EQ(ds.size(), 1U) << arg;
    EXPECT_EQ(ds[0].mark.source, "--set " + arg);
  }
}

}  // namespace
}  // namespace smcpc::config
