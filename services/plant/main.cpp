// smcpc-plant: the plant of the scenario and its devices' far ends, driven
// over UDP by the actuator gateways (the boards' address, devices.plant),
// measured by the motion-capture stand-in whose pose frames go to the
// sensor gateway (devices.sensor_gateway). The true state is published on
// the truth topic for the recorder, never to a controller.
//   plant.model table     the air-bearing table: rigid-body physics with
//                         valves as pulses (runtime::TablePlantCore), valve
//                         frames in, the VICON model's frames out;
//   plant.model discrete  the exact discrete model (runtime::DiscretePlantCore):
//                         wrench frames in (the ideal actuator), one exact
//                         pose frame per agent per step out.

#include <spdlog/spdlog.h>

#include <algorithm>
#include <iterator>
#include <stdexcept>
#include <vector>

#include "daemon_args.hpp"
#include "device_service.hpp"
#include "frame_arrivals.hpp"
#include "lockstep_wait.hpp"
#include "run_member.hpp"
#include "scenario_loading.hpp"
#include "smcpc/devices/udp_socket.hpp"
#include "smcpc/runtime/deferred_truth.hpp"
#include "smcpc/runtime/discrete_plant_core.hpp"
#include "smcpc/runtime/table_plant_core.hpp"
#include "stop_signal.hpp"

namespace {

using namespace smcpc;

constexpr const char* kProgram = "smcpc-plant";
constexpr const char* kUsage =
    "usage: smcpc-plant --config FILE [--set key=value]... [--stats FILE] [--seconds S]\n"
    "                   [--epoch E] [--await-peers]\n\n"
    "Simulates the plant of the scenario (plant.*): takes valve frames (plant.model\n"
    "table) or wrench frames (discrete) on devices.plant (UDP), sends pose frames to\n"
    "devices.sensor_gateway (table: at plant.vicon.rate), publishes the truth topic over\n"
    "transport.vendor. lockstep: waits for every peer of the run, then advances step k\n"
    "once every agent's frame for it is in. realtime: one period T per step from --epoch\n"
    "E [s since 1970] (shared by every process of a run; default: its start), until\n"
    "timing.duration, --seconds or SIGINT/SIGTERM; --await-peers waits for the peers\n"
    "first and then, without --epoch, chooses the run's epoch (0.5 s + T ahead) and\n"
    "announces it on status. --stats FILE: the UDP and drop counters as JSON at exit.\n\n"
    "exit codes: 0 ran and stopped cleanly, 1 failed, 2 usage or configuration error\n";

// Which steps each agent was advanced without a frame (its valves closed,
// or u = 0), the first kLog of them: the --stats "missing_step_log".
class MissingSteps {
 public:
  static constexpr std::size_t kLog = 1000;
  explicit MissingSteps(std::size_t agents) : seen_(agents, 0), log_(agents) {}
  // After advancing step k: the agents whose missing count went up.
  template <typename Core>
  void note(const Core& plant, runtime::Step k) {
    for (std::size_t a = 0; a < seen_.size(); ++a) {
      const auto n = plant.counters(a).missing_steps;
      if (n != seen_[a] && log_[a].size() < kLog) log_[a].push_back(k);
      seen_[a] = n;
    }
  }
  void write(runtime::JsonWriter& json, const config::Scenario& scenario) const {
    json.key("missing_step_log").begin_object();
    for (std::size_t a = 0; a < log_.size(); ++a) {
      json.key(scenario.agents[a].name).begin_array();
      for (const auto k : log_[a]) json.value(static_cast<long long>(k));
      json.end_array();
    }
    json.end_object();
  }

 private:
  std::vector<std::uint64_t> seen_;
  std::vector<std::vector<runtime::Step>> log_;
};

// What differs between the two plants.
struct Table {
  using Core = runtime::TablePlantCore;
  using Input = devices::ValveFrame;
  static constexpr devices::FrameType kTakes = devices::FrameType::valve;
  static constexpr const char* kInput = "valve";
  static constexpr const char* kVerdicts[] = {
      "applied", "unknown_agent", "wrong_valve_count", "period_mismatch", "late", "too_early"};
  static constexpr int kApplied = static_cast<int>(runtime::ValveFrameVerdict::applied);
  static constexpr int kLate = static_cast<int>(runtime::ValveFrameVerdict::late);
  static runtime::TablePlantOptions options(bool lockstep) {
    // In realtime every frame of the capture clock is sent, the in-between
    // ones too (the relay's 100 Hz feed); the sensor gateway picks the one
    // at each step boundary. Lockstep uses only the boundary frames, as
    // `smcpc simulate` does.
    runtime::TablePlantOptions o;
    o.capture_between_steps = !lockstep;
    return o;
  }
  static std::span<const devices::PoseFrame> advance(Core& c, runtime::Step k) {
    return c.advance(k);
  }
  static int frames_per_step(const Core& c) { return c.frames_per_step(); }
};

struct Discrete {
  using Core = runtime::DiscretePlantCore;
  using Input = devices::WrenchFrame;
  static constexpr devices::FrameType kTakes = devices::FrameType::wrench;
  static constexpr const char* kInput = "wrench";
  static constexpr const char* kVerdicts[] = {"applied", "unknown_agent", "late", "too_early"};
  static constexpr int kApplied = static_cast<int>(runtime::WrenchVerdict::applied);
  static constexpr int kLate = static_cast<int>(runtime::WrenchVerdict::late);
  static runtime::DiscretePlantOptions options(bool) { return {}; }
  static std::span<const devices::PoseFrame> advance(Core& c, runtime::Step k) {
    c.advance(k);
    return {};
  }
  static int frames_per_step(const Core&) { return 1; }
};

template <typename Model>
int serve(const service::DaemonArgs& args, const config::Scenario& sc) {
  const config::Scenario* scenario = &sc;
  const bool lockstep = scenario->timing.clock == config::Clock::lockstep;
  // The socket before the participant: once a peer sees this process
  // matched, the frames it sends here are buffered, not lost.
  auto socket =
      devices::UdpSocket::bind(scenario->devices.plant.host, scenario->devices.plant.port);
  service::RunMember member(*scenario, runtime::ProcessKind::plant, "plant", kProgram);
  // The truth of step k - 1 goes out after the pose frames of step k: the
  // frames are the loop's critical path, a DDS write is not cheap (Fast DDS:
  // tens of microseconds each), and the recorder is not waited for.
  runtime::DeferredTruth truth(member.bus());
  typename Model::Core plant(*scenario, truth, Model::options(lockstep));
  std::vector<std::uint16_t> agents;
  for (std::size_t i = 0; i < scenario->agents.size(); ++i)
    agents.push_back(static_cast<std::uint16_t>(i));
  devices::FrameLinkOptions link_options;
  link_options.name = "plant.link";
  link_options.agents = agents;
  link_options.takes = {Model::kTakes};
  link_options.reliable = lockstep;  // realtime: a lost frame is simply missing
  link_options.max_resends = service::max_resends(*scenario);
  link_options.resend_timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(scenario->devices.resend_timeout));
  constexpr std::size_t kVerdicts = std::size(Model::kVerdicts);
  long verdicts[kVerdicts] = {};
  service::FrameArrivals arrivals(agents.size(), std::string(Model::kInput) + " frame",
                                  "its actuator gateway, UDP");
  devices::FrameLink link(std::move(socket), link_options,
                          [&](const devices::Frame& frame, const devices::Ipv4Endpoint&) {
                            if (const auto* input = std::get_if<typename Model::Input>(&frame)) {
                              const int verdict = static_cast<int>(plant.apply(*input));
                              ++verdicts[verdict];
                              if (verdict == Model::kApplied) {
                                arrivals.note(input->header.agent, input->header.step);
                              }
                            }
                          });
  const auto sensor = service::endpoint(scenario->devices.sensor_gateway);
  for (const auto& a : scenario->agents) {
    if (a.board && (a.board->host != scenario->devices.plant.host ||
                    a.board->port != scenario->devices.plant.port)) {
      spdlog::warn(
          "plant: {}'s valve board is at {}:{} (agents[*].board), not on this table's "
          "devices.plant: its valves stay closed here",
          a.name, a.board->host, a.board->port);
    }
  }
  spdlog::info("plant: {} ABS, listening on {}, pose frames to {} ({} per step)", plant.agents(),
               devices::to_string(link.local_endpoint()), devices::to_string(sensor),
               Model::frames_per_step(plant));
  if (!member.start(args.await_peers, args.epoch, [&] { link.pump(std::chrono::milliseconds(2)); }))
    return 0;

  service::StepClock clock(scenario->timing.sample_time, 0.0, member.epoch(), args.seconds);
  MissingSteps missing(plant.agents());
  const long steps = scenario->timing.steps();
  long advanced = 0;
  std::string reason = "the scenario ended";
  for (runtime::Step k = 0; k <= steps; ++k) {
    const bool go = lockstep ? k == 0 || service::await_until(
                                             member.self().id, k, scenario->launch.wait_report,
                                             [&] { return arrivals.all_at(k - 1); },
                                             [&] { link.pump(std::chrono::milliseconds(20)); },
                                             [&] { return arrivals.missing(k - 1); })
                             : clock.wait_for_step(k, link);
    if (!go) {
      reason = lockstep ? service::stop_reason() : clock.stop_reason();
      break;
    }
    if (k > 0) {
      for (const auto& f : Model::advance(plant, k - 1)) link.send(f, sensor);
      ++advanced;
      missing.note(plant, k - 1);
    }
    if (k == steps) break;
    for (const auto& f : plant.capture(k)) link.send(f, sensor);
    truth.flush();
    member.set_deadline_misses(clock.deadline_misses());
    member.report(k - 1, runtime::StatusSample::State::running);
  }
  truth.flush();
  service::settle_link(link, lockstep);
  member.report(advanced - 1, runtime::StatusSample::State::stopping, true);
  member.flush();
  link.receiver().log_pending();
  spdlog::info("plant: stopped after {} steps ({}): {} {} frames applied, {} late, {} dropped",
               advanced, reason, verdicts[Model::kApplied], Model::kInput, verdicts[Model::kLate],
               link.receiver().total());
  service::write_stats(
      args.stats, kProgram, advanced, reason, link, [&](runtime::JsonWriter& json) {
        clock.write_json(json);
        // Periods without a valve frame: that ABS's valves
        // stayed closed (a gateway down, frames lost).
        json.key("missing_steps").begin_object();
        for (std::size_t a = 0; a < plant.agents(); ++a) {
          json.field(scenario->agents[a].name, static_cast<long>(plant.counters(a).missing_steps));
        }
        json.end_object();
        missing.write(json, *scenario);
        json.key(std::string(Model::kInput) + "_frames").begin_object();
        for (std::size_t v = 0; v < kVerdicts; ++v) json.field(Model::kVerdicts[v], verdicts[v]);
        json.end_object();
      });
  return 0;
}

int run(const service::DaemonArgs& args) {
  const auto scenario = service::load_or_report(args.config, args.overrides, kProgram);
  if (!scenario) return 2;
  return scenario->plant.model == config::PlantModel::table ? serve<Table>(args, *scenario)
                                                            : serve<Discrete>(args, *scenario);
}

}  // namespace

int main(int argc, char** argv) {
  return service::daemon_main(argc, argv, kProgram, kUsage,
                              {"--set", "--stats", "--seconds", "--epoch", "--await-peers"}, run);
}
