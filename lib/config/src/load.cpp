#include "smcpc/config/load.hpp"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "diagnostics.hpp"
#include "overrides.hpp"
#include "parse.hpp"
#include "reader.hpp"
#include "validate.hpp"

namespace smcpc::config {
namespace {

// A file-level problem (no position inside the file). Built out of line:
// GCC 12 at -O3 warns falsely (maybe-uninitialized) on the nested braces.
[[noreturn]] void file_error(const std::string& path, std::string message) {
  std::vector<Diagnostic> d(1);
  d[0].mark.source = path;
  d[0].message = std::move(message);
  throw ConfigError(std::move(d));
}

}  // namespace

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    file_error(path, "cannot read scenario file '" + path + "': it is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    file_error(path, "cannot open scenario file '" + path + "': " + std::strerror(errno));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) {
    file_error(path, "cannot read scenario file '" + path + "'");
  }
  return load_scenario_from_string(text.str(), path, overrides);
}

Scenario load_scenario_from_string(const std::string& yaml_text, const std::string& source_name,
                                   const std::vector<std::string>& overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    // yaml-cpp marks are 0-based; ours are 1-based like every editor's.
    throw ConfigError(
        {{{source_name, e.mark.line + 1, e.mark.column + 1}, "YAML syntax error: " + e.msg}});
  }
  detail::Diagnostics diagnostics;
  const detail::OverrideMap origins = detail::apply_overrides(root, overrides, diagnostics);
  detail::Reader reader(source_name, origins, diagnostics);
  detail::ParsedScenario parsed =
      detail::parse_scenario(reader, detail::Cursor{root, {}, {}, YAML::Mark::null_mark()},
                             std::filesystem::path(source_name).stem().string());
  detail::validate_scenario(parsed, diagnostics);
  diagnostics.raise_if_any();
  parsed.scenario.source = source_name;
  return std::move(parsed.scenario);
}

}  // namespace smcpc::config
