// Rigid-body motion of one ABS over a period of valve pulses.
//
// The reference used below is written independently of the library's RK4:
// on each piece between valve edges the attitude is the exact quadratic and
// the translation is the exact double integral of R(phi(t)) F_b / m, taken by
// composite Simpson quadrature on 20000 intervals (error ~1e-18 here):
//   v(b) = v(a) + int_a^b acc,   p(b) = p(a) + v(a) (b - a) + int_a^b (b - t) acc.

#include "smcpc/devices/table.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "expect_throw_message.hpp"

namespace smcpc::devices {
namespace {

using testing::expect_invalid_argument;

BodyState reference_period(const TableParameters& params, const std::vector<double>& err,
                           const BodyState& s0, const ValvePulses& pulses,
                           const Eigen::Vector2d& f_ext, double tau_ext, int intervals = 20000) {
  std::vector<double> edges{0.0, pulses.period};
  for (const double t : pulses.on_time)
    if (t > 0.0 && t < pulses.period) edges.push_back(t);
  std::sort(edges.begin(), edges.end());
  BodyState s = s0;
  for (std::size_t e = 0; e + 1 < edges.size(); ++e) {
    const double a = edges[e];
    const double L = edges[e + 1] - a;
    if (L <= 0.0) continue;
    const double mid = a + 0.5 * L;
    Eigen::Vector2d fb = Eigen::Vector2d::Zero();
    double tau = tau_ext;
    for (std::size_t i = 0; i < pulses.on_time.size(); ++i) {
      if (!(mid < pulses.on_time[i])) continue;  // open at the middle of the piece
      const Thruster& t = params.layout.thrusters[i];
      const double f = t.force * (1.0 + (err.empty() ? 0.0 : err[i]));
      fb += f * t.direction;
      tau += f * (t.position.x() * t.direction.y() - t.position.y() * t.direction.x());
    }
    const double alpha = tau / params.inertia;
    const auto acc = [&](double t) {
      const double phi = s.phi + s.omega * t + 0.5 * alpha * t * t;
      const double c = std::cos(phi), sn = std::sin(phi);
      return Eigen::Vector2d((c * fb.x() - sn * fb.y() + f_ext.x()) / params.mass,
                             (sn * fb.x() + c * fb.y() + f_ext.y()) / params.mass);
    };
    Eigen::Vector2d dv = Eigen::Vector2d::Zero();
    Eigen::Vector2d dp = Eigen::Vector2d::Zero();
    const double h = L / intervals;
    for (int k = 0; k <= intervals; ++k) {
      const double t = k * h;
      const double w = (k == 0 || k == intervals) ? 1.0 : (k % 2 == 1 ? 4.0 : 2.0);
      const Eigen::Vector2d q = acc(t);
      dv += w * q;
      dp += w * (L - t) * q;
    }
    dv *= h / 3.0;
    dp *= h / 3.0;
    s.x += s.v_x * L + dp.x();
    s.y += s.v_y * L + dp.y();
    s.v_x += dv.x();
    s.v_y += dv.y();
    s.phi += s.omega * L + 0.5 * alpha * L * L;
    s.omega += alpha * L;
  }
  return s;
}

double max_difference(const BodyState& a, const BodyState& b) {
  return std::max({std::abs(a.x - b.x), std::abs(a.y - b.y), std::abs(a.phi - b.phi),
                   std::abs(a.v_x - b.v_x), std::abs(a.v_y - b.v_y), std::abs(a.omega - b.omega)});
}

TEST(Table, PulsesWithoutTorqueMatchTheImpulseAndTheLeadingEdgeClosedForm) {
  TableParameters params;  // paper numbers: 19.5 kg
  const double T = 0.2;
  const double m = params.mass;
  // Thruster 1 for 53 ms, 2 and 6 together for 117 ms: their torques cancel,
  // so phi stays put; neither edge is on a multiple of T / 10.
  const ValvePulses pulses{{0.053, 0.117, 0.0, 0.0, 0.0, 0.117}, T};
  const BodyState s0{0.5, 1.2, 0.3, 0.01, -0.02, 0.0};
  const BodyState s1 = integrate_period(params, {}, s0, pulses, {});
  EXPECT_EQ(s1.phi, s0.phi);
  EXPECT_EQ(s1.omega, 0.0);
  const double c = std::cos(0.3), sn = std::sin(0.3);
  const auto to_inertial = [&](double bx, double by) {
    return Eigen::Vector2d(c * bx - sn * by, sn * bx + c * by);
  };
  // Velocity: the impulse, same as a constant force f * t_on / T held over T.
  const Eigen::Vector3d mean = mean_body_wrench(pulses, params.layout);
  const Eigen::Vector2d dv = to_inertial(mean.x(), mean.y()) * T / m;
  EXPECT_NEAR(s1.v_x - s0.v_x, dv.x(), 1e-9);
  EXPECT_NEAR(s1.v_y - s0.v_y, dv.y(), 1e-9);
  // Position: each leading-edge pulse of force F and width t moves the body
  // by F t (T - t / 2) / m, not by the constant-force F t T / (2 m).
  const Eigen::Vector2d f1 = to_inertial(0.0, 0.25), f26 = to_inertial(0.5, 0.0);
  const Eigen::Vector2d pulse_dp =
      (f1 * 0.053 * (T - 0.053 / 2) + f26 * 0.117 * (T - 0.117 / 2)) / m;
  EXPECT_NEAR(s1.x - s0.x - s0.v_x * T, pulse_dp.x(), 1e-9);
  EXPECT_NEAR(s1.y - s0.y - s0.v_y * T, pulse_dp.y(), 1e-9);
  const Eigen::Vector2d constant_dp = to_inertial(mean.x(), mean.y()) * T * T / (2 * m);
  EXPECT_GT((pulse_dp - constant_dp).norm(), 1e-4);  // the difference is real (0.13 mm)
}

TEST(Table, TorquePulsesMatchAFineReferenceIntegration) {
  TableParameters params;
  params.min_substeps = 200;
  const std::vector<double> err{0.02, -0.03, 0.0, 0.05, 0.01, -0.01};
  // Unbalanced X pulses: torque on and off during the period while the ABS
  // already spins at 0.8 rad/s.
  const ValvePulses pulses{{0.03, 0.17, 0.0, 0.11, 0.06, 0.2}, 0.2};
  const BodyState s0{0.1, -0.3, -0.4, 0.02, 0.01, 0.8};
  const Eigen::Vector2d f_ext(0.003, -0.002);
  const double tau_ext = 1e-4;
  const BodyState got = integrate_period(params, err, s0, pulses, {f_ext, tau_ext});
  const BodyState want = reference_period(params, err, s0, pulses, f_ext, tau_ext);
  EXPECT_LE(max_difference(got, want), 1e-9);
  // The test is sensitive: rotating the mean force by phi at the start (the
  // discrete model's view) is off by far more.
  const Eigen::Vector3d mean = mean_body_wrench(pulses, params.layout);
  const double c = std::cos(s0.phi), sn = std::sin(s0.phi);
  const double vx_linear = s0.v_x + (c * mean.x() - sn * mean.y() + f_ext.x()) * 0.2 / params.mass;
  EXPECT_GT(std::abs(vx_linear - want.v_x), 1e-5);
}

// Default settings on the paper's numbers (Table 1 ABS 1: 19.5 kg, 0.198 kg
// m^2; T = 0.2 s from config/paper-experiment.yaml): 10 sub-steps of at most
// 20 ms. phi and omega come out exact (quadratic in t); the translation error
// is RK4's h^4 term, of order T h^4 (F / m) (|omega| + alpha T)^4 / 2880 =
// 0.2 * 0.02^4 * (0.5 / 19.5) * 1.08^4 / 2880 ~ 4e-13 for |omega| = 1 rad/s
// (ten times the experiment's rates), F = 0.5 N, alpha = 0.38 rad/s^2; the
// worst case below measures 6.5e-13. 1e-11 leaves a factor 15 for the
// constant, is eight orders below VICON's millimetre noise, and still fails
// if an order is lost (2 sub-steps give 1.2e-10, RK2 far more).
TEST(Table, DefaultSubstepsAreAccurateOnThePaperNumbers) {
  const TableParameters params;
  ASSERT_EQ(params.min_substeps, 10);
  const std::vector<ValvePulses> cases{{{0.0, 0.2, 0.0, 0.0, 0.2, 0.0}, 0.2},  // full torque
                                       {{0.2, 0.2, 0.0, 0.0, 0.0, 0.07}, 0.2},
                                       {{0.013, 0.0, 0.2, 0.15, 0.0, 0.005}, 0.2}};
  for (const double omega : {-1.0, 0.05, 0.5, 1.0}) {
    for (const ValvePulses& p : cases) {
      const BodyState s0{1.0, 2.0, 0.0942477796076938, -0.007, 0.0, omega};
      const double e = max_difference(integrate_period(params, {}, s0, p, {}),
                                      reference_period(params, {}, s0, p, {}, 0.0));
      EXPECT_LE(e, 1e-11) << "omega " << omega;
    }
  }
}

TEST(Table, ConstantDisturbanceGivesTheBallisticResult) {
  TableDisturbance d;
  d.constant_force = Eigen::Vector2d(0.02, -0.01);  // a tilted table
  d.constant_torque = 2e-4;
  TablePlant plant(TableParameters{}, d);
  const ValvePulses shut{std::vector<double>(6, 0.0), 0.2};
  const BodyState s0{0.5, 0.7, 0.1, 0.003, -0.004, 0.02};
  BodyState s = s0;
  const int steps = 50;
  for (int k = 0; k < steps; ++k) s = plant.advance(s, shut);
  const double t = steps * 0.2, m = 19.5, J = 0.198;
  EXPECT_NEAR(s.x, 0.5 + 0.003 * t + 0.02 * t * t / (2 * m), 1e-12);
  EXPECT_NEAR(s.y, 0.7 - 0.004 * t - 0.01 * t * t / (2 * m), 1e-12);
  EXPECT_NEAR(s.v_x, 0.003 + 0.02 * t / m, 1e-14);
  EXPECT_NEAR(s.v_y, -0.004 - 0.01 * t / m, 1e-14);
  EXPECT_NEAR(s.phi, 0.1 + 0.02 * t + 2e-4 * t * t / (2 * J), 1e-12);
  EXPECT_NEAR(s.omega, 0.02 + 2e-4 * t / J, 1e-14);
}

TEST(Table, ExplicitThrustErrorScalesItsValve) {
  TableDisturbance d;
  d.thrust_error = {0.1, 0.0, 0.0, -0.2, 0.0, 0.0};
  TablePlant plant(TableParameters{}, d);
  // Thruster 1 (+Y_b) open all period at phi = 0: 1.1 * 0.25 N for 0.2 s.
  BodyState s = plant.advance({}, ValvePulses{{0.2, 0, 0, 0, 0, 0}, 0.2});
  EXPECT_NEAR(s.v_y, 1.1 * 0.25 * 0.2 / 19.5, 1e-15);
  s = plant.advance({}, ValvePulses{{0, 0, 0, 0.2, 0, 0}, 0.2});
  EXPECT_NEAR(s.v_y, -0.8 * 0.25 * 0.2 / 19.5, 1e-15);
}

TEST(Table, SameSeedGivesTheSameRunAndAnotherSeedAnother) {
  const auto run = [](std::uint64_t seed) {
    TableDisturbance d;
    d.random_force_sigma = 0.01;
    d.thrust_error_sigma = 0.05;
    d.seed = seed;
    TablePlant plant(TableParameters{}, d);
    const ValvePulses p{{0.03, 0.17, 0.0, 0.11, 0.06, 0.2}, 0.2};
    BodyState s;
    for (int k = 0; k < 50; ++k) s = plant.advance(s, p);
    return std::pair{s,
                     std::vector<double>(plant.thrust_error().begin(), plant.thrust_error().end())};
  };
  const auto [a, ea] = run(42);
  const auto [b, eb] = run(42);
  const auto [c, ec] = run(43);
  EXPECT_EQ(ea, eb);
  EXPECT_NE(ea, ec);
  EXPECT_EQ(max_difference(a, b), 0.0);  // bit for bit
  EXPECT_GT(max_difference(a, c), 1e-6);
  for (const double e : ea) EXPECT_NE(e, 0.0);
}

TEST(Table, RandomForceIsHeldOverEachPeriodWithTheGivenSigma) {
  TableDisturbance d;
  d.random_force_sigma = 0.02;
  d.seed = 2024;
  TablePlant plant(TableParameters{}, d);
  const ValvePulses shut{std::vector<double>(6, 0.0), 0.2};
  const int n = 4000;
  const double T = 0.2, m = 19.5;
  double sum_x = 0, sum_y = 0, sq_x = 0, sq_y = 0;
  for (int k = 0; k < n; ++k) {
    const BodyState s = plant.advance({}, shut);
    // From rest: held constant over the period iff x = v T / 2.
    EXPECT_NEAR(s.x, s.v_x * T / 2, 1e-16);
    EXPECT_NEAR(s.y, s.v_y * T / 2, 1e-16);
    const double fx = s.v_x * m / T, fy = s.v_y * m / T;
    EXPECT_NEAR(fx, plant.last_random_force().x(), 1e-14);
    sum_x += fx;
    sum_y += fy;
    sq_x += fx * fx;
    sq_y += fy * fy;
  }
  const double se_mean = 0.02 / std::sqrt(n), se_std = 0.02 / std::sqrt(2.0 * n);
  EXPECT_NEAR(sum_x / n, 0.0, 5 * se_mean);
  EXPECT_NEAR(sum_y / n, 0.0, 5 * se_mean);
  EXPECT_NEAR(std::sqrt(sq_x / n - (sum_x / n) * (sum_x / n)), 0.02, 5 * se_std);
  EXPECT_NEAR(std::sqrt(sq_y / n - (sum_y / n) * (sum_y / n)), 0.02, 5 * se_std);
}

TEST(Table, DrawnThrustErrorsHaveTheGivenSigma) {
  const double sigma = 0.05;
  double sum = 0, sq = 0;
  int n = 0;
  for (std::uint64_t seed = 0; seed < 500; ++seed) {
    TableDisturbance d;
    d.thrust_error_sigma = sigma;
    d.seed = seed;
    const TablePlant plant(TableParameters{}, d);
    for (const double e : plant.thrust_error()) {
      sum += e;
      sq += e * e;
      ++n;
    }
  }
  EXPECT_NEAR(sum / n, 0.0, 5 * sigma / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(sq / n), sigma, 5 * sigma / std::sqrt(2.0 * n));
  // No sigma, no error.
  const TablePlant quiet{TableParameters{}};
  for (const double e : quiet.thrust_error()) EXPECT_EQ(e, 0.0);
}

TEST(Table, RejectsBadParametersAndMismatchedPulses) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  TableParameters p;
  p.mass = 0.0;
  expect_invalid_argument([&] { TablePlant{p}; }, {"mass 0", "[kg]"});
  p = {};
  p.inertia = nan;
  expect_invalid_argument([&] { TablePlant{p}; }, {"inertia"});
  p = {};
  p.min_substeps = 0;
  expect_invalid_argument([&] { TablePlant{p}; }, {"min_substeps 0"});
  p = {};
  p.layout.thrusters[2].force = -0.1;
  expect_invalid_argument([&] { TablePlant{p}; }, {"thruster 3", "force"});
  TableDisturbance d;
  d.thrust_error = {0.0, 0.0};
  expect_invalid_argument([&] { TablePlant(TableParameters{}, d); }, {"2 entries", "6 thrusters"});
  d.thrust_error = {0, 0, 0, 0, -1.5, 0};
  expect_invalid_argument([&] { TablePlant(TableParameters{}, d); }, {"thruster 5", "-1.5"});
  d = {};
  d.random_force_sigma = -0.1;
  expect_invalid_argument([&] { TablePlant(TableParameters{}, d); }, {"random_force_sigma"});
  d = {};
  d.constant_force.x() = nan;
  expect_invalid_argument([&] { TablePlant(TableParameters{}, d); }, {"constant_force"});
  TablePlant plant{TableParameters{}};
  expect_invalid_argument(
      [&] {
        plant.advance({}, ValvePulses{std::vector<double>(5, 0.0), 0.2});
      },
      {"5 on-times", "6 thrusters"});
  expect_invalid_argument(
      [&] {
        plant.advance({}, ValvePulses{std::vector<double>(6, 0.0), 0.0});
      },
      {"period"});
}

}  // namespace
}  // namespace smcpc::devices
