#pragma once
// Collects every diagnostic of one load, so the user sees all problems at once.

#include <string>
#include <vector>

#include "smcpc/config/load.hpp"

namespace smcpc::config::detail {

class Diagnostics {
 public:
  void error(SourceMark mark, std::string message);
  /// Throws ConfigError with the diagnostics sorted (file before overrides, then by
  /// position) and exact repeats dropped. Does nothing when there are none.
  void raise_if_any() const;

 private:
  std::vector<Diagnostic> list_;
};

}  // namespace smcpc::config::detail
