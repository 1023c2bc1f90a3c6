#include "smcpc/runtime/in_process_devices.hpp"

#include "smcpc/runtime/device_config.hpp"

namespace smcpc::runtime {

InProcessDevices::InProcessDevices(const config::Scenario& sc, Bus& bus)
    : plant_(sc, bus),
      sensor_(sensor_agents(sc), sensor_options(sc), bus),
      gateway_(gateway_agents(sc, thruster_layout(sc)), gateway_options(sc)),
      command_links_(sc) {
  bus.subscribe(Handler<CommandSample>([this](const CommandSample& c) {
    if (const auto release = command_links_.release(c)) gateway_.on_command(c, *release);
  }));
  bus.subscribe(Handler<PoseSample>([this](const PoseSample& p) { gateway_.on_pose(p); }));
}

void InProcessDevices::measure(Step k) {
  for (const auto& f : plant_.capture(k)) sensor_.on_frame(f);
  sensor_.publish(k);
}

void InProcessDevices::actuate(Step k) {
  for (const auto& out : gateway_.step(k)) plant_.apply(out.frame);
  for (const auto& f : plant_.advance(k)) sensor_.on_frame(f);
}

}  // namespace smcpc::runtime
