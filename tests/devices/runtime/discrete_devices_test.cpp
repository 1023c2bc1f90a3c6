// plant.model: discrete as devices: the ideal actuator gateway (wrench
// frames out), the discrete plant core (wrench frames in, pose frames out)
// and the sensor gateway, against the in-process components they stand in
// for (ActuatorComponent, DiscretePlant). Bit for bit throughout: the frames
// carry the doubles' bit patterns and nothing on the way does arithmetic.
//
// The closed loop at the end wires the paper's formation experiment through
// encode() / FrameReceiver (parse_frame) of every frame and compares its
// trajectory with LockstepSimulation's, row by row, with memcmp.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "smcpc/config/load.hpp"
#include "smcpc/devices/frame_link.hpp"
#include "smcpc/devices/frame_receiver.hpp"
#include "smcpc/devices/frames.hpp"
#include "smcpc/runtime/actuator_component.hpp"
#include "smcpc/runtime/agent_plan.hpp"
#include "smcpc/runtime/command_hold.hpp"
#include "smcpc/runtime/controller_component.hpp"
#include "smcpc/runtime/delay_line.hpp"
#include "smcpc/runtime/device_config.hpp"
#include "smcpc/runtime/discrete_plant.hpp"
#include "smcpc/runtime/discrete_plant_core.hpp"
#include "smcpc/runtime/ideal_gateway_core.hpp"
#include "smcpc/runtime/lockstep_simulation.hpp"
#include "smcpc/runtime/sensor_gateway_core.hpp"
#include "smcpc/runtime/trajectory.hpp"
#include "smcpc/transport/inprocess_bus.hpp"

namespace smcpc::runtime {
namespace {

const std::string kExperiment = SMCPC_SOURCE_DIR "/config/paper-experiment.yaml";

template <std::size_t N>
bool same_bits(const std::array<double, N>& a, const std::array<double, N>& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * N) == 0;
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

bool same_pose(const PoseSample& a, const PoseSample& b) {
  return a.agent == b.agent && a.step == b.step && same_bits(a.x, b.x) && same_bits(a.y, b.y) &&
         same_bits(a.phi, b.phi);
}

bool same_truth(const TruthSample& a, const TruthSample& b) {
  return a.agent == b.agent && a.step == b.step && same_bits(a.state, b.state) &&
         same_bits(a.input, b.input);
}

// What the bus carries, in publication order.
struct Tap {
  std::vector<PoseSample> poses;
  std::vector<TruthSample> truth;
  std::vector<ActuationSample> actuation;
  explicit Tap(Bus& bus) {
    bus.subscribe(Handler<PoseSample>([this](const PoseSample& p) { poses.push_back(p); }));
    bus.subscribe(Handler<TruthSample>([this](const TruthSample& t) { truth.push_back(t); }));
    bus.subscribe(
        Handler<ActuationSample>([this](const ActuationSample& a) { actuation.push_back(a); }));
  }
};

// A frame through the wire format and back.
template <typename F>
F over_the_wire(const F& f) {
  const auto bytes = encode(f);
  const devices::ParseResult r = devices::parse_frame(bytes);
  EXPECT_TRUE(r.ok()) << devices::frame_error_name(r.error());
  return std::get<F>(r.frame());
}

// ---------------------------------------------------------------------------
// DiscretePlantCore

TEST(DiscretePlantCore, CapturesAndAdvancesAsDiscretePlantBitForBit) {
  const auto sc = config::load_scenario(kExperiment);
  ASSERT_EQ(sc.plant.model, config::PlantModel::discrete);
  const auto plans = plan_agents(sc);

  transport::InProcessBus bus_ref, bus_dev;
  Tap ref(bus_ref), dev(bus_dev);
  DiscretePlant reference(plans, bus_ref);
  DiscretePlantCore plant(sc, bus_dev);
  SensorGatewayCore sensor(sensor_agents(sc), sensor_options(sc), bus_dev);
  ASSERT_EQ(plant.agents(), 3u);

  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> force(-0.5, 0.5);
  constexpr Step kSteps = 600;
  std::uint64_t skipped = 0;
  for (Step k = 0; k < kSteps; ++k) {
    reference.publish_measurements(k);
    const auto frames = plant.capture(k);
    ASSERT_EQ(frames.size(), 3u);
    for (const auto& f : frames) {
      EXPECT_EQ(f.header.step, k);
      EXPECT_FALSE(f.occluded);
      EXPECT_EQ(f.capture_time, static_cast<double>(k) * sc.timing.sample_time);
      EXPECT_EQ(sensor.on_frame(over_the_wire(f)), PoseFrameFate::candidate);
    }
    EXPECT_EQ(sensor.publish(k), 3u);

    for (AgentId a = 0; a < 3; ++a) {
      // Every 7th step of agent 1 has no input: zero for both plants.
      if (a == 1 && k % 7 == 3) {
        ++skipped;
        continue;
      }
      const double fx = force(rng), fy = (k % 11 == 0) ? -0.0 : force(rng), tz = force(rng) / 10;
      bus_ref.publish(ActuationSample{a, k, fx, fy, tz});
      const devices::WrenchFrame w{
          {static_cast<std::uint16_t>(a), static_cast<std::uint32_t>(k), k}, fx, fy, tz};
      ASSERT_EQ(plant.apply(over_the_wire(w)), WrenchVerdict::applied);
    }
    reference.advance(k);
    plant.advance(k);
  }

  ASSERT_EQ(ref.poses.size(), dev.poses.size());
  for (std::size_t i = 0; i < ref.poses.size(); ++i) {
    ASSERT_TRUE(same_pose(ref.poses[i], dev.poses[i])) << "pose sample " << i;
  }
  ASSERT_EQ(ref.truth.size(), dev.truth.size());
  ASSERT_EQ(ref.truth.size(), static_cast<std::size_t>(3 * kSteps));
  for (std::size_t i = 0; i < ref.truth.size(); ++i) {
    ASSERT_TRUE(same_truth(ref.truth[i], dev.truth[i])) << "truth sample " << i;
  }
  EXPECT_EQ(plant.counters(1).missing_steps, skipped);
  EXPECT_EQ(plant.counters(0).missing_steps, 0u);
  EXPECT_EQ(plant.counters(0).frames[static_cast<std::size_t>(WrenchVerdict::applied)],
            static_cast<std::uint64_t>(kSteps));
  for (AgentId a = 0; a < 3; ++a) {
    EXPECT_EQ(sensor.counters(a).missing, 0u);
    EXPECT_EQ(sensor.counters(a).published, static_cast<std::uint64_t>(kSteps));
  }
  // The plant really moved (the inputs were not all lost on the way).
  EXPECT_NE(plant.state(0)[3], 0.0);
}

TEST(DiscretePlantCore, KeepsAFramePerStepAndRefusesLateAndTooEarlyOnes) {
  const auto sc = config::load_scenario(kExperiment);
  transport::InProcessBus bus;
  Tap tap(bus);
  DiscretePlantCore plant(sc, bus);
  auto wrench = [](std::uint16_t agent, Step step, double fx) {
    return devices::WrenchFrame{{agent, 0, step}, fx, 0.0, 0.0};
  };
  EXPECT_EQ(plant.apply(wrench(3, 0, 1.0)), WrenchVerdict::unknown_agent);
  EXPECT_EQ(plant.apply(wrench(0xFFFF, 0, 1.0)), WrenchVerdict::unknown_agent);
  EXPECT_EQ(plant.unknown_agent_frames(), 2u);
  EXPECT_EQ(plant.apply(wrench(0, -1, 1.0)), WrenchVerdict::late) << "before the first step";
  // Before any step the last one advanced is -1: 64 steps ahead is step 63.
  EXPECT_EQ(plant.apply(wrench(0, 63, 1.0)), WrenchVerdict::applied) << "64 steps ahead is fine";
  EXPECT_EQ(plant.apply(wrench(0, 64, 1.0)), WrenchVerdict::too_early);
  EXPECT_EQ(plant.apply(wrench(0, std::numeric_limits<Step>::max(), 1.0)),
            WrenchVerdict::too_early);
  EXPECT_EQ(plant.apply(wrench(0, 0, 2.0)), WrenchVerdict::applied) << "each step its own frame";
  EXPECT_EQ(plant.apply(wrench(1, 0, 2.0)), WrenchVerdict::applied);
  EXPECT_EQ(plant.apply(wrench(1, 0, 3.0)), WrenchVerdict::applied) << "the later of equal steps";

  plant.advance(0);
  ASSERT_EQ(tap.truth.size(), 3u);
  EXPECT_EQ(tap.truth[0].input[0], 2.0) << "agent 0's frame for step 0 (step 63's waits)";
  EXPECT_EQ(tap.truth[1].input[0], 3.0);
  EXPECT_EQ(tap.truth[2].input[0], 0.0);
  EXPECT_EQ(plant.counters(0).missing_steps, 0u);
  EXPECT_EQ(plant.counters(1).missing_steps, 0u);
  EXPECT_EQ(plant.counters(2).missing_steps, 1u);
  EXPECT_EQ(plant.apply(wrench(1, 0, 1.0)), WrenchVerdict::late) << "step 0 is advanced";
  EXPECT_EQ(plant.apply(wrench(1, 64, 1.0)), WrenchVerdict::applied) << "the window moved";
  EXPECT_EQ(plant.apply(wrench(1, 65, 1.0)), WrenchVerdict::too_early);

  // Step 63's frame is still there when its step comes.
  for (Step k = 1; k < 63; ++k) plant.advance(k);
  tap.truth.clear();
  plant.advance(63);
  EXPECT_EQ(tap.truth[0].input[0], 1.0);
  EXPECT_EQ(plant.counters(0).missing_steps, 62u);

  const auto& c = plant.counters(0);
  EXPECT_EQ(c.frames[static_cast<std::size_t>(WrenchVerdict::applied)], 2u);
  EXPECT_EQ(c.frames[static_cast<std::size_t>(WrenchVerdict::late)], 1u);
  EXPECT_EQ(c.frames[static_cast<std::size_t>(WrenchVerdict::too_early)], 2u);
  EXPECT_THROW(DiscretePlantCore(sc, bus, DiscretePlantOptions{0}), std::invalid_argument);
}

// ---------------------------------------------------------------------------
// IdealActuatorGatewayCore and CommandHold

// ActuatorComponent as it was before CommandHold, written out: the
// independent reference for everything but stale commands.
struct OldActuator {
  DelayLine<CommandSample> line;
  std::optional<CommandSample> latest;
  std::array<double, 3> step(Step k) {
    line.release(k, [this](CommandSample c) { latest = std::move(c); });
    std::array<double, 3> u{0.0, 0.0, 0.0};
    if (latest && !latest->inputs.empty()) {
      const auto elements = static_cast<Step>(latest->inputs.size() / 3);
      const auto e = static_cast<size_t>(std::clamp<Step>(k - latest->step, 0, elements - 1));
      u = {latest->inputs[3 * e], latest->inputs[3 * e + 1], latest->inputs[3 * e + 2]};
    }
    return u;
  }
};

TEST(IdealActuatorGatewayCore, FramesCarryWhatActuatorComponentPublishes) {
  // Random streams: late, early, repeated and out-of-order commands of
  // several lengths, on two agents (the gateway drives 2 and 0, in that order).
  transport::InProcessBus bus;
  Tap tap(bus);
  CommandLinks perfect;  // no network.impairments
  ActuatorComponent component0(0, bus, perfect), component2(2, bus, perfect);
  IdealActuatorGatewayCore gateway({2, 0});
  std::array<OldActuator, 3> old;
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> value(-3.0, 3.0);
  std::uint64_t duplicates = 0, queued = 0, stale = 0;
  constexpr Step kSteps = 3000;
  for (Step k = 0; k < kSteps; ++k) {
    for (AgentId a : {0u, 2u}) {
      const int n = static_cast<int>(rng() % 3);
      for (int c = 0; c < n; ++c) {
        CommandSample cmd;
        cmd.agent = a;
        cmd.step = k - 3 + static_cast<Step>(rng() % 8);
        cmd.inputs.resize(3 * (1 + rng() % 4));
        for (auto& v : cmd.inputs) v = (rng() % 17 == 0) ? -0.0 : value(rng);
        const bool is_stale = old[a].latest && cmd.step < old[a].latest->step;
        const auto arrival = gateway.on_command(cmd);
        ASSERT_TRUE(arrival.has_value());
        if (is_stale) {
          // The one case where the rule changed: an older sequence is not
          // taken back. Keep it from the components and the reference.
          EXPECT_EQ(*arrival, CommandArrival::stale);
          ++stale;
          continue;
        }
        EXPECT_NE(*arrival, CommandArrival::stale);
        (*arrival == CommandArrival::duplicate ? duplicates : queued)++;
        old[a].line.push(cmd.step, cmd);
        bus.publish(cmd);
      }
    }
    tap.actuation.clear();
    component0.step(k);
    component2.step(k);
    const auto frames = gateway.step(k);
    ASSERT_EQ(frames.size(), 2u);
    ASSERT_EQ(tap.actuation.size(), 2u);
    for (std::size_t i = 0; i < 2; ++i) {
      const devices::WrenchFrame& f = frames[i];
      const AgentId a = i == 0 ? 2 : 0;
      const ActuationSample& s = tap.actuation[a == 0 ? 0 : 1];
      ASSERT_EQ(s.agent, a);
      EXPECT_EQ(f.header, (devices::FrameHeader{static_cast<std::uint16_t>(a),
                                                static_cast<std::uint32_t>(k), k}));
      const auto want = old[a].step(k);
      ASSERT_TRUE(same_bits(std::array<double, 3>{f.fx, f.fy, f.torque}, want))
          << "agent " << a << " step " << k;
      ASSERT_TRUE(same_bits(std::array<double, 3>{s.fx, s.fy, s.torque}, want))
          << "agent " << a << " step " << k;
      EXPECT_EQ(over_the_wire(f), f);
    }
  }
  const auto& c0 = gateway.counters(0);
  const auto& c2 = gateway.counters(2);
  EXPECT_EQ(c0.queued + c2.queued, queued);
  EXPECT_EQ(c0.duplicates + c2.duplicates, duplicates);
  EXPECT_EQ(c0.stale + c2.stale, stale);
  EXPECT_GT(duplicates, 100u) << "the stream should repeat steps";
  EXPECT_GT(stale, 100u) << "the stream should send stale commands";
  EXPECT_EQ(c0.frames, static_cast<std::uint64_t>(kSteps));
  EXPECT_EQ(c0.unsendable_frames, 0u);
  EXPECT_LT(c0.waiting_steps, 10u);
}

TEST(IdealActuatorGatewayCore, DelayHoldAndStartUp) {
  IdealActuatorGatewayCore gateway({0});
  EXPECT_FALSE(gateway.on_command({1, 1, {1, 2, 3}}).has_value()) << "not driven here";
  auto u = [&](Step k) {
    const auto& f = gateway.step(k)[0];
    return std::array<double, 3>{f.fx, f.fy, f.torque};
  };
  EXPECT_EQ(gateway.on_command({0, 2, {1, 2, 3, 4, 5, 6}}), CommandArrival::queued);
  EXPECT_EQ(u(0), (std::array<double, 3>{0, 0, 0})) << "u(k) = 0 before any command";
  EXPECT_EQ(u(1), (std::array<double, 3>{0, 0, 0})) << "the delay is in the command's step";
  EXPECT_EQ(u(2), (std::array<double, 3>{1, 2, 3}));
  EXPECT_EQ(u(3), (std::array<double, 3>{4, 5, 6}));
  EXPECT_EQ(u(4), (std::array<double, 3>{4, 5, 6})) << "held at the last element";
  EXPECT_EQ(gateway.on_command({0, 5, {7, 8, 9}}), CommandArrival::queued);
  EXPECT_EQ(gateway.on_command({0, 5, {10, 11, 12}}), CommandArrival::duplicate);
  EXPECT_EQ(gateway.on_command({0, 1, {0, 0, 0}}), CommandArrival::stale);
  EXPECT_EQ(u(5), (std::array<double, 3>{10, 11, 12})) << "the later arrival wins";
  EXPECT_EQ(gateway.on_command({0, 5, {13, 14, 15}}), CommandArrival::duplicate) << "the step held";
  EXPECT_EQ(u(6), (std::array<double, 3>{13, 14, 15}));
  EXPECT_EQ(gateway.on_command({0, 4, {0, 0, 0}}), CommandArrival::stale);
  EXPECT_EQ(u(7), (std::array<double, 3>{13, 14, 15})) << "never back to an older sequence";
  EXPECT_EQ(gateway.on_command({0, 6, {}}), CommandArrival::queued);
  EXPECT_EQ(u(8), (std::array<double, 3>{0, 0, 0})) << "an empty sequence applies nothing";
  EXPECT_EQ(gateway.on_command({0, 9, {1, 2}}), CommandArrival::queued);
  EXPECT_EQ(u(9), (std::array<double, 3>{0, 0, 0})) << "nor one without a whole element";
  // A value the wrench frame cannot carry is counted; the frame is what it is.
  EXPECT_EQ(gateway.on_command({0, 10, {2e6, 0, 0}}), CommandArrival::queued);
  EXPECT_EQ(gateway.step(10)[0].fx, 2e6);
  const auto& c = gateway.counters(0);
  EXPECT_EQ(c.unsendable_frames, 1u);
  EXPECT_EQ(c.queued, 5u);
  EXPECT_EQ(c.duplicates, 2u);
  EXPECT_EQ(c.stale, 2u);
  EXPECT_EQ(c.waiting_steps, 2u);
  EXPECT_EQ(c.frames, 11u);
  EXPECT_EQ(gateway.step(11)[0].header.sequence, 11u);
  EXPECT_THROW(gateway.counters(1), std::out_of_range);
}

TEST(IdealActuatorGatewayCore, ConstructorNamesTheBadAgent) {
  auto message = [](std::vector<AgentId> agents) {
    try {
      IdealActuatorGatewayCore g(std::move(agents), "gateway.actuator.test");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_NE(message({}).find("no agents"), std::string::npos) << message({});
  EXPECT_NE(message({1, 2, 1}).find("agent index 1 is given twice"), std::string::npos)
      << message({1, 2, 1});
  EXPECT_NE(message({0x10000}).find("65536"), std::string::npos) << message({0x10000});
  EXPECT_NE(message({}).find("'gateway.actuator.test'"), std::string::npos) << message({});
  EXPECT_NO_THROW(IdealActuatorGatewayCore({0xFFFF}));
}

// ---------------------------------------------------------------------------
// Wrench frames over real UDP (FrameLink): delivered, acked, numbered.

TEST(WrenchFrameLink, DeliversAcknowledgesAndNumbersWrenchFrames) {
  using namespace std::chrono_literals;
  std::vector<devices::WrenchFrame> applied;
  devices::FrameLink gateway(devices::UdpSocket::bind("127.0.0.1", 0),
                             {"test.gateway", {0, 1}, {}, true, 3ms, 20}, nullptr);
  devices::FrameLink plant(devices::UdpSocket::bind("127.0.0.1", 0),
                           {"test.plant", {0, 1}, {devices::FrameType::wrench}, true, 3ms, 20},
                           [&](const devices::Frame& f, const devices::Ipv4Endpoint&) {
                             applied.push_back(std::get<devices::WrenchFrame>(f));
                           });
  devices::FrameLink valve_plant(devices::UdpSocket::bind("127.0.0.1", 0),
                                 {"test.valve_plant", {0, 1}, {devices::FrameType::valve}},
                                 nullptr);
  auto settle = [&] {
    for (int i = 0; i < 20000 && gateway.outstanding() > 0; ++i) {
      plant.pump(200us);
      gateway.pump(200us);
    }
    return gateway.outstanding() == 0;
  };
  for (Step k = 0; k < 3; ++k) {
    ASSERT_TRUE(
        gateway.send(devices::WrenchFrame{{1, 99, k}, 0.5 * static_cast<double>(k), -0.0, 1e6},
                     plant.local_endpoint()));
    ASSERT_TRUE(settle()) << "step " << k;
  }
  ASSERT_EQ(applied.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(applied[k].header.sequence, k) << "the link numbers its frames";
    EXPECT_EQ(applied[k].header.step, static_cast<Step>(k));
    EXPECT_TRUE(same_bits(applied[k].fy, -0.0));
  }
  EXPECT_EQ(gateway.sender().counters().acked, 3u);
  EXPECT_EQ(plant.acks_sent(), 3u);

  // A link that does not take wrench frames counts them, and nothing else.
  ASSERT_TRUE(
      gateway.send(devices::WrenchFrame{{0, 0, 0}, 1.0, 2.0, 3.0}, valve_plant.local_endpoint()));
  for (int i = 0; i < 200 && valve_plant.receiver().total() == 0; ++i) valve_plant.pump(1ms);
  EXPECT_EQ(valve_plant.receiver().count(devices::RejectReason::unexpected_type), 1u);
  EXPECT_EQ(valve_plant.acks_sent(), 0u);
  EXPECT_THROW(devices::FrameLink(devices::UdpSocket::bind("127.0.0.1", 0),
                                  {"x", {0}, {devices::FrameType::ack}}, nullptr),
               std::invalid_argument);
}

// ---------------------------------------------------------------------------
// The closed loop: controllers on the in-process bus, the devices behind
// frames, against LockstepSimulation (plant.model: discrete).

struct FrameLoop {
  const config::Scenario& sc;
  transport::InProcessBus bus;
  Recorder recorder;
  std::vector<AgentPlan> plans;
  std::vector<int> order;
  DiscretePlantCore plant;
  SensorGatewayCore sensor;
  IdealActuatorGatewayCore gateway;
  std::vector<std::unique_ptr<ControllerComponent>> controllers;
  devices::FrameReceiver sensor_rx;
  devices::FrameReceiver plant_rx;
  std::vector<std::uint32_t> pose_sequence;  // what the plant's link would number

  static std::vector<AgentId> all_agents(const config::Scenario& s) {
    std::vector<AgentId> out;
    for (std::size_t i = 0; i < s.agents.size(); ++i) out.push_back(static_cast<AgentId>(i));
    return out;
  }
  static std::vector<std::uint16_t> wire_agents(const config::Scenario& s) {
    std::vector<std::uint16_t> out;
    for (std::size_t i = 0; i < s.agents.size(); ++i) out.push_back(static_cast<std::uint16_t>(i));
    return out;
  }

  explicit FrameLoop(const config::Scenario& s)
      : sc(s),
        recorder(sc, bus),
        plans(plan_agents(sc)),
        order(controller_order(plans)),
        plant(sc, bus),
        sensor(sensor_agents(sc), sensor_options(sc), bus),
        gateway(all_agents(sc)),
        sensor_rx("test.sensor", wire_agents(sc), {devices::FrameType::pose}),
        plant_rx("test.plant", wire_agents(sc), {devices::FrameType::wrench}),
        pose_sequence(sc.agents.size(), 0) {
    for (const auto& p : plans)
      controllers.push_back(std::make_unique<ControllerComponent>(p, bus));
    bus.subscribe(
        Handler<CommandSample>([this](const CommandSample& c) { gateway.on_command(c); }));
  }

  // The order of LockstepSimulation::run: measure, controllers, actuate, advance.
  void run() {
    const Step steps = sc.timing.steps();
    for (Step k = 0; k < steps; ++k) {
      for (devices::PoseFrame f : plant.capture(k)) {
        f.header.sequence = pose_sequence[f.header.agent]++;
        const auto bytes = encode(f);
        const devices::Reception r = sensor_rx.accept(bytes);
        ASSERT_TRUE(r.apply()) << "step " << k;
        ASSERT_EQ(sensor.on_frame(std::get<devices::PoseFrame>(*r.frame)), PoseFrameFate::candidate)
            << "step " << k;
      }
      ASSERT_EQ(sensor.publish(k), sc.agents.size()) << "step " << k;
      for (int i : order) controllers[static_cast<std::size_t>(i)]->step(k);
      for (const devices::WrenchFrame& w : gateway.step(k)) {
        ASSERT_FALSE(devices::check(w).has_value()) << "step " << k;
        const auto bytes = encode(w);
        const devices::Reception r = plant_rx.accept(bytes);
        ASSERT_TRUE(r.apply()) << "step " << k;
        ASSERT_EQ(plant.apply(std::get<devices::WrenchFrame>(*r.frame)), WrenchVerdict::applied)
            << "step " << k;
      }
      plant.advance(k);
    }
  }
};

TEST(DiscreteDevicesClosedLoop, PaperExperimentOverFramesEqualsLockstepBitForBit) {
  const auto sc = config::load_scenario(kExperiment);
  ASSERT_EQ(sc.plant.model, config::PlantModel::discrete);

  transport::InProcessBus bus;
  LockstepSimulation sim(sc, bus);
  ASSERT_EQ(sim.devices(), nullptr) << "the discrete model runs DiscretePlant in process";
  sim.run();
  const Trajectory& want = sim.trajectory();

  FrameLoop loop(sc);
  loop.run();
  if (HasFatalFailure()) return;
  const Trajectory& got = loop.recorder.trajectory();

  ASSERT_EQ(loop.recorder.missing_rows(), 0u);
  ASSERT_EQ(got.steps, want.steps);
  ASSERT_EQ(got.steps, 2400);
  ASSERT_EQ(got.agents, want.agents);
  ASSERT_EQ(got.rows.size(), want.rows.size());
  for (Step k = 0; k < got.steps; ++k) {
    for (std::size_t a = 0; a < got.agents.size(); ++a) {
      const TrajectoryRow& g = got.at(k, a);
      const TrajectoryRow& w = want.at(k, a);
      ASSERT_TRUE(g.recorded && w.recorded) << "step " << k << " agent " << a;
      ASSERT_TRUE(same_bits(g.state, w.state)) << "state, step " << k << " agent " << a;
      ASSERT_TRUE(same_bits(g.input, w.input)) << "input, step " << k << " agent " << a;
      ASSERT_TRUE(same_bits(g.reference, w.reference)) << "reference, step " << k;
      ASSERT_EQ(g.state, w.state);
      ASSERT_EQ(g.input, w.input);
    }
  }

  // Every frame arrived and was used: no zero inputs from missing frames,
  // no missing pose samples, nothing dropped on the way.
  for (std::size_t a = 0; a < got.agents.size(); ++a) {
    const auto id = static_cast<AgentId>(a);
    EXPECT_EQ(loop.plant.counters(a).missing_steps, 0u) << a;
    EXPECT_EQ(loop.sensor.counters(id).missing, 0u) << a;
    const auto& g = loop.gateway.counters(id);
    EXPECT_EQ(g.queued, static_cast<std::uint64_t>(got.steps)) << "one command per step";
    EXPECT_EQ(g.duplicates + g.stale + g.unsendable_frames, 0u);
    EXPECT_EQ(g.waiting_steps, 1u) << "a = 1: step 0 has no command yet";
  }
  EXPECT_EQ(loop.sensor_rx.total() + loop.plant_rx.total(), 0u);
  EXPECT_EQ(loop.plant_rx.accepted(), static_cast<std::uint64_t>(3 * got.steps));

  // And the run is the paper's, not a trivial one: the agents moved.
  EXPECT_GT(std::abs(got.at(got.steps - 1, 0).state[0] - got.at(0, 0).state[0]), 1.0);
}

}  // namespace
}  // namespace smcpc::runtime
