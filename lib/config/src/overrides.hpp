#pragma once
// --set overrides: "key.path=value" edits of the YAML document before it is read.

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "diagnostics.hpp"
#include "reader.hpp"

namespace smcpc::config::detail {

/// Applies `overrides` to `root` in order and returns which paths each one
/// replaced or created. A malformed override is reported (source "--set <arg>")
/// and leaves the document untouched.
OverrideMap apply_overrides(YAML::Node& root, const std::vector<std::string>& overrides,
                            Diagnostics& diagnostics);

}  // namespace smcpc::config::detail
