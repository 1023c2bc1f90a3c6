#pragma once
// "Did you mean" suggestions for misspelt keys, names and keywords.

#include <span>
#include <string>
#include <string_view>

namespace smcpc::config::detail {

/// " (did you mean 'x'?)" for the closest candidate (Levenshtein distance <= 2,
/// ignoring case, or sharing a prefix of 3 or more characters), else "".
std::string did_you_mean(std::string_view word, std::span<const std::string_view> candidates);

/// "a, b, c".
std::string join(std::span<const std::string_view> items);

}  // namespace smcpc::config::detail
