// The table plant core against the discrete model of section 3.3, and its
// valve and camera bookkeeping.
//
// Why the table and the discrete model differ, and by how much. A valve of
// force F (inertial direction fixed while phi is constant) open on [0, t)
// of a period T gives, compared with the constant mean force F t / T that
// the discrete model x+ = A x + B u applies over the whole period:
//   velocity: the same impulse F t, so the same v(k+1) (to rounding);
//   position: F t (T - t/2) / m against F t T / (2m), an early-impulse
//             offset F t (T - t) / (2m) <= F T^2 / (8m) (largest at t = T/2).
// So with phi constant the velocity matches to 1e-12 and the position is off
// by exactly sum_i F_i t_i (T - t_i) / (2m), at most
// sum_i |F_i| T^2 / (8 m) = 6.4e-5 m per 0.25 N valve for m = 19.5 kg. The
// offset does not feed back into the velocity, so over n steps the
// positions differ by the sum of the per-step offsets. When the valves also
// make a torque, phi turns during the pulse and the inertial force turns
// with it: that error is at most |F_b| |phi(T) - phi(0)| from rest.

#include "smcpc/runtime/table_plant_core.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "scenarios.hpp"
#include "smcpc/control/abs_model.hpp"
#include "smcpc/devices/pulses.hpp"
#include "smcpc/runtime/actuator_gateway_core.hpp"
#include "smcpc/runtime/device_config.hpp"
#include "smcpc/transport/inprocess_bus.hpp"

namespace smcpc::runtime {
namespace {

constexpr double kT = 0.2;

config::Scenario scenario(double phi0 = 0.3) {
  return smcpc::testing::single_abs(10.0, {}, {0.5, -0.25, phi0});
}

struct Rig {
  config::Scenario sc;
  transport::InProcessBus bus;
  std::vector<TruthSample> truth;
  TablePlantCore plant;
  ActuatorGatewayCore gateway;

  explicit Rig(config::Scenario s, TablePlantOptions o = {})
      : sc(std::move(s)),
        plant(sc, bus, o),
        gateway(gateway_agents(sc, thruster_layout(sc)), gateway_options(sc)) {
    bus.subscribe(Handler<TruthSample>([this](const TruthSample& t) { truth.push_back(t); }));
  }

  // One step with an inertial wrench, allocated at the body's true attitude.
  const ValveOutput& step(Step k, double fx, double fy, double torque) {
    gateway.on_pose({0, k, 0.0, 0.0, plant.state(0).phi});
    gateway.on_command({0, k, {fx, fy, torque}});
    const auto& out = gateway.step(k)[0];
    EXPECT_EQ(plant.apply(out.frame), ValveFrameVerdict::applied);
    plant.advance(k);
    return out;
  }
};

control::Vector6 as_vector(const std::array<double, 6>& s) {
  control::Vector6 v;
  for (int i = 0; i < 6; ++i) v[i] = s[static_cast<std::size_t>(i)];
  return v;
}

control::Vector6 as_vector(const devices::BodyState& s) {
  control::Vector6 v;
  v << s.x, s.y, s.phi, s.v_x, s.v_y, s.omega;
  return v;
}

// sum_i F_i t_i (T - t_i) / (2m), inertial, for pulses at constant phi.
Eigen::Vector2d early_impulse_offset(const devices::ValvePulses& p,
                                     const devices::ThrusterLayout& layout, double phi, double m) {
  Eigen::Vector2d body = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < p.on_time.size(); ++i) {
    const auto& t = layout.thrusters[i];
    body += t.force * t.direction * p.on_time[i] * (p.period - p.on_time[i]) / (2.0 * m);
  }
  const double c = std::cos(phi), s = std::sin(phi);
  return {c * body.x() - s * body.y(), s * body.x() + c * body.y()};
}

TEST(TablePlantCore, MatchesTheDiscreteModelOverAStepAtConstantAttitude) {
  Rig rig(scenario());
  const auto model = control::make_abs_model(19.5, 0.198, kT);
  const auto layout = thruster_layout(rig.sc);
  const double bound_per_valve = 0.25 * kT * kT / (8.0 * 19.5);
  // Pure forces (no torque): phi stays 0.3 exactly, whatever the valves.
  const double forces[][2] = {{0.12, -0.07}, {-0.3, 0.1}, {0.0, 0.2}, {0.05, 0.05}, {-0.1, -0.15}};
  control::Vector6 discrete = as_vector(rig.plant.state(0));
  Eigen::Vector2d offsets = Eigen::Vector2d::Zero();
  for (Step k = 0; k < 5; ++k) {
    SCOPED_TRACE("step " + std::to_string(k));
    const auto& out = rig.step(k, forces[k][0], forces[k][1], 0.0);
    ASSERT_FALSE(out.allocation.saturated);
    const TruthSample& t = rig.truth.back();
    ASSERT_EQ(t.step, k);
    // The realised mean wrench is the commanded one (no minimum-pulse
    // rounding at these on-times, no saturation).
    EXPECT_NEAR(t.input[0], forces[k][0], 1e-12);
    EXPECT_NEAR(t.input[1], forces[k][1], 1e-12);
    EXPECT_NEAR(t.input[2], 0.0, 1e-12);
    // Same start, then the discrete model with that input.
    EXPECT_LT((as_vector(t.state).head<2>() - discrete.head<2>() - offsets).cwiseAbs().maxCoeff(),
              1e-12);
    const control::Vector3 u(t.input[0], t.input[1], t.input[2]);
    const Eigen::Vector2d offset =
        early_impulse_offset(rig.plant.last_pulses(0), layout, 0.3, 19.5);
    int open = 0;
    for (double on : rig.plant.last_pulses(0).on_time) open += on > 0.0 ? 1 : 0;
    EXPECT_LE(offset.norm(), open * bound_per_valve + 1e-15);
    discrete = model.A * discrete + model.B * u;
    offsets += offset;
    const control::Vector6 table = as_vector(rig.plant.state(0));
    EXPECT_LT((table.tail<3>() - discrete.tail<3>()).cwiseAbs().maxCoeff(), 1e-12)
        << "velocities must agree";
    EXPECT_NEAR(table[2], 0.3, 1e-15) << "no net torque: the attitude does not move";
    EXPECT_LT((table.head<2>() - discrete.head<2>() - offsets).cwiseAbs().maxCoeff(), 1e-12)
        << "positions differ by the early-impulse offsets only";
  }
  EXPECT_GT(offsets.norm(), 1e-5) << "the pulses do shift the position (the test has teeth)";
  EXPECT_LT(offsets.norm(), 5 * 6 * bound_per_valve);
}

TEST(TablePlantCore, AttitudeCouplingStaysWithinItsBound) {
  Rig rig(scenario(0.0));
  const auto& out = rig.step(0, 0.1, 0.0, 0.01);
  ASSERT_FALSE(out.allocation.saturated);
  const TruthSample& t = rig.truth.back();
  const double dphi = rig.plant.state(0).phi;
  EXPECT_GT(dphi, 1e-4);
  EXPECT_NEAR(t.input[2], 0.01, 1e-12) << "the torque is realised exactly";
  const double force_error = std::hypot(t.input[0] - 0.1, t.input[1]);
  EXPECT_LE(force_error, out.allocation.achieved_body.head<2>().norm() * dphi);
  EXPECT_GT(force_error, 0.0) << "the attitude did turn the force";
}

TEST(TablePlantCore, TrueBodyOverridesAndDisturbancesAreApplied) {
  auto sc = scenario(0.0);
  sc.agents[0].plant.mass = 25.0;
  sc.plant.disturbance.constant_force = {0.01, 0.0};
  Rig rig(sc);
  EXPECT_EQ(rig.plant.physics(0).parameters().mass, 25.0);
  EXPECT_EQ(rig.plant.physics(0).parameters().inertia, 0.198);
  rig.plant.advance(0);  // no valve frame: valves closed, the tilt pushes
  EXPECT_EQ(rig.plant.counters(0).missing_steps, 1u);
  const TruthSample& t = rig.truth.back();
  EXPECT_NEAR(t.input[0], 0.0, 1e-15) << "the truth input is the valves' wrench only";
  EXPECT_NEAR(rig.plant.state(0).v_x, 0.01 * kT / 25.0, 1e-15);
  EXPECT_NEAR(rig.plant.state(0).x, 0.5 + 0.01 * kT * kT / (2 * 25.0), 1e-15);
}

TEST(TablePlantCore, BoundaryFramesAndFramesInBetween) {
  auto sc = scenario();
  Rig boundary_only(sc);
  Rig full(sc, {true});
  ASSERT_EQ(full.plant.frames_per_step(), 20);  // 100 Hz at T = 0.2 s
  for (Step k = 0; k < 6; ++k) {
    const auto b = boundary_only.plant.capture(k);
    ASSERT_EQ(b.size(), 1u);
    EXPECT_EQ(b[0].capture_time, static_cast<double>(k) * kT);
    EXPECT_EQ(b[0].header.step, k);
    EXPECT_EQ(b[0].x, boundary_only.plant.state(0).x);
    EXPECT_FALSE(b[0].occluded);
    full.plant.capture(k);
    for (Rig* r : {&boundary_only, &full}) {
      r->gateway.on_command({0, k, {0.1, 0.05, 0.004}});
      r->plant.apply(r->gateway.step(k)[0].frame);
    }
    EXPECT_TRUE(boundary_only.plant.advance(k).empty()) << "no frames in between";
    EXPECT_EQ(full.plant.advance(k).size(), 19u);
    // The trajectory at the boundaries does not depend on the in-between frames.
    EXPECT_EQ(as_vector(full.plant.state(0)), as_vector(boundary_only.plant.state(0)));
  }
  // Re-run one step to look at the in-between frames.
  Rig again(sc, {true});
  again.plant.capture(0);
  const auto start = again.plant.state(0);
  again.gateway.on_command({0, 0, {0.1, 0.05, 0.004}});
  again.plant.apply(again.gateway.step(0)[0].frame);
  const auto inside = again.plant.advance(0);
  ASSERT_EQ(inside.size(), 19u);
  for (std::size_t j = 0; j < inside.size(); ++j) {
    EXPECT_NEAR(inside[j].capture_time, (static_cast<double>(j) + 1) * 0.01, 1e-15);
  }
  // Halfway: an independent integration of [0, T/2) from the same start.
  devices::ValvePulses half = again.plant.last_pulses(0);
  for (double& on : half.on_time) on = std::min(on, kT / 2);
  half.period = kT / 2;
  const auto& p = again.plant.physics(0);
  const auto mid = devices::integrate_period(p.parameters(), p.thrust_error(), start, half, {});
  EXPECT_NEAR(inside[9].x, mid.x, 1e-12);
  EXPECT_NEAR(inside[9].phi, mid.phi, 1e-12);
}

TEST(TablePlantCore, ValveFramesThatDoNotFitAreRefused) {
  Rig rig(scenario());
  devices::ValveFrame f;
  f.header.step = 0;
  f.period = kT;
  f.valve_count = 6;
  f.on_time[0] = 0.1;
  auto g = f;
  g.header.agent = 3;
  EXPECT_EQ(rig.plant.apply(g), ValveFrameVerdict::unknown_agent);
  g = f;
  g.valve_count = 5;
  EXPECT_EQ(rig.plant.apply(g), ValveFrameVerdict::wrong_valve_count);
  g = f;
  g.period = 0.25;
  EXPECT_EQ(rig.plant.apply(g), ValveFrameVerdict::period_mismatch);
  g = f;
  g.header.step = 1'000'000'000'000;  // one well-formed frame far ahead must not lock the board
  EXPECT_EQ(rig.plant.apply(g), ValveFrameVerdict::too_early);
  g = f;
  g.header.step = 1;
  EXPECT_EQ(rig.plant.apply(g), ValveFrameVerdict::applied);  // waits for step 1
  EXPECT_EQ(rig.plant.apply(f), ValveFrameVerdict::late) << "older than the frame kept";
  rig.plant.advance(0);
  EXPECT_EQ(rig.plant.counters(0).missing_steps, 1u);
  EXPECT_EQ(rig.plant.last_pulses(0).on_time[0], 0.0);
  EXPECT_EQ(rig.plant.apply(f), ValveFrameVerdict::late) << "step 0 is done";
  rig.plant.advance(1);
  EXPECT_EQ(rig.plant.last_pulses(0).on_time[0], 0.1) << "the step-1 frame was kept for step 1";
  EXPECT_EQ(rig.plant.counters(0).missing_steps, 1u);
}

TEST(TablePlantCore, OccludedFramesFollowTheViconModel) {
  auto sc = scenario();
  sc.plant.vicon.dropout = 0.5;
  Rig rig(sc);
  int occluded = 0;
  for (Step k = 0; k < 200; ++k) {
    const auto f = rig.plant.capture(k);
    if (f[0].occluded) {
      ++occluded;
      EXPECT_EQ(f[0].x, 0.0);
      EXPECT_FALSE(std::signbit(f[0].x));
    }
    EXPECT_FALSE(devices::check(f[0]).has_value());
    rig.plant.advance(k);
  }
  EXPECT_GT(occluded, 60);
  EXPECT_LT(occluded, 140);
  EXPECT_EQ(rig.plant.counters(0).occluded_frames, static_cast<std::uint64_t>(occluded));
}

}  // namespace
}  // namespace smcpc::runtime
