// The paper's layout, layout validation and the frames of eqs 2-3.

#include "smcpc/devices/thrusters.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "expect_throw_message.hpp"

namespace smcpc::devices {
namespace {

using testing::expect_invalid_argument;

void expect_vector_near(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol) {
  EXPECT_LE((a - b).cwiseAbs().maxCoeff(), tol)
      << "got " << a.transpose() << ", want " << b.transpose();
}

TEST(Thruster, PaperLayoutGivesTheWrenchesOfTheHeaderTable) {
  const ThrusterLayout layout = paper_layout();
  ASSERT_EQ(layout.thrusters.size(), 6u);
  // By hand: 0.25 N per valve, 0.15 m lever arm -> 0.0375 N m.
  const Eigen::Vector3d want[6] = {{0, 0.25, 0},  {0.25, 0, 0.0375},  {-0.25, 0, -0.0375},
                                   {0, -0.25, 0}, {-0.25, 0, 0.0375}, {0.25, 0, -0.0375}};
  for (int i = 0; i < 6; ++i) {
    SCOPED_TRACE("thruster " + std::to_string(i + 1));
    expect_vector_near(thruster_wrench(layout.thrusters[static_cast<std::size_t>(i)]), want[i],
                       1e-15);
    EXPECT_DOUBLE_EQ(layout.thrusters[static_cast<std::size_t>(i)].force, 0.25);
    EXPECT_DOUBLE_EQ(layout.thrusters[static_cast<std::size_t>(i)].min_pulse, 0.005);
  }
  // Thrusters 1 and 4 have no lever arm; all nozzles sit on the 0.15 m rim.
  EXPECT_EQ(lever_arm(layout.thrusters[0]), 0.0);
  EXPECT_EQ(lever_arm(layout.thrusters[3]), 0.0);
  for (const Thruster& t : layout.thrusters) EXPECT_NEAR(t.position.norm(), 0.15, 1e-15);
  EXPECT_NO_THROW(validate_layout(layout));
}

TEST(Thruster, ValidateRejectsEmptyAndOversizedLayouts) {
  expect_invalid_argument([] { validate_layout(ThrusterLayout{}); }, {"empty"});
  ThrusterLayout big = paper_layout();
  while (big.thrusters.size() <= kMaxThrusters) big.thrusters.push_back(big.thrusters[0]);
  expect_invalid_argument([&] { validate_layout(big); }, {"17 thrusters", "at most 16"});
}

TEST(Thruster, ValidateNamesTheThrusterAndTheFault) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  {
    ThrusterLayout l = paper_layout();
    l.thrusters[2].position.x() = nan;
    expect_invalid_argument([&] { validate_layout(l); }, {"thruster 3", "index 2", "position"});
  }
  {
    ThrusterLayout l = paper_layout();
    l.thrusters[1].direction.y() = inf;
    expect_invalid_argument([&] { validate_layout(l); }, {"thruster 2", "direction", "finite"});
  }
  {
    ThrusterLayout l = paper_layout();
    l.thrusters[4].direction = Eigen::Vector2d(-1.0, 1e-4);  // norm 1 + 5e-9
    expect_invalid_argument([&] { validate_layout(l); }, {"thruster 5", "not a unit vector"});
  }
  {
    ThrusterLayout l = paper_layout();
    l.thrusters[5].force = 0.0;
    expect_invalid_argument([&] { validate_layout(l); }, {"thruster 6", "force 0", "> 0"});
  }
  {
    ThrusterLayout l = paper_layout();
    l.thrusters[0].force = nan;
    expect_invalid_argument([&] { validate_layout(l); }, {"thruster 1", "force"});
  }
  {
    ThrusterLayout l = paper_layout();
    l.thrusters[3].min_pulse = -0.001;
    expect_invalid_argument([&] { validate_layout(l); }, {"thruster 4", "min_pulse", ">= 0"});
  }
  {
    // A direction off unit by 5e-10 is within tolerance.
    ThrusterLayout l = paper_layout();
    l.thrusters[4].direction = Eigen::Vector2d(-(1.0 + 5e-10), 0.0);
    EXPECT_NO_THROW(validate_layout(l));
  }
}

TEST(Thruster, ValidateRejectsLayoutsThatDoNotPositivelySpan) {
  {
    // Without thruster 4 nothing pushes along -Y_b.
    ThrusterLayout l = paper_layout();
    l.thrusters.erase(l.thrusters.begin() + 3);
    expect_invalid_argument([&] { validate_layout(l); }, {"-f_yb", "positively span"});
  }
  {
    // Without 2 and 5 only 3 and 6 make torque, both clockwise: a pure +X_b
    // force (6 with its torque cancelled) is already out of reach.
    ThrusterLayout l = paper_layout();
    l.thrusters.erase(l.thrusters.begin() + 4);
    l.thrusters.erase(l.thrusters.begin() + 1);
    expect_invalid_argument([&] { validate_layout(l); }, {"+f_xb", "positively span"});
  }
  {
    // Four thrusters along one line through the centre: no Y force at all.
    ThrusterLayout l;
    for (int i = 0; i < 4; ++i) {
      Thruster t;
      t.direction = Eigen::Vector2d(i % 2 == 0 ? 1.0 : -1.0, 0.0);
      l.thrusters.push_back(t);
    }
    expect_invalid_argument([&] { validate_layout(l); }, {"f_yb"});
  }
}

// Three counter-clockwise tangential thrusters at 120 degrees on an r = 0.1 m
// circle (directions at 90, 210, 330 degrees) plus one clockwise thruster
// pushing +Y at (-x, 0), lever arm x. Cancelling the fourth's unit force with
// the three takes weights summing to at least 2 (the triangle of their
// directions has inradius 1/2, and -Y points at an edge midpoint), which give
// a torque of at least 2 r: all four balance with positive weights, i.e. the
// set positively spans R^3, only if x > 2 r.
ThrusterLayout four_thrusters(double x) {
  ThrusterLayout l;
  const double r = 0.1;
  for (int i = 0; i < 3; ++i) {
    const double a = 2.0 * std::numbers::pi * i / 3.0;
    Thruster t;
    t.position = r * Eigen::Vector2d(std::cos(a), std::sin(a));
    t.direction = Eigen::Vector2d(-std::sin(a), std::cos(a));
    l.thrusters.push_back(t);
  }
  Thruster cw;
  cw.position = Eigen::Vector2d(-x, 0.0);
  cw.direction = Eigen::Vector2d(0.0, 1.0);
  l.thrusters.push_back(cw);
  return l;
}

TEST(Thruster, ValidateDecidesMinimalFourThrusterLayouts) {
  EXPECT_NO_THROW(validate_layout(four_thrusters(0.3)));
  EXPECT_NO_THROW(validate_layout(four_thrusters(0.21)));
  expect_invalid_argument([] { validate_layout(four_thrusters(0.19)); }, {"positively span"});
  expect_invalid_argument([] { validate_layout(four_thrusters(0.1)); }, {"positively span"});
}

TEST(Thruster, RotationFollowsEquationsTwoAndThree) {
  // Turned 90 degrees counter-clockwise: X_b points along +Y, Y_b along -X.
  const double phi = std::numbers::pi / 2.0;
  expect_vector_near(inertial_from_body(Eigen::Vector3d(1, 0, 0.3), phi), {0, 1, 0.3}, 1e-15);
  expect_vector_near(inertial_from_body(Eigen::Vector3d(0, 1, 0), phi), {-1, 0, 0}, 1e-15);
  expect_vector_near(body_from_inertial(Eigen::Vector3d(1, 0, -0.2), phi), {0, -1, -0.2}, 1e-15);
  // 30 degrees by hand: cos = sqrt(3)/2, sin = 1/2.
  const double c = std::sqrt(3.0) / 2.0;
  const Eigen::Matrix3d r = rotation_body_to_inertial(std::numbers::pi / 6.0);
  Eigen::Matrix3d want;
  want << c, -0.5, 0, 0.5, c, 0, 0, 0, 1;
  EXPECT_LE((r - want).cwiseAbs().maxCoeff(), 1e-15);
  const Eigen::Vector3d w(0.3, -0.2, 0.05);
  expect_vector_near(inertial_from_body(w, 0.7), rotation_body_to_inertial(0.7) * w, 1e-15);
  expect_vector_near(body_from_inertial(inertial_from_body(w, 0.7), 0.7), w, 1e-15);
}

}  // namespace
}  // namespace smcpc::devices
