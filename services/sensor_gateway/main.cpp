// smcpc-sensor-gateway: the VICON stand-in. Takes the motion-capture relay's
// pose frames over UDP (devices.sensor_gateway; the plant is the relay here)
// and publishes one pose sample per agent per control step, stamped with the
// step at which it was captured (runtime::SensorGatewayCore). An occluded or
// missing frame gives no sample for that step.

#include <spdlog/spdlog.h>

#include <algorithm>

#include "daemon_args.hpp"
#include "device_service.hpp"
#include "frame_arrivals.hpp"
#include "lockstep_wait.hpp"
#include "run_member.hpp"
#include "scenario_loading.hpp"
#include "smcpc/devices/udp_socket.hpp"
#include "smcpc/runtime/device_config.hpp"
#include "smcpc/runtime/sensor_gateway_core.hpp"
#include "stop_signal.hpp"

namespace {

using namespace smcpc;

constexpr const char* kProgram = "smcpc-sensor-gateway";
constexpr const char* kUsage =
    "usage: smcpc-sensor-gateway --config FILE [--set key=value]... [--stats FILE]\n"
    "                            [--seconds S] [--epoch E] [--await-peers]\n\n"
    "Takes pose frames on devices.sensor_gateway (UDP) and publishes one pose sample per\n"
    "agent per step over transport.vendor, stamped with the step it was captured at.\n"
    "lockstep: waits for every peer of the run, then publishes step k once every agent's\n"
    "frame of step k is in. realtime: step k at --epoch E + kT + T/2 (E: wall-clock s\n"
    "since 1970, shared by every process of a run; default: its start), until\n"
    "timing.duration, --seconds or SIGINT/SIGTERM; --await-peers waits for the peers\n"
    "first and, without --epoch, takes the plant's epoch. --stats FILE: counters as\n"
    "JSON at exit.\n\n"
    "exit codes: 0 ran and stopped cleanly, 1 failed, 2 usage or configuration error\n";

int run(const service::DaemonArgs& args) {
  const auto scenario = service::load_or_report(args.config, args.overrides, kProgram);
  if (!scenario) return 2;
  const bool lockstep = scenario->timing.clock == config::Clock::lockstep;
  // The socket before the participant: once a peer sees this process
  // matched, the frames it sends here are buffered, not lost.
  auto socket = devices::UdpSocket::bind(scenario->devices.sensor_gateway.host,
                                         scenario->devices.sensor_gateway.port);
  service::RunMember member(*scenario, runtime::ProcessKind::sensor_gateway, "sensor-gateway",
                            kProgram);
  const auto agents = runtime::sensor_agents(*scenario);
  runtime::SensorGatewayCore gateway(agents, runtime::sensor_options(*scenario), member.bus());
  devices::FrameLinkOptions link_options;
  link_options.name = "sensor_gateway.link";
  for (const auto& a : agents) link_options.agents.push_back(static_cast<std::uint16_t>(a.agent));
  link_options.takes = {devices::FrameType::pose};
  link_options.reliable = lockstep;  // lockstep: acked, so that a lost frame is resent
  link_options.max_resends = service::max_resends(*scenario);
  link_options.resend_timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(scenario->devices.resend_timeout));
  // Lockstep: the newest step of which each agent's boundary frame is in.
  service::FrameArrivals arrivals(scenario->agents.size(), "pose frame", "plant, UDP");
  devices::FrameLink link(std::move(socket), link_options,
                          [&](const devices::Frame& frame, const devices::Ipv4Endpoint&) {
                            if (const auto* pose = std::get_if<devices::PoseFrame>(&frame)) {
                              gateway.on_frame(*pose);
                              arrivals.note(pose->header.agent, pose->header.step);
                            }
                          });
  spdlog::info("sensor_gateway: {} agents, listening on {}", agents.size(),
               devices::to_string(link.local_endpoint()));
  if (!member.start(args.await_peers, args.epoch, [&] { link.pump(std::chrono::milliseconds(2)); }))
    return 0;

  service::StepClock clock(scenario->timing.sample_time, 0.5, member.epoch(), args.seconds);
  const long steps = scenario->timing.steps();
  long published = 0, ran = 0;
  std::string reason = "the scenario ended";
  const runtime::Step first = lockstep ? 0 : clock.first_step();
  for (runtime::Step k = first; k < steps; ++k) {
    const bool go = lockstep ? service::await_until(
                                   member.self().id, k, scenario->launch.wait_report,
                                   [&] { return arrivals.all_at(k); },
                                   [&] { link.pump(std::chrono::milliseconds(20)); },
                                   [&] { return arrivals.missing(k); })
                             : clock.wait_for_step(k, link);
    if (!go) {
      reason = lockstep ? service::stop_reason() : clock.stop_reason();
      break;
    }
    link.pump(std::chrono::milliseconds(0));
    published += static_cast<long>(gateway.publish(k));
    ++ran;
    member.set_deadline_misses(clock.deadline_misses());
    member.report(k, runtime::StatusSample::State::running);
  }
  member.report(ran - 1, runtime::StatusSample::State::stopping, true);
  member.flush();
  link.receiver().log_pending();
  long missing = 0;
  for (const auto& a : agents) missing += static_cast<long>(gateway.counters(a.agent).missing);
  spdlog::info(
      "sensor_gateway: stopped after {} steps ({}): {} poses published, {} missing, {} "
      "datagrams dropped",
      ran, reason, published, missing, link.receiver().total());
  service::write_stats(args.stats, kProgram, ran, reason, link, [&](runtime::JsonWriter& json) {
    clock.write_json(json);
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
                              {"--set", "--stats", "--seconds", "--epoch", "--await-peers"}, run);
}
