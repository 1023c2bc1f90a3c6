#include "diagnostics.hpp"

#include <algorithm>
#include <tuple>
#include <utility>

namespace smcpc::config {
namespace {

std::string format_all(const std::vector<Diagnostic>& diagnostics) {
  std::string text;
  for (const auto& d : diagnostics) {
    if (!text.empty()) {
      text += '\n';
    }
    text += format_diagnostic(d);
  }
  return text;
}

bool from_override(const Diagnostic& d) {
  return d.mark.source.starts_with("--set ");
}

auto sort_key(const Diagnostic& d) {
  return std::tie(d.mark.source, d.mark.line, d.mark.column, d.message);
}

}  // namespace

std::string format_diagnostic(const Diagnostic& diagnostic) {
  return diagnostic.mark.source + ": line " + std::to_string(diagnostic.mark.line) + ", column " +
         std::to_string(diagnostic.mark.column) + ": " + diagnostic.message;
}

ConfigError::ConfigError(std::vector<Diagnostic> diagnostics)
    : std::runtime_error(format_all(diagnostics)), diagnostics_(std::move(diagnostics)) {}

namespace detail {

void Diagnostics::error(SourceMark mark, std::string message) {
  list_.push_back({std::move(mark), std::move(message)});
}

void Diagnostics::raise_if_any() const {
  if (list_.empty()) {
    return;
  }
  std::vector<Diagnostic> sorted = list_;
  // The file's own problems first, in reading order; then the overrides', in
  // the order they were given.
  std::stable_sort(sorted.begin(), sorted.end(), [](const Diagnostic& a, const Diagnostic& b) {
    const bool ao = from_override(a);
    const bool bo = from_override(b);
    if (ao || bo) {
      return !ao && bo;
    }
    return sort_key(a) < sort_key(b);
  });
  sorted.erase(std::unique(sorted.begin(), sorted.end(),
                           [](const Diagnostic& a, const Diagnostic& b) {
                             return sort_key(a) == sort_key(b);
                           }),
               sorted.end());
  throw ConfigError(std::move(sorted));
}

}  // namespace detail
}  // namespace smcpc::config
