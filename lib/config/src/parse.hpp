#pragma once
// Reading the document into a Scenario: shapes, types and per-value ranges.
// What only the whole scenario can tell (names resolving, delays adding up) is
// validate.hpp's job, with the positions recorded here.

#include <array>
#include <string>
#include <vector>

#include "reader.hpp"
#include "smcpc/config/scenario.hpp"

namespace smcpc::config::detail {

/// A name that refers to another entity, and where it was written.
struct NameRef {
  std::string name;
  SourceMark mark;
};

struct AgentMarks {
  SourceMark name;
  std::vector<NameRef> neighbors;
  bool actuator_delay_ok = false;  ///< read without error (the delay checks need it)
};

struct CloudMarks {
  SourceMark name;
  SourceMark intra_delay;
  bool intra_delay_ok = false;
  std::vector<NameRef> agents;
};

struct LinkMarks {
  std::vector<NameRef> clouds;  ///< the entries that were names
  SourceMark delay;
  bool delay_ok = false;
};

struct GatewayMarks {
  SourceMark name;
  bool name_ok = false;  ///< read without error (else the gateway's name is empty)
  std::vector<NameRef> agents;
};

struct DevicesMarks {
  bool gateways_given = false;  ///< devices.actuator_gateways is in the file
  SourceMark gateways;          ///< its key
  std::vector<GatewayMarks> actuator_gateways;
};

/// Where one network.impairments entry names agents.
struct ImpairmentMarks {
  std::vector<NameRef> from;
  std::vector<NameRef> to;
};

/// A Scenario with, parallel to its lists, where its cross-references sit.
struct ParsedScenario {
  Scenario scenario;
  std::vector<AgentMarks> agents;
  std::vector<CloudMarks> clouds;
  std::vector<LinkMarks> links;
  DevicesMarks devices;                      ///< actuator_gateways parallel to scenario.devices'
  std::vector<ImpairmentMarks> impairments;  ///< parallel to scenario.network.impairments
};

ParsedScenario parse_scenario(Reader& reader, const Cursor& root, const std::string& default_name);

}  // namespace smcpc::config::detail
