// smcpc-plant: the air-bearing table. Every ABS of the scenario as rigid-body
// physics with valves as pulses (runtime::TablePlantCore), driven by the
// valve frames the actuator gateways send over UDP (the USR-C322 boards'
// address, devices.plant), filmed by the VICON model whose pose frames go to
// the sensor gateway (devices.sensor_gateway). The true state is published
// on the truth topic for the recorder, never to a controller.

#include <spdlog/spdlog.h>

#include <stdexcept>

#include "daemon_args.hpp"
#include "device_service.hpp"
#include "scenario_loading.hpp"
#include "smcpc/devices/udp_socket.hpp"
#include "smcpc/runtime/table_plant_core.hpp"

namespace {

using namespace smcpc;

constexpr const char* kProgram = "smcpc-plant";
constexpr const char* kUsage =
    "usage: smcpc-plant --config FILE [--set key=value]... [--stats FILE] [--seconds S] [--epoch "
    "E]\n\n"
    "Simulates the air-bearing table of the scenario (plant.*): takes valve frames on\n"
    "devices.plant (UDP), sends pose frames to devices.sensor_gateway at the capture\n"
    "rate (plant.vicon.rate), publishes the truth topic over transport.vendor.\n"
    "Realtime: one period T per step from its start, until timing.duration, --seconds\n"
    "or SIGINT/SIGTERM. --stats FILE: the UDP and drop counters as JSON at exit.\n"
    "--epoch E: step 0 at wall-clock E [s since 1970], shared by every process of a run.\n\n"
    "exit codes: 0 ran and stopped cleanly, 1 failed, 2 usage or configuration error\n";

int run(const service::DaemonArgs& args) {
  const auto scenario = service::load_or_report(args.config, args.overrides, kProgram);
  if (!scenario) return 2;
  if (scenario->plant.model != config::PlantModel::table) {
    throw std::invalid_argument(
        "the table process simulates valves as pulses: set plant.model to table in " +
        scenario->source + " (or --set plant.model=table); 'discrete' is the exact model that " +
        "`smcpc simulate` runs in process (config/devices-example.yaml is a table scenario)");
  }
  auto bus = service::device_bus(*scenario, kProgram);
  // In realtime every frame of the capture clock is sent, the in-between
  // ones too (the relay's 100 Hz feed); the sensor gateway picks the one at
  // each step boundary.
  runtime::TablePlantOptions plant_options;
  plant_options.capture_between_steps = true;
  runtime::TablePlantCore plant(*scenario, *bus, plant_options);
  std::vector<std::uint16_t> agents;
  for (std::size_t i = 0; i < scenario->agents.size(); ++i)
    agents.push_back(static_cast<std::uint16_t>(i));
  devices::FrameLinkOptions link_options;
  link_options.name = "plant.link";
  link_options.agents = agents;
  link_options.takes = {devices::FrameType::valve};
  link_options.reliable = false;  // realtime: a lost frame is simply missing
  long verdicts[runtime::kValveFrameVerdicts] = {};
  devices::FrameLink link(
      devices::UdpSocket::bind(scenario->devices.plant.host, scenario->devices.plant.port),
      link_options, [&](const devices::Frame& frame, const devices::Ipv4Endpoint&) {
        if (const auto* valve = std::get_if<devices::ValveFrame>(&frame))
          ++verdicts[static_cast<int>(plant.apply(*valve))];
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
               plant.frames_per_step());

  service::StepClock clock(scenario->timing.sample_time, 0.0, args.epoch, args.seconds);
  const long steps = scenario->timing.steps();
  long advanced = 0;
  std::string reason = "the scenario ended";
  for (runtime::Step k = 0; k <= steps; ++k) {
    if (!clock.wait_for_step(k, link)) {
      reason = clock.stop_reason();
      break;
    }
    if (k > 0) {
      for (const auto& f : plant.advance(k - 1)) link.send(f, sensor);
      ++advanced;
    }
    if (k == steps) break;
    for (const auto& f : plant.capture(k)) link.send(f, sensor);
  }
  link.pump(std::chrono::milliseconds(0));
  link.receiver().log_pending();
  spdlog::info("plant: stopped after {} steps ({}): {} valve frames applied, {} late, {} dropped",
               advanced, reason, verdicts[0],
               verdicts[static_cast<int>(runtime::ValveFrameVerdict::late)],
               link.receiver().total());
  service::write_stats(args.stats, kProgram, advanced, reason, link,
                       [&](runtime::JsonWriter& json) {
                         json.key("valve_frames").begin_object();
                         json.field("applied", verdicts[0]);
                         json.field("unknown_agent", verdicts[1]);
                         json.field("wrong_valve_count", verdicts[2]);
                         json.field("period_mismatch", verdicts[3]);
                         json.field("late", verdicts[4]);
                         json.field("too_early", verdicts[5]);
                         json.end_object();
                       });
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return service::daemon_main(argc, argv, kProgram, kUsage,
                              {"--set", "--stats", "--seconds", "--epoch"}, run);
}
