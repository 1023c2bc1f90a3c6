#include "child_spec.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace smcpc::launch {

double restart_delay_s(const RestartPolicy& policy, int attempt) {
  double delay = policy.backoff_s;
  // Doubling in a loop (not pow): no overflow to infinity, and 0 stays 0.
  for (int i = 1; i < attempt && delay < max_backoff_s; ++i) delay *= 2.0;
  return std::min(delay, max_backoff_s);
}

std::string log_file_name(const std::string& child_name) {
  std::string file = child_name;
  std::replace(file.begin(), file.end(), '/', '_');
  return file + ".log";
}

namespace {

[[noreturn]] void invalid(const ChildSpec& spec, const std::string& what) {
  throw std::invalid_argument("child \"" + spec.name + "\": " + what);
}

bool has_nul(const std::string& s) {
  return s.find('\0') != std::string::npos;
}

}  // namespace

void validate(const ChildSpec& spec) {
  if (spec.name.empty()) invalid(spec, "the name is empty");
  if (has_nul(spec.name)) invalid(spec, "the name contains a NUL byte");
  if (spec.argv.empty()) invalid(spec, "argv is empty (no program to run)");
  if (spec.argv.front().empty()) invalid(spec, "argv[0] (the program) is empty");
  for (std::size_t i = 0; i < spec.argv.size(); ++i) {
    if (has_nul(spec.argv[i])) invalid(spec, "argv[" + std::to_string(i) + "] contains a NUL byte");
  }
  for (const auto& [key, value] : spec.env) {
    if (key.empty()) invalid(spec, "an environment variable has an empty name");
    if (key.find('=') != std::string::npos) {
      invalid(spec, "environment variable name \"" + key + "\" contains '='");
    }
    if (has_nul(key) || has_nul(value)) {
      invalid(spec, "environment variable \"" + key + "\" contains a NUL byte");
    }
  }
  if (spec.restart.max_restarts < 0) {
    invalid(spec, "restart.max_restarts is " + std::to_string(spec.restart.max_restarts) +
                      ", must be >= 0");
  }
  if (!std::isfinite(spec.restart.backoff_s) || spec.restart.backoff_s < 0.0) {
    invalid(spec, "restart.backoff_s is " + std::to_string(spec.restart.backoff_s) +
                      " s, must be finite and >= 0");
  }
}

std::string quoted_command_line(const std::vector<std::string>& argv) {
  std::string line;
  for (const auto& arg : argv) {
    if (!line.empty()) line += ' ';
    const bool plain =
        !arg.empty() && arg.find_first_of(" \t\n\"'\\$`;&|<>()*?[]{}#~") == std::string::npos;
    if (plain) {
      line += arg;
      continue;
    }
    line += '"';
    for (const char c : arg) {
      if (c == '"' || c == '\\' || c == '$' || c == '`') line += '\\';
      line += c;
    }
    line += '"';
  }
  return line;
}

}  // namespace smcpc::launch
