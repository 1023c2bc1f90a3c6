// smcpc-sensor-gateway: the VICON stand-in. Takes the motion-capture relay's
// pose frames over UDP (devices.sensor_gateway; the plant is the relay here)
// and publishes one pose sample per agent per control step, stamped with the
// step at which it was captured (runtime::SensorGatewayCore). An occluded or
// missing frame gives no sample for that step.

#include <spdlog/spdlog.h>

#include "daemon_args.hpp"
#include "device_service.hpp"
#include "scenario_loading.hpp"
#include "smcpc/devices/udp_socket.hpp"
#include "smcpc/runtime/device_config.hpp"
#include "smcpc/runtime/sensor_gateway_core.hpp"

namespace {

using namespace smcpc;

constexpr const char* kProgram = "smcpc-sensor-gateway";
constexpr const char* kUsage =
    "usage: smcpc-sensor-gateway --config FILE [--set key=value]... [--stats FILE] [--seconds "
    "S]\n\n"
    "Takes pose frames on devices.sensor_gateway (UDP) and publishes one pose sample per\n"
    "agent per step over transport.vendor, stamped with the step it was captured at.\n"
    "Realtime: step k is published at kT + T/2 from its start, until timing.duration,\n"
    "--seconds or SIGINT/SIGTERM. --stats FILE: counters as JSON at exit.\n"
    "--epoch E: step 0 at wall-clock E [s since 1970], shared by every process of a run.\n\n"
    "exit codes: 0 ran and stopped cleanly, 1 failed, 2 usage or configuration error\n";

int run(const service::DaemonArgs& args) {
  const auto scenario = service::load_or_report(args.config, args.overrides, kProgram);
  if (!scenario) return 2;
  auto bus = service::device_bus(*scenario, kProgram);
  const auto agents = runtime::sensor_agents(*scenario);
  runtime::SensorGatewayCore gateway(agents, runtime::sensor_options(*scenario), *bus);
  devices::FrameLinkOptions link_options;
  link_options.name = "sensor_gateway.link";
  for (const auto& a : agents) link_options.agents.push_back(static_cast<std::uint16_t>(a.agent));
  link_options.takes = {devices::FrameType::pose};
  link_options.reliable = false;
  devices::FrameLink link(devices::UdpSocket::bind(scenario->devices.sensor_gateway.host,
                                                   scenario->devices.sensor_gateway.port),
                          link_options,
                          [&](const devices::Frame& frame, const devices::Ipv4Endpoint&) {
                            if (const auto* pose = std::get_if<devices::PoseFrame>(&frame))
                              gateway.on_frame(*pose);
                          });
  spdlog::info("sensor_gateway: {} agents, listening on {}", agents.size(),
               devices::to_string(link.local_endpoint()));

  service::StepClock clock(scenario->timing.sample_time, 0.5, args.epoch, args.seconds);
  const long steps = scenario->timing.steps();
  long published = 0, ran = 0;
  std::string reason = "the scenario ended";
  for (runtime::Step k = 0; k < steps; ++k) {
    if (!clock.wait_for_step(k, link)) {
      reason = clock.stop_reason();
      break;
    }
    link.pump(std::chrono::milliseconds(0));
    published += static_cast<long>(gateway.publish(k));
    ++ran;
  }
  link.receiver().log_pending();
  long missing = 0;
  for (const auto& a : agents) missing += static_cast<long>(gateway.counters(a.agent).missing);
  spdlog::info(
      "sensor_gateway: stopped after {} steps ({}): {} poses published, {} missing, {} "
      "datagrams dropped",
      ran, reason, published, missing, link.receiver().total());
  service::write_stats(args.stats, kProgram, ran, reason, link, [&](runtime::JsonWriter& json) {
    json.field("published", published);
    json.field("missing", missing);
    json.key("pose_frames").begin_object();
    for (std::size_t f = 0; f < runtime::kPoseFrameFates; ++f) {
      long n = 0;
      for (const auto& a : agents) n += static_cast<long>(gateway.counters(a.agent).frames[f]);
      json.field(runtime::pose_frame_fate_name(static_cast<runtime::PoseFrameFate>(f)), n);
    }
    json.end_object();
  });
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return service::daemon_main(argc, argv, kProgram, kUsage,
                              {"--set", "--stats", "--seconds", "--epoch"}, run);
}
