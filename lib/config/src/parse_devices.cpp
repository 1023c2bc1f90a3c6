// devices: where the valve boards and the sensor gateway listen, the
// gateways' fail-safe, and which gateway drives which boards.

#include <string>
#include <string_view>

#include "parse_sections.hpp"

namespace smcpc::config::detail {

bool is_ipv4(std::string_view text) {
  int parts = 0;
  std::size_t i = 0;
  while (true) {
    const std::size_t start = i;
    int value = 0;
    while (i < text.size() && text[i] >= '0' && text[i] <= '9' && i - start < 3) {
      value = value * 10 + (text[i] - '0');
      ++i;
    }
    const std::size_t digits = i - start;
    if (digits == 0 || value > 255 || (digits > 1 && text[start] == '0')) {
      return false;
    }
    ++parts;
    if (i == text.size()) {
      return parts == 4;
    }
    if (text[i] != '.' || parts == 4) {
      return false;
    }
    ++i;
  }
}

namespace {

constexpr EndpointRows kPlantRows{schema_at("devices.plant"), schema_at("devices.plant.host"),
                                  schema_at("devices.plant.port")};
constexpr EndpointRows kSensorRows{schema_at("devices.sensor_gateway"),
                                   schema_at("devices.sensor_gateway.host"),
                                   schema_at("devices.sensor_gateway.port")};

// Both processes receive on their port: on one host they cannot share it.
// The defaults differ, so at least one of the two ports was given.
void check_ports_differ(Reader& r, const DevicesConfig& devices, const EndpointRead& plant,
                        const EndpointRead& sensor) {
  if (!(plant.ok && sensor.ok && devices.plant.host == devices.sensor_gateway.host &&
        devices.plant.port == devices.sensor_gateway.port && (plant.port || sensor.port))) {
    return;
  }
  const bool at_sensor = sensor.port.has_value();
  const Cursor& here = at_sensor ? *sensor.port : *plant.port;
  const std::optional<Cursor>& other_port = at_sensor ? plant.port : sensor.port;
  const std::string other(at_sensor ? kPlantRows.port.path : kSensorRows.port.path);
  const std::string other_where =
      other_port ? other + " (line " + std::to_string(r.mark(*other_port).line) + ")"
                 : "the default " + other;
  r.fail(here, "port " + std::to_string(devices.plant.port) + " is also " + other_where +
                   " on the same host " + devices.plant.host +
                   "; the plant and the sensor gateway need different ports when their "
                   "hosts are equal");
}

// Every gateway that is a map is kept, even with a bad name, so that its
// agents do not also show up as missing from every gateway.
void read_gateways(Reader& r, const Cursor& at, ParsedScenario& out) {
  const auto list = r.list(at, "a list of actuator gateways");
  if (!list) {
    return;
  }
  for (const Cursor& element : *list) {
    const std::optional<MapView> m = r.map(element, schema_at("devices.actuator_gateways"));
    if (!m) {
      continue;
    }
    ActuatorGatewayConfig gateway;
    GatewayMarks marks;
    gateway.mark = r.mark(element);
    if (const Cursor* name = m->get(schema_at("devices.actuator_gateways[].name"))) {
      if (const auto n = r.name(*name)) {
        gateway.name = *n;
        marks.name = r.mark(*name);
        marks.name_ok = true;
      }
    }
    if (const Cursor* c = m->get(schema_at("devices.actuator_gateways[].agents"))) {
      if (c->node.IsSequence() && c->node.size() == 0) {
        r.fail(*c, "expected a non-empty list of agent names, got an empty list");
      }
      marks.agents = read_names(r, *c, "a non-empty list of agent names");
      for (const NameRef& agent : marks.agents) {
        gateway.agents.push_back(agent.name);
      }
    }
    out.scenario.devices.actuator_gateways.push_back(std::move(gateway));
    out.devices.actuator_gateways.push_back(std::move(marks));
  }
}

}  // namespace

EndpointRead read_endpoint(Reader& r, const Cursor& at, const EndpointRows& rows,
                           UdpEndpoint& endpoint) {
  EndpointRead read;
  const std::optional<MapView> m = r.map(at, rows.map);
  if (!m) {
    read.ok = false;
    return read;
  }
  if (const Cursor* c = m->get(rows.host)) {
    if (c->node.IsScalar() && is_ipv4(c->node.Scalar())) {
      endpoint.host = c->node.Scalar();
    } else {
      r.fail(*c, "expected an IPv4 address as a dotted quad (such as 127.0.0.1), got " +
                     Reader::describe(c->node));
      read.ok = false;
    }
  }
  if (const Cursor* c = m->get(rows.port)) {
    const auto port = r.integer(*c, rows.port);
    endpoint.port = port.value_or(endpoint.port);
    read.ok = read.ok && port.has_value();
    read.port = *c;
  }
  return read;
}

void read_devices(Reader& r, const Cursor& at, ParsedScenario& out) {
  const std::optional<MapView> m = r.map(at, schema_at("devices"));
  if (!m) {
    return;
  }
  DevicesConfig& devices = out.scenario.devices;
  EndpointRead plant;
  EndpointRead sensor;
  if (const Cursor* c = m->get(kPlantRows.map)) {
    plant = read_endpoint(r, *c, kPlantRows, devices.plant);
  }
  if (const Cursor* c = m->get(kSensorRows.map)) {
    sensor = read_endpoint(r, *c, kSensorRows, devices.sensor_gateway);
  }
  check_ports_differ(r, devices, plant, sensor);
  r.read(*m, schema_at("devices.fail_safe_steps"), devices.fail_safe_steps);
  r.read(*m, schema_at("devices.resend_timeout"), devices.resend_timeout);
  if (const Cursor* c = m->get(schema_at("devices.keys"))) {
    if (!c->node.IsScalar() || c->node.Scalar().empty()) {
      r.fail(*c, "expected the path of a device key file, got " + Reader::describe(c->node));
    } else {
      devices.keys = c->node.Scalar();
      devices.keys_mark = r.mark(*c);
    }
  }
  constexpr const SchemaEntry& gateways = schema_at("devices.actuator_gateways");
  if (const Cursor* c = m->get(gateways)) {
    out.devices.gateways_given = true;
    out.devices.gateways = r.mark(*m->find_key(gateways.key()));
    read_gateways(r, *c, out);
  }
}

}  // namespace smcpc::config::detail
