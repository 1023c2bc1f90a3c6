#include "shm_leftovers.hpp"

#include <algorithm>
#include <array>
#include <string_view>
#include <system_error>

namespace smcpc::launch {

std::vector<std::string> fastdds_shm_leftovers(const std::filesystem::path& dir) {
  constexpr std::array<std::string_view, 3> prefixes{"fastrtps_", "sem.fastrtps_",
                                                     "fast_datasharing_"};
  std::vector<std::string> found;
  std::error_code ec;
  if (!std::filesystem::exists(dir, ec)) return found;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    const bool match = std::any_of(prefixes.begin(), prefixes.end(),
                                   [&](std::string_view p) { return name.rfind(p, 0) == 0; });
    if (match) found.push_back(entry.path().string());
  }
  std::sort(found.begin(), found.end());
  return found;
}

}  // namespace smcpc::launch
