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

#include "daemon.hpp"
#include "daemon_args.hpp"
#include "device_keys.hpp"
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
constexpr const char* kDescription =
    "Simulates the plant of the scenario (plant.*): takes valve frames (plant.model\n"
    "table) or wrench frames (discrete) on devices.plant (UDP), sends pose frames to\n"
    "devices.sensor_gateway (table: at plant.vicon.rate), publishes the truth topic over\n"
    "transport.vendor. lockstep: waits for every peer of the run, then advances step k\n"
    "once every agent's frame for it is in. realtime: one period T per step from --epoch\n"
    "E [s since 1970] (shared by every process of a run; default: its start), until\n"
    "timing.duration, --seconds or SIGINT/SIGTERM; --await-peers waits for the peers\n"
    "first and then, without --epoch, chooses the run's epoch (0.5 s + T ahead) and\n"
    "announces it on status. --stats FILE: the UDP and drop counters as JSON at exit.";

// Which steps each agent was advanced without a frame (its valves closed,
// or u = 0), the first kLog of them: the --stats "missing_step_log".
class MissingSteps {
 public:
  static constexpr std::size_t kLog = 1000;
  explicit MissingSteps(std::size_t agents) : seen_(agents, 0), log_(agents) {}
  // After advancing step k: the agents whose missing count went up.
  template <typename Core>
  void note(const Core& plant, bus::Step k) {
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
  std::vector<std::vector<bus::Step>> log_;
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
  static std::span<const devices::PoseFrame> advance(Core& c, bus::Step k) { return c.advance(k); }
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
  static std::span<const devices::PoseFrame> advance(Core& c, bus::Step k) {
    c.advance(k);
    return {};
  }
  static int frames_per_step(const Core&) { return 1; }
};

// The plant's phases (daemon.hpp). Iteration k (0..steps) advances period
// k - 1 with the frames that came for it, then captures y(k) and sends its
// pose frames; the status reports step k - 1 done.
template <typename Model>
class Plant final : public service::Daemon {
 public:
  Plant(const config::Scenario& scenario, service::RunMember& member, devices::UdpSocket socket)
      : scenario_(scenario),
        member_(member),
        lockstep_(scenario.timing.clock == config::Clock::lockstep),
        truth_(member.bus()),
        plant_(scenario, truth_, Model::options(lockstep_)),
        arrivals_(scenario.agents.size(), std::string(Model::kInput) + " frame",
                  "its actuator gateway, UDP"),
        link_(std::move(socket), link_options(scenario),
              [this](const devices::Frame& frame, const devices::Ipv4Endpoint&) { take(frame); }),
        sensor_(service::endpoint(scenario.devices.sensor_gateway)),
        missing_(plant_.agents()) {
    for (const auto& a : scenario.agents) {
      if (a.board && (a.board->host != scenario.devices.plant.host ||
                      a.board->port != scenario.devices.plant.port)) {
        spdlog::warn(
            "plant: {}'s valve board is at {}:{} (agents[*].board), not on this table's "
            "devices.plant: its valves stay closed here",
            a.name, a.board->host, a.board->port);
      }
    }
    spdlog::info("plant: {} ABS, listening on {}, pose frames to {} ({} per step)", plant_.agents(),
                 devices::to_string(link_.local_endpoint()), devices::to_string(sensor_),
                 Model::frames_per_step(plant_));
  }

  std::function<void()> start_idle() override {
    return [this] { link_.pump(std::chrono::milliseconds(2)); };
  }
  // A restarted plant starts its physics from step 0 again, and catches up.
  bus::Step first_step(const service::StepClock&, bool) const override { return 0; }
  bus::Step end_step(const config::Scenario& scenario) const override {
    return scenario.timing.steps() + 1;
  }
  // Lockstep: step k needs every agent's input of step k - 1 and the acks
  // of the pose frames sent so far. A frame sent before the one before it
  // was acked would replace it (one outstanding per agent and type), and a
  // lost one would then never be resent: the sensor gateway would miss it.
  // At the last step the sensor gateway may have had its last frames and
  // gone, its final ack lost: the acks are waited for a bounded time
  // (final_acks), and the step sends no pose frame (nobody takes them).
  bool await(bus::Step k) override {
    const bool last = k == scenario_.timing.steps();
    const bool in =
        k == 0 || service::await_until(
                      member_.self().id, k, scenario_.launch.wait_report,
                      [&] { return arrivals_.all_at(k - 1) && (last || link_.outstanding() == 0); },
                      [&] { link_.pump(std::chrono::milliseconds(20)); },
                      [&] {
                        std::string m = arrivals_.missing(k - 1);
                        if (link_.outstanding() > 0) {
                          m += (m.empty() ? "" : "; ") + std::to_string(link_.outstanding()) +
                               " pose frame(s) unacknowledged by the sensor gateway";
                        }
                        return m;
                      });
    if (in && last) final_acks();
    return in;
  }
  void take_input(service::StepClock::Clock::duration d) override { link_.pump(d); }
  void step(bus::Step k) override {
    if (k > 0) {
      const auto frames = Model::advance(plant_, k - 1);
      if (k < scenario_.timing.steps()) {
        for (const auto& f : frames) link_.send(f, sensor_);
      }
      ++advanced_;
      missing_.note(plant_, k - 1);
    }
    if (k == scenario_.timing.steps()) return;
    for (const auto& f : plant_.capture(k)) link_.send(f, sensor_);
    truth_.flush();
  }
  bus::Step done_after(bus::Step k) const override { return k - 1; }
  void before_stop(bool lockstep) override {
    truth_.flush();
    if (!acks_abandoned_) service::settle_link(link_, lockstep);
  }
  void finish(const service::StepsRun& run, const service::StepClock& clock,
              const std::optional<std::string>& stats) override;

 private:
  static constexpr std::size_t kVerdicts = std::size(Model::kVerdicts);

  // The acks of the last pose frames, waited for at most kFinalAckWait: a
  // lost frame is resent within it (the sensor gateway still waits for it);
  // after it, the sensor gateway had the frames, lost only its ack, and left.
  void final_acks() {
    constexpr auto kFinalAckWait = std::chrono::seconds(1);
    const auto until = std::chrono::steady_clock::now() + kFinalAckWait;
    while (link_.outstanding() > 0 && std::chrono::steady_clock::now() < until) {
      link_.pump(std::chrono::milliseconds(5));
    }
    if (link_.outstanding() > 0) {
      acks_abandoned_ = true;
      spdlog::info(
          "{}: step {}: {} last pose frame(s) unacknowledged after {} s; the sensor "
          "gateway had its last step and is gone",
          member_.self().id, scenario_.timing.steps(), link_.outstanding(),
          std::chrono::duration<double>(kFinalAckWait).count());
    }
  }

  static devices::FrameLinkOptions link_options(const config::Scenario& scenario) {
    devices::FrameLinkOptions o;
    o.name = "plant.link";
    for (std::size_t i = 0; i < scenario.agents.size(); ++i) {
      o.agents.push_back(static_cast<std::uint16_t>(i));
    }
    o.takes = {Model::kTakes};
    o.keys = service::device_keys(scenario);
    // Realtime: a lost frame is simply missing.
    o.reliable = scenario.timing.clock == config::Clock::lockstep;
    o.max_resends = service::max_resends(scenario);
    o.resend_timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::duration<double>(scenario.devices.resend_timeout));
    return o;
  }
  void take(const devices::Frame& frame) {
    if (const auto* input = std::get_if<typename Model::Input>(&frame)) {
      const int verdict = static_cast<int>(plant_.apply(*input));
      ++verdicts_[verdict];
      if (verdict == Model::kApplied) arrivals_.note(input->header.agent, input->header.step);
    }
  }

  const config::Scenario& scenario_;
  service::RunMember& member_;
  bool lockstep_;
  // The truth of step k - 1 goes out after the pose frames of step k: the
  // frames are the loop's critical path, a DDS write is not cheap (Fast DDS:
  // tens of microseconds each), and the recorder is not waited for.
  runtime::DeferredTruth truth_;
  typename Model::Core plant_;
  long verdicts_[kVerdicts] = {};
  service::FrameArrivals arrivals_;
  devices::FrameLink link_;
  devices::Ipv4Endpoint sensor_;
  MissingSteps missing_;
  long advanced_ = 0;
  bool acks_abandoned_ = false;  // final_acks gave up: the sensor gateway is gone
};

template <typename Model>
void Plant<Model>::finish(const service::StepsRun& run, const service::StepClock& clock,
                          const std::optional<std::string>& stats) {
  link_.receiver().log_pending();
  spdlog::info("plant: stopped after {} steps ({}): {} {} frames applied, {} late, {} dropped",
               advanced_, run.reason, verdicts_[Model::kApplied], Model::kInput,
               verdicts_[Model::kLate], link_.receiver().total());
  service::write_stats(
      stats, kProgram, advanced_, run.reason, link_, [&](runtime::JsonWriter& json) {
        clock.write_json(json);
        member_.write_clock_json(json);
        member_.write_dds_json(json);
        // Periods without a valve frame: that ABS's valves stayed closed (a
        // gateway down, frames lost).
        json.key("missing_steps").begin_object();
        for (std::size_t a = 0; a < plant_.agents(); ++a) {
          json.field(scenario_.agents[a].name, static_cast<long>(plant_.counters(a).missing_steps));
        }
        json.end_object();
        missing_.write(json, scenario_);
        json.key(std::string(Model::kInput) + "_frames").begin_object();
        for (std::size_t v = 0; v < kVerdicts; ++v) json.field(Model::kVerdicts[v], verdicts_[v]);
        json.end_object();
      });
}

template <typename Model>
int serve(const service::DaemonArgs& args, const config::Scenario& scenario) {
  // The socket before the participant: once a peer sees this process
  // matched, the frames it sends here are buffered, not lost.
  auto socket = devices::UdpSocket::bind(scenario.devices.plant.host, scenario.devices.plant.port);
  service::RunMember member(scenario, runtime::ProcessKind::plant, "plant", kProgram);
  Plant<Model> plant(scenario, member, std::move(socket));
  return service::run_daemon(member, plant, args);
}

int run(const service::DaemonArgs& args) {
  const auto scenario = service::load_or_report(args.config, args.overrides, kProgram);
  if (!scenario) return service::kExitUsage;
  return scenario->plant.model == config::PlantModel::table ? serve<Table>(args, *scenario)
                                                            : serve<Discrete>(args, *scenario);
}

}  // namespace

int main(int argc, char** argv) {
  return service::daemon_main(
      argc, argv, kProgram, kDescription,
      {"--set", "--stats", "--seconds", "--epoch", "--await-peers", "--clock-skew"}, run);
}
