#pragma once
// The one window of time a security directory's certificates and grants
// share, so that a permissions document never outlives its certificate.

#include <ctime>
#include <string>

namespace smcpc::security::detail {

struct Validity {
  std::time_t not_before = 0;
  std::time_t not_after = 0;
};

/// From an hour before `now` (hosts whose clocks lag a little still accept a
/// fresh certificate) to `years` calendar years after `now`, in UTC.
Validity validity_from(std::time_t now, int years);

/// "YYYY-MM-DDTHH:MM:SS" in UTC: the xs:dateTime form of DDS Security
/// permissions' <not_before>/<not_after>.
std::string utc_timestamp(std::time_t t);

}  // namespace smcpc::security::detail
