#include "smcpc/runtime/clock_offset.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace smcpc::runtime {

OneWayReadings::OneWayReadings(std::size_t window) : window_(window) {
  if (window_ == 0) throw std::invalid_argument("OneWayReadings: the window must hold a reading");
}

void OneWayReadings::add(const std::string& sender, double one_way_s) {
  auto& r = recent_[sender];
  r.push_back(one_way_s);
  if (r.size() > window_) r.pop_front();
}

std::optional<double> OneWayReadings::smallest(const std::string& sender) const {
  const auto it = recent_.find(sender);
  if (it == recent_.end() || it->second.empty()) return std::nullopt;
  return *std::min_element(it->second.begin(), it->second.end());
}

std::vector<bus::ClockReading> OneWayReadings::readings(std::size_t limit) const {
  std::vector<bus::ClockReading> out;
  for (const auto& [sender, recent] : recent_) {
    if (out.size() >= limit) break;
    if (!recent.empty()) out.push_back({sender, *std::min_element(recent.begin(), recent.end())});
  }
  return out;
}

ClockOffset estimate_offset(double from_reference_s, double to_reference_s) {
  return {(from_reference_s - to_reference_s) / 2.0,
          std::abs(from_reference_s + to_reference_s) / 2.0};
}

std::optional<double> reading_of(const std::vector<bus::ClockReading>& readings,
                                 const std::string& process) {
  for (const auto& r : readings) {
    if (r.process == process) return r.one_way_s;
  }
  return std::nullopt;
}

}  // namespace smcpc::runtime
