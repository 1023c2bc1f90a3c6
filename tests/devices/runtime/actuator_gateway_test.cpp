// The actuator gateway core over scripted command sequences: fresh, late,
// lost and absent commands, the fail-safe and its recovery, rejections, and
// the attitude used for the allocation (rules in actuator_gateway_core.hpp).
//
// Expected on-times are written from the paper layout by hand: at phi = 0 a
// pure inertial force f_x > 0 is made, at least valve time, by thrusters 2
// and 6 (indices 1 and 5) each giving f_x / 2, their torques cancelling, so
// each is open for (f_x / 2) / 0.25 N * T. With phi = pi/2 the same force is
// -f_x along Y_b: thruster 4 (index 3) alone, open for f_x / 0.25 N * T.

#include "smcpc/runtime/actuator_gateway_core.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "smcpc/devices/thrusters.hpp"

namespace smcpc::runtime {
namespace {

constexpr double kT = 0.2;
constexpr double kTol = 1e-12;  // [s] the simplex is exact up to rounding

// Element e of the command for first step s: f_x = 0.1 + 0.01 s + 0.001 e [N]
// (every element identifiable, each valve open well above the 5 ms minimum).
double fx(Step s, int e) {
  return 0.1 + 0.01 * static_cast<double>(s) + 0.001 * e;
}

CommandSample command(AgentId agent, Step s, int elements = 2) {
  CommandSample c;
  c.agent = agent;
  c.step = s;
  for (int e = 0; e < elements; ++e) {
    c.inputs.insert(c.inputs.end(), {fx(s, e), 0.0, 0.0});
  }
  return c;
}

ActuatorGatewayCore make_gateway(int fail_safe_steps, std::size_t max_pending = 64) {
  ActuatorGatewayOptions o;
  o.period = kT;
  o.fail_safe_steps = fail_safe_steps;
  o.max_pending = max_pending;
  return ActuatorGatewayCore(
      {{0, "abs1", devices::paper_layout(), 0.0}, {1, "abs2", devices::paper_layout(), 0.0}}, o);
}

// The valve output of agent 0 must be element `e` of the command for step
// `s`, as the pair of +X valves.
void expect_element(const ValveOutput& out, GatewayState state, Step s, int e) {
  SCOPED_TRACE("step " + std::to_string(out.step));
  EXPECT_EQ(out.state, state);
  EXPECT_EQ(out.command_step, s);
  EXPECT_EQ(out.element, e);
  EXPECT_EQ(out.requested.x(), fx(s, e));
  EXPECT_FALSE(out.frame.fail_safe);
  EXPECT_EQ(out.frame.valve_count, 6);
  EXPECT_EQ(out.frame.header.step, out.step);
  const double on = fx(s, e) / 2.0 / 0.25 * kT;
  for (int v = 0; v < 6; ++v) {
    const double want = (v == 1 || v == 5) ? on : 0.0;
    EXPECT_NEAR(out.frame.on_time[static_cast<std::size_t>(v)], want, kTol) << "valve " << v + 1;
  }
}

void expect_closed(const ValveOutput& out, GatewayState state) {
  SCOPED_TRACE("step " + std::to_string(out.step));
  EXPECT_EQ(out.state, state);
  EXPECT_EQ(out.element, -1);
  EXPECT_EQ(out.frame.fail_safe, state == GatewayState::fail_safe);
  for (double t : out.frame.on_time) EXPECT_EQ(t, 0.0);
  EXPECT_TRUE(out.requested.isZero());
}

TEST(ActuatorGatewayCore, ScriptedFreshLateLostAndAbsentCommands) {
  auto g = make_gateway(3);
  // k = 0: nothing yet (u = 0 for k < a_i). abs2 never gets a command.
  auto out = g.step(0);
  expect_closed(out[0], GatewayState::waiting);
  // Fresh: the command for the step is there in time.
  g.on_command(command(0, 1));
  expect_element(g.step(1)[0], GatewayState::fresh, 1, 0);
  g.on_command(command(0, 2));
  expect_element(g.step(2)[0], GatewayState::fresh, 2, 0);
  // Lost: the commands for 3 and 4 never come: the matching element of the
  // freshest sequence, then its last element beyond its end (eq. 26).
  expect_element(g.step(3)[0], GatewayState::holding, 2, 1);
  expect_element(g.step(4)[0], GatewayState::holding, 2, 1);
  // Late: the command for 4 arrives after step 4 ran; it is newer than the
  // one held, so step 5 (whose own command is lost) uses its element 1.
  g.on_command(command(0, 4));
  expect_element(g.step(5)[0], GatewayState::holding, 4, 1);
  expect_element(g.step(6)[0], GatewayState::holding, 4, 1);
  expect_element(g.step(7)[0], GatewayState::holding, 4, 1);  // age 3 = fail_safe_steps
  // Fail-safe once the held sequence is more than 3 steps old.
  expect_closed(g.step(8)[0], GatewayState::fail_safe);
  expect_closed(g.step(9)[0], GatewayState::fail_safe);
  // An outdated command (older than the one held) changes nothing.
  g.on_command(command(0, 3));
  expect_closed(g.step(10)[0], GatewayState::fail_safe);
  // Recovery: a fresh command.
  g.on_command(command(0, 11));
  expect_element(g.step(11)[0], GatewayState::fresh, 11, 0);
  // A command for a later step waits for it (the actuator delay a_i).
  g.on_command(command(0, 14));
  expect_element(g.step(12)[0], GatewayState::holding, 11, 1);
  expect_element(g.step(13)[0], GatewayState::holding, 11, 1);
  expect_element(g.step(14)[0], GatewayState::fresh, 14, 0);

  const auto& c = g.counters(0);
  EXPECT_EQ(c.accepted, 5u);
  EXPECT_EQ(c.outdated, 1u);
  EXPECT_EQ(c.waiting_steps, 1u);
  EXPECT_EQ(c.fresh_steps, 4u);
  EXPECT_EQ(c.holding_steps, 7u);
  EXPECT_EQ(c.fail_safe_steps, 3u);
  EXPECT_EQ(c.fail_safe_entries, 1u);
  EXPECT_EQ(c.rejected_total(), 0u);
  // Absent commands: abs2 has waited with its valves closed, never failing safe.
  expect_closed(g.outputs()[1], GatewayState::waiting);
  EXPECT_EQ(g.counters(1).waiting_steps, 15u);
  EXPECT_EQ(g.counters(1).fail_safe_entries, 0u);
}

TEST(ActuatorGatewayCore, FailSafeAfterExactlyTheConfiguredSteps) {
  for (int n : {0, 1, 2, 5}) {
    SCOPED_TRACE("fail_safe_steps " + std::to_string(n));
    auto g = make_gateway(n);
    g.on_command(command(0, 0, 3));
    EXPECT_EQ(g.step(0)[0].state, GatewayState::fresh);
    for (int k = 1; k <= n; ++k) EXPECT_EQ(g.step(k)[0].state, GatewayState::holding);
    EXPECT_EQ(g.step(n + 1)[0].state, GatewayState::fail_safe);
    EXPECT_TRUE(g.outputs()[0].frame.fail_safe);
    EXPECT_EQ(g.state(0), GatewayState::fail_safe);
  }
}

TEST(ActuatorGatewayCore, ConsistentlyLateCommandsAreCompensatedNotFailedSafe) {
  // Every command arrives one step after its first step (latency one step
  // over the budget): element 1 of each, never the fail-safe.
  auto g = make_gateway(2);
  g.on_command(command(0, 0, 3));
  g.step(0);
  for (Step k = 1; k < 20; ++k) {
    g.on_command(command(0, k - 1, 3));
    expect_element(g.step(k)[0], GatewayState::holding, k - 1, 1);
  }
  EXPECT_EQ(g.counters(0).fail_safe_entries, 0u);
}

TEST(ActuatorGatewayCore, RepeatedOrRewoundStepsStaySafe) {
  auto g = make_gateway(3);
  g.on_command(command(0, 5));
  expect_element(g.step(5)[0], GatewayState::fresh, 5, 0);
  expect_element(g.step(5)[0], GatewayState::fresh, 5, 0);  // repeated
  expect_element(g.step(2)[0], GatewayState::fresh, 5, 0);  // rewound: no negative element
}

TEST(ActuatorGatewayCore, RejectsMalformedCommandsAndCountsEachReason) {
  auto g = make_gateway(3, 2);
  g.step(0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto bad = command(0, 1);
  bad.inputs.pop_back();  // 5 values
  EXPECT_EQ(g.on_command(bad), CommandReject::wrong_length);
  bad.inputs.clear();
  EXPECT_EQ(g.on_command(bad), CommandReject::wrong_length);
  bad = command(0, 1);
  bad.inputs[4] = nan;
  EXPECT_EQ(g.on_command(bad), CommandReject::non_finite);
  bad = command(0, 1);
  bad.inputs[3] = 151.0;  // reach 6 x 0.25 N = 1.5 N; limit 100 x that
  EXPECT_EQ(g.on_command(bad), CommandReject::force_out_of_range);
  bad = command(0, 1);
  bad.inputs[2] = 15.1;  // torque reach 4 x 0.25 N x 0.15 m = 0.15 N m
  EXPECT_EQ(g.on_command(bad), CommandReject::force_out_of_range);
  bad = command(0, 1);
  bad.inputs[3] = 149.0;  // absurd for the valves, but within the limit: saturated
  EXPECT_EQ(g.on_command(bad), std::nullopt);
  EXPECT_EQ(g.on_command(command(0, 1000)), std::nullopt);  // 1000 steps ahead: allowed
  EXPECT_EQ(g.on_command(command(0, 1001)), CommandReject::step_out_of_range);
  EXPECT_EQ(g.on_command(command(0, -1001)), CommandReject::step_out_of_range);
  auto far = command(0, 1);
  far.step = std::numeric_limits<Step>::max();
  EXPECT_EQ(g.on_command(far), CommandReject::step_out_of_range);
  // Two pending already (1 and 1000), max_pending 2.
  EXPECT_EQ(g.on_command(command(0, 5)), CommandReject::queue_full);
  // A command for a step already pending replaces it rather than queueing.
  EXPECT_EQ(g.on_command(command(0, 1)), std::nullopt);
  // Another agent's command is not this gateway's business.
  EXPECT_EQ(g.on_command(command(7, 1)), std::nullopt);

  const auto& c = g.counters(0);
  EXPECT_EQ(c.rejected[static_cast<std::size_t>(CommandReject::wrong_length)], 2u);
  EXPECT_EQ(c.rejected[static_cast<std::size_t>(CommandReject::non_finite)], 1u);
  EXPECT_EQ(c.rejected[static_cast<std::size_t>(CommandReject::force_out_of_range)], 2u);
  EXPECT_EQ(c.rejected[static_cast<std::size_t>(CommandReject::step_out_of_range)], 3u);
  EXPECT_EQ(c.rejected[static_cast<std::size_t>(CommandReject::queue_full)], 1u);
  EXPECT_EQ(c.accepted, 3u);
  // The last command for step 1 (the well-formed one) is what step 1 applies.
  expect_element(g.step(1)[0], GatewayState::fresh, 1, 0);
}

TEST(ActuatorGatewayCore, SaturatedCommandKeepsEveryValveWithinThePeriod) {
  auto g = make_gateway(3);
  auto c = command(0, 0);
  c.inputs[0] = 50.0;  // far beyond 0.5 N
  c.inputs[2] = 0.01;
  g.on_command(c);
  const auto& out = g.step(0)[0];
  EXPECT_TRUE(out.allocation.saturated);
  EXPECT_EQ(g.counters(0).saturated_steps, 1u);
  for (int v = 0; v < 6; ++v) {
    EXPECT_GE(out.frame.on_time[static_cast<std::size_t>(v)], 0.0);
    EXPECT_LE(out.frame.on_time[static_cast<std::size_t>(v)], kT);
  }
  EXPECT_FALSE(devices::check(out.frame).has_value()) << "the frame must pass the protocol checks";
}

TEST(ActuatorGatewayCore, AllocatesWithTheAttitudeOfTheNewestPose) {
  auto g = make_gateway(3);
  g.on_pose({0, 0, 0.0, 0.0, std::numbers::pi / 2});
  g.on_pose({0, -5, 0.0, 0.0, 1.0});  // older: ignored
  // Far ahead (a wrong stamp): ignored, else it would freeze the attitude.
  g.on_pose({0, 1'000'000'000, 0.0, 0.0, 2.0});
  g.on_command(command(0, 0));
  const auto& out = g.step(0)[0];
  EXPECT_EQ(out.phi, std::numbers::pi / 2);
  const double on = fx(0, 0) / 0.25 * kT;
  for (int v = 0; v < 6; ++v) {
    EXPECT_NEAR(out.frame.on_time[static_cast<std::size_t>(v)], v == 3 ? on : 0.0, kTol)
        << "valve " << v + 1;
  }
  // abs2's attitude is its own: still the initial one.
  EXPECT_EQ(g.outputs()[1].phi, 0.0);
}

TEST(ActuatorGatewayCore, ConstructionErrorsNameTheValue) {
  ActuatorGatewayOptions o;
  EXPECT_THROW(ActuatorGatewayCore({}, o), std::invalid_argument);
  devices::ThrusterLayout nine;
  for (int i = 0; i < 9; ++i) nine.thrusters.push_back(devices::paper_layout().thrusters[i % 6]);
  try {
    ActuatorGatewayCore({{0, "abs1", nine, 0.0}}, o);
    ADD_FAILURE() << "nine valves accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'abs1': 9 thrusters"), std::string::npos) << e.what();
  }
  o.fail_safe_steps = -1;
  EXPECT_THROW(ActuatorGatewayCore({{0, "abs1", devices::paper_layout(), 0.0}}, o),
               std::invalid_argument);
  o = {};
  EXPECT_THROW(
      ActuatorGatewayCore(
          {{0, "a", devices::paper_layout(), 0.0}, {0, "b", devices::paper_layout(), 0.0}}, o),
      std::invalid_argument);
}

}  // namespace
}  // namespace smcpc::runtime
