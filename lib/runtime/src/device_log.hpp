#pragma once
// Private to lib/runtime: the named loggers of the device cores
// ("gateway.actuator.abs1", "gateway.sensor", "plant.table"), looked up when
// a line is due, as FrameReceiver does; the default logger if the service
// registered none by that name.

#include <spdlog/spdlog.h>

#include <memory>
#include <string>

namespace smcpc::runtime {

inline std::shared_ptr<spdlog::logger> device_logger(const std::string& name) {
  auto log = spdlog::get(name);
  return log ? log : spdlog::default_logger();
}

}  // namespace smcpc::runtime
