// One ABS in closed loop through the device models and REAL UDP sockets on
// 127.0.0.1 (ephemeral ports), in lockstep, in one process:
//
//   TablePlantCore --pose frames--> SensorGatewayCore --PoseSample--> bus
//        ^                                                             |
//        +--valve frames-- ActuatorGatewayCore <--CommandSample-- controller
//
// The controller side is the in-process bus. Every frame is acknowledged and
// resent after its timeout; a lossy "wire" (FrameLink::set_loss) drops every
// 5th datagram the plant sends, every 7th of the gateway and every 3rd ack of
// the sensor gateway, so resends and duplicates really happen. Lockstep makes
// the run independent of all that: it must equal, bit for bit, the in-process
// run of the same scenario (LockstepSimulation, plant.model: table).

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "scenarios.hpp"
#include "smcpc/devices/frame_link.hpp"
#include "smcpc/devices/thrusters.hpp"
#include "smcpc/runtime/actuator_gateway_core.hpp"
#include "smcpc/runtime/agent_plan.hpp"
#include "smcpc/runtime/controller_component.hpp"
#include "smcpc/runtime/device_config.hpp"
#include "smcpc/runtime/lockstep_simulation.hpp"
#include "smcpc/runtime/sensor_gateway_core.hpp"
#include "smcpc/runtime/table_plant_core.hpp"
#include "smcpc/runtime/trajectory.hpp"
#include "smcpc/transport/inprocess_bus.hpp"

namespace smcpc::runtime {
namespace {

using namespace std::chrono_literals;
using devices::FrameLink;
using devices::FrameType;
using devices::UdpSocket;

constexpr double kDuration = 200.0;  // [s] 1000 steps
const control::AgentReference kStep{control::StepRef{0.0, 1.0, 0.0},
                                    control::StepRef{0.0, -0.5, 0.0},
                                    control::StepRef{0.0, 0.3, 0.0}};

// Drops every n-th datagram a link sends (first sends, resends and acks alike).
auto every(int n) {
  return [n, count = 0](std::span<const std::uint8_t>) mutable { return ++count % n == 0; };
}

devices::FrameLinkOptions link_options(const char* name, std::vector<FrameType> takes) {
  devices::FrameLinkOptions o;
  o.name = name;
  o.agents = {0};
  o.takes = std::move(takes);
  o.reliable = true;
  o.resend_timeout = 2ms;
  o.max_resends = 50;
  return o;
}

struct UdpLoop {
  config::Scenario sc;
  transport::InProcessBus bus;
  Recorder recorder;
  TablePlantCore plant;
  SensorGatewayCore sensor;
  ActuatorGatewayCore gateway;
  ControllerComponent controller;
  FrameLink plant_link;
  FrameLink sensor_link;
  FrameLink gateway_link;

  explicit UdpLoop(const config::Scenario& s)
      : sc(s),
        recorder(sc, bus),
        plant(sc, bus),
        sensor(sensor_agents(sc), sensor_options(sc), bus),
        gateway(gateway_agents(sc, thruster_layout(sc)), gateway_options(sc)),
        controller(plan_agents(sc)[0], bus),
        plant_link(UdpSocket::bind("127.0.0.1", 0), link_options("test.plant", {FrameType::valve}),
                   [this](const devices::Frame& f, const devices::Ipv4Endpoint&) {
                     plant.apply(std::get<devices::ValveFrame>(f));
                   }),
        sensor_link(UdpSocket::bind("127.0.0.1", 0), link_options("test.sensor", {FrameType::pose}),
                    [this](const devices::Frame& f, const devices::Ipv4Endpoint&) {
                      sensor.on_frame(std::get<devices::PoseFrame>(f));
                    }),
        gateway_link(UdpSocket::bind("127.0.0.1", 0), link_options("test.gateway", {}), nullptr) {
    bus.subscribe(
        Handler<CommandSample>([this](const CommandSample& c) { gateway.on_command(c); }));
    bus.subscribe(Handler<PoseSample>([this](const PoseSample& p) { gateway.on_pose(p); }));
  }

  // Pumps every link until `sender` has nothing unacked: at most 20000
  // rounds and 5 s (a lockstep frame is normally settled in one round).
  ::testing::AssertionResult settle(FrameLink& sender, Step k, const char* what) {
    const auto deadline = std::chrono::steady_clock::now() + 5s;
    for (int round = 0; round < 20000; ++round) {
      if (sender.outstanding() == 0) return ::testing::AssertionSuccess();
      if (std::chrono::steady_clock::now() > deadline) break;
      plant_link.pump(100us);
      sensor_link.pump(100us);
      gateway_link.pump(100us);
    }
    return ::testing::AssertionFailure()
           << "step " << k << ": " << what << " still unacknowledged after 5 s ("
           << sender.sender().counters().resent << " resends so far)";
  }

  void run() {
    const Step steps = sc.timing.steps();
    for (Step k = 0; k < steps; ++k) {
      for (const auto& f : plant.capture(k)) plant_link.send(f, sensor_link.local_endpoint());
      ASSERT_TRUE(settle(plant_link, k, "pose frame"));
      sensor.publish(k);
      controller.step(k);
      for (const auto& out : gateway.step(k)) {
        gateway_link.send(out.frame, plant_link.local_endpoint());
      }
      ASSERT_TRUE(settle(gateway_link, k, "valve frame"));
      for (const auto& f : plant.advance(k)) sensor.on_frame(f);  // none in lockstep
    }
  }
};

runtime::Trajectory in_process(const config::Scenario& sc) {
  transport::InProcessBus bus;
  LockstepSimulation sim(sc, bus);
  sim.run();
  return sim.trajectory();
}

double worst_error(const Trajectory& tr, int axis, Step from, Step to) {
  double worst = 0.0;
  for (Step k = from; k < to; ++k) worst = std::max(worst, std::abs(tr.error(k, 0, axis)));
  return worst;
}

TEST(ClosedLoopUdp, SingleAbsTracksAStepThroughPlantGatewaysAndLoopback) {
  const auto sc = smcpc::testing::single_abs(kDuration, kStep);
  UdpLoop loop(sc);
  loop.plant_link.set_loss(every(5));
  loop.gateway_link.set_loss(every(7));
  loop.sensor_link.set_loss(every(3));
  const auto t0 = std::chrono::steady_clock::now();
  loop.run();
  if (HasFatalFailure()) return;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto& tr = loop.recorder.trajectory();
  ASSERT_EQ(loop.recorder.missing_rows(), 0u);

  // The links recovered every loss, and only by resending.
  for (const FrameLink* l : {&loop.plant_link, &loop.gateway_link}) {
    EXPECT_EQ(l->sender().counters().lost, 0u);
    EXPECT_GT(l->sender().counters().resent, 0u);
    EXPECT_GT(l->injected_losses(), 0u);
  }
  EXPECT_GT(loop.sensor_link.receiver().count(devices::RejectReason::duplicate), 0u)
      << "lost acks should have made duplicates";
  EXPECT_EQ(loop.sensor_link.receiver().accepted(), static_cast<std::uint64_t>(tr.steps));
  EXPECT_EQ(loop.plant_link.receiver().count(devices::RejectReason::bad_checksum), 0u);
  EXPECT_EQ(loop.gateway.counters(0).fail_safe_entries, 0u);
  EXPECT_EQ(loop.gateway.counters(0).fresh_steps, static_cast<std::uint64_t>(tr.steps - 1));
  EXPECT_EQ(loop.sensor.counters(0).missing, 0u);

  // Tolerances. The control-core tests (closed_loop_test.cpp StepResponse,
  // integration simulation_test.cpp) hold a noiseless step to 1e-6 and the
  // sliding variable to 1e-9, with a plant that applies any force exactly.
  // The pulses themselves cost nothing: with ideal valves (no minimum pulse)
  // the table loop still tracks to 1e-9 (IdealValvesKeepTheControlCoreTolerance
  // below). What the valves cannot do is a short pulse: an on-time under
  // half the 5 ms minimum is dropped, one above it is stretched to 5 ms. So
  // the smallest change of rate is the minimum impulse bit of a valve pair,
  //   dv = 2 x 0.25 N x 5 ms / 19.5 kg = 1.3e-4 m/s,
  //   dw = 2 x 0.25 N x 0.15 m x 5 ms / 0.198 kg m^2 = 1.9e-3 rad/s,
  // and below the dead band (valve force < 3.1e-3 N) nothing fires while the
  // observer credits itself with the small forces it commanded. The loop
  // settles into a limit cycle: the body drifts at about one impulse bit for
  // some ten seconds (the observer's time to see it) before the next pulse,
  // i.e. ~1.3e-3 m and ~0.02 rad. Measured over the last 50 s: 1.0e-3 m,
  // 1.15e-3 m, 1.35e-2 rad (up to 0.021 rad in 600 s runs). The bounds are
  // the impulse-bit estimate with margin: 3e-3 m and 0.03 rad.
  const Step settled = tr.steps - 250;  // the last 50 s
  const double ex = worst_error(tr, 0, settled, tr.steps);
  const double ey = worst_error(tr, 1, settled, tr.steps);
  const double ephi = worst_error(tr, 2, settled, tr.steps);
  std::printf(
      "closed loop over UDP: %lld steps in %.2f s wall; steady-state |e| x=%.3g m "
      "y=%.3g m phi=%.3g rad; resends plant=%llu gateway=%llu\n",
      static_cast<long long>(tr.steps), wall, ex, ey, ephi,
      static_cast<unsigned long long>(loop.plant_link.sender().counters().resent),
      static_cast<unsigned long long>(loop.gateway_link.sender().counters().resent));
  EXPECT_LT(ex, 3e-3);
  EXPECT_LT(ey, 3e-3);
  EXPECT_LT(ephi, 0.03);
  // And it did move: the step was 1 m, -0.5 m, 0.3 rad.
  EXPECT_GT(worst_error(tr, 0, 0, 10), 0.9);

  // Lockstep: the same numbers as the in-process devices, bit for bit.
  const auto ref = in_process(sc);
  ASSERT_EQ(ref.steps, tr.steps);
  for (Step k = 0; k < tr.steps; ++k) {
    ASSERT_EQ(tr.at(k, 0).state, ref.at(k, 0).state) << "step " << k;
    ASSERT_EQ(tr.at(k, 0).input, ref.at(k, 0).input) << "step " << k;
  }
}

TEST(ClosedLoopUdp, IdealValvesKeepTheControlCoreTolerance) {
  // The same loop with min_pulse = 0 (any on-time realisable): leading-edge
  // pulses shift the position within a step and the attitude turns while
  // the valves fire, but the observer absorbs both and the step is held to
  // the control-core tests' 1e-6 (measured: 1.3e-9 m, 2.3e-10 m, 3e-14 rad).
  // In process: the UDP path gives the same numbers bit for bit (above).
  auto sc = smcpc::testing::single_abs(kDuration, kStep);
  for (const auto& t : devices::paper_layout().thrusters) {
    config::ThrusterConfig c;
    c.position = {t.position.x(), t.position.y()};
    c.direction = {t.direction.x(), t.direction.y()};
    c.force = t.force;
    c.min_pulse = 0.0;
    sc.plant.thrusters.push_back(c);
  }
  const auto tr = in_process(sc);
  const Step settled = tr.steps - 250;
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_LT(worst_error(tr, axis, settled, tr.steps), 1e-6) << "axis " << axis;
  }
}

}  // namespace
}  // namespace smcpc::runtime
