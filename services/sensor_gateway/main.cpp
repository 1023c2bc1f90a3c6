// smcpc-sensor-gateway: the VICON stand-in. Takes the motion-capture relay's
// pose frames over UDP (devices.sensor_gateway; the plant is the relay here)
// and publishes one pose sample per agent per control step, stamped with the
// step at which it was captured (runtime::SensorGatewayCore). An occluded or
// missing frame gives no sample for that step.

#include <spdlog/spdlog.h>

#include <algorithm>

#include "daemon.hpp"
#include "daemon_args.hpp"
#include "device_keys.hpp"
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
constexpr const char* kDescription =
    "Takes pose frames on devices.sensor_gateway (UDP) and publishes one pose sample per\n"
    "agent per step over transport.vendor, stamped with the step it was captured at.\n"
    "lockstep: waits for every peer of the run, then publishes step k once every agent's\n"
    "frame of step k is in. realtime: step k at --epoch E + kT + T/2 (E: wall-clock s\n"
    "since 1970, shared by every process of a run; default: its start), until\n"
    "timing.duration, --seconds or SIGINT/SIGTERM; --await-peers waits for the peers\n"
    "first and, without --epoch, takes the plant's epoch. --stats FILE: counters as\n"
    "JSON at exit.";

// The sensor gateway's phases (daemon.hpp): pose frames in on UDP, one
// pose sample per agent per step out.
class SensorGateway final : public service::Daemon {
 public:
  SensorGateway(const config::Scenario& scenario, service::RunMember& member,
                devices::UdpSocket socket)
      : scenario_(scenario),
        member_(member),
        agents_(runtime::sensor_agents(scenario)),
        gateway_(agents_, runtime::sensor_options(scenario), member.bus()),
        arrivals_(scenario.agents.size(), "pose frame", "plant, UDP"),
        link_(std::move(socket), link_options(scenario, agents_),
              [this](const devices::Frame& frame, const devices::Ipv4Endpoint&) {
                if (const auto* pose = std::get_if<devices::PoseFrame>(&frame)) {
                  gateway_.on_frame(*pose);
                  arrivals_.note(pose->header.agent, pose->header.step);
                }
              }) {
    spdlog::info("sensor_gateway: {} agents, listening on {}", agents_.size(),
                 devices::to_string(link_.local_endpoint()));
  }

  std::function<void()> start_idle() override {
    return [this] { link_.pump(std::chrono::milliseconds(2)); };
  }
  bool await(bus::Step k) override {
    return service::await_until(
        member_.self().id, k, scenario_.launch.wait_report, [&] { return arrivals_.all_at(k); },
        [&] { link_.pump(std::chrono::milliseconds(20)); }, [&] { return arrivals_.missing(k); });
  }
  void take_input(service::StepClock::Clock::duration d) override { link_.pump(d); }
  void step(bus::Step k) override {
    link_.pump(std::chrono::milliseconds(0));
    published_ += static_cast<long>(gateway_.publish(k));
  }
  // The plant resends a pose frame whose ack was lost; answer it before
  // leaving (the plant gives up on it after a second, but only then).
  void before_stop(bool lockstep) override { service::settle_link(link_, lockstep); }
  void finish(const service::StepsRun& run, const service::StepClock& clock,
              const std::optional<std::string>& stats) override;

 private:
  static devices::FrameLinkOptions link_options(const config::Scenario& scenario,
                                                const std::vector<runtime::SensorAgent>& agents) {
    devices::FrameLinkOptions o;
    o.name = "sensor_gateway.link";
    for (const auto& a : agents) o.agents.push_back(static_cast<std::uint16_t>(a.agent));
    o.takes = {devices::FrameType::pose};
    o.keys = service::device_keys(scenario);
    // Lockstep: acked, so that a lost frame is resent.
    o.reliable = scenario.timing.clock == config::Clock::lockstep;
    o.max_resends = service::max_resends(scenario);
    o.resend_timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::duration<double>(scenario.devices.resend_timeout));
    return o;
  }

  const config::Scenario& scenario_;
  service::RunMember& member_;
  std::vector<runtime::SensorAgent> agents_;
  runtime::SensorGatewayCore gateway_;
  // Lockstep: the newest step of which each agent's boundary frame is in.
  service::FrameArrivals arrivals_;
  devices::FrameLink link_;
  long published_ = 0;
};

void SensorGateway::finish(const service::StepsRun& run, const service::StepClock& clock,
                           const std::optional<std::string>& stats) {
  link_.receiver().log_pending();
  long missing = 0;
  for (const auto& a : agents_) missing += static_cast<long>(gateway_.counters(a.agent).missing);
  spdlog::info(
      "sensor_gateway: stopped after {} steps ({}): {} poses published, {} missing, {} "
      "datagrams dropped",
      run.ran, run.reason, published_, missing, link_.receiver().total());
  service::write_stats(stats, kProgram, run.ran, run.reason, link_, [&](runtime::JsonWriter& json) {
    clock.write_json(json);
    member_.write_clock_json(json);
    member_.write_dds_json(json);
    json.field("published", published_);
    json.field("missing", missing);
    json.key("pose_frames").begin_object();
    for (std::size_t f = 0; f < runtime::kPoseFrameFates; ++f) {
      long n = 0;
      for (const auto& a : agents_) n += static_cast<long>(gateway_.counters(a.agent).frames[f]);
      json.field(runtime::pose_frame_fate_name(static_cast<runtime::PoseFrameFate>(f)), n);
    }
    json.end_object();
  });
}

int run(const service::DaemonArgs& args) {
  const auto scenario = service::load_or_report(args.config, args.overrides, kProgram);
  if (!scenario) return service::kExitUsage;
  // The socket before the participant: once a peer sees this process
  // matched, the frames it sends here are buffered, not lost.
  auto socket = devices::UdpSocket::bind(scenario->devices.sensor_gateway.host,
                                         scenario->devices.sensor_gateway.port);
  service::RunMember member(*scenario, runtime::ProcessKind::sensor_gateway, "sensor-gateway",
                            kProgram);
  SensorGateway gateway(*scenario, member, std::move(socket));
  return service::run_daemon(member, gateway, args);
}

}  // namespace

int main(int argc, char** argv) {
  return service::daemon_main(
      argc, argv, kProgram, kDescription,
      {"--set", "--stats", "--seconds", "--epoch", "--await-peers", "--clock-skew"}, run);
}
