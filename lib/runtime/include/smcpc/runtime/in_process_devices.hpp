#pragma once
// plant.model: table in one process, without any network: the device models
// (TablePlantCore, SensorGatewayCore, one ActuatorGatewayCore for every
// agent) wired to each other directly, and to the bus where the daemons would
// be: pose samples out, command and pose samples in. The frames handed from
// one core to the next are the ones the UDP links would carry, so a run over
// real sockets in lockstep gives the same numbers.
//
// Per step k: measure(k) before the controllers, actuate(k) after them.

#include <vector>

#include "smcpc/config/scenario.hpp"
#include "smcpc/runtime/actuator_gateway_core.hpp"
#include "smcpc/runtime/command_links.hpp"
#include "smcpc/runtime/contract.hpp"
#include "smcpc/runtime/sensor_gateway_core.hpp"
#include "smcpc/runtime/table_plant_core.hpp"

namespace smcpc::runtime {

class InProcessDevices {
 public:
  /// Subscribes the gateway to commands and poses. Throws
  /// std::invalid_argument naming the scenario and value (thruster layout,
  /// bodies, disturbances, options).
  InProcessDevices(const config::Scenario& scenario, Bus& bus);
  InProcessDevices(const InProcessDevices&) = delete;
  InProcessDevices& operator=(const InProcessDevices&) = delete;

  /// The cameras' frames at kT through the sensor gateway: PoseSample(k)
  /// of every agent seen.
  void measure(Step k);
  /// The gateway's valve frames for step k to the table, then the table
  /// advances (TruthSample(k)); frames captured in between go to the sensor
  /// gateway.
  void actuate(Step k);

  const TablePlantCore& plant() const noexcept { return plant_; }
  const SensorGatewayCore& sensor_gateway() const noexcept { return sensor_; }
  const ActuatorGatewayCore& actuator_gateway() const noexcept { return gateway_; }

 private:
  TablePlantCore plant_;
  SensorGatewayCore sensor_;
  ActuatorGatewayCore gateway_;
  CommandLinks command_links_;  // network.impairments on the commands
};

}  // namespace smcpc::runtime
