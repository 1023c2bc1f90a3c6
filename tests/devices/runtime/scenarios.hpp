#pragma once
// Scenarios built in code for the device tests (the YAML keys of plant and
// devices are the config loader's business): one ABS on one cloud, with the
// paper's tuning (ControllerConfig's defaults are Table 3's), cooperation off.

#include <string>

#include "smcpc/config/scenario.hpp"

namespace smcpc::testing {

inline config::Scenario single_abs(double duration, control::AgentReference reference,
                                   config::Pose initial = {}, int sensor_delay = 1,
                                   int actuator_delay = 1) {
  config::Scenario sc;
  sc.name = "single-abs";
  sc.source = "single-abs (built in code)";
  sc.timing.sample_time = 0.2;
  sc.timing.duration = duration;
  config::Cloud cloud;
  cloud.name = "cloud-a";
  cloud.intra_delay = 1;
  cloud.agents = {"abs1"};
  sc.clouds.push_back(cloud);
  config::Agent ag;
  ag.name = "abs1";
  ag.mass = 19.5;  // Table 1, ABS 1
  ag.inertia = 0.198;
  ag.sensor_delay = sensor_delay;
  ag.actuator_delay = actuator_delay;
  ag.initial = initial;
  ag.reference = reference;
  ag.controller.cooperation = false;
  sc.agents.push_back(ag);
  sc.plant.model = config::PlantModel::table;
  return sc;
}

}  // namespace smcpc::testing
