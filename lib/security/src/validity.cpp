#include "validity.hpp"

#include <stdexcept>

namespace smcpc::security::detail {

namespace {

std::tm utc(std::time_t t) {
  std::tm out{};
  if (gmtime_r(&t, &out) == nullptr) throw std::runtime_error("time out of range for gmtime_r");
  return out;
}

}  // namespace

Validity validity_from(std::time_t now, int years) {
  // Calendar years, not 365-day blocks: the certificate then reads "until
  // the same day in N years". timegm normalises 29 February to 1 March.
  std::tm end = utc(now);
  end.tm_year += years;
  const std::time_t not_after = timegm(&end);
  if (not_after == static_cast<std::time_t>(-1)) throw std::runtime_error("timegm failed");
  return {now - 3600, not_after};
}

std::string utc_timestamp(std::time_t t) {
  const std::tm tm = utc(t);
  char text[64];
  const std::size_t n = std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", &tm);
  if (n == 0) throw std::runtime_error("strftime failed");
  return std::string(text, n);
}

}  // namespace smcpc::security::detail
