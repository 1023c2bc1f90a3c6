// The Fast DDS shared-memory check: which entries of a directory it names.

#include "shm_leftovers.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace smcpc::launch::test {
namespace {

using ShmLeftoversTest = LogDirTest;

TEST_F(ShmLeftoversTest, ListsFastDdsSegmentsAndSemaphoresOnly) {
  std::filesystem::create_directories(dir_);
  for (const char* name : {"fastrtps_port7413", "sem.fastrtps_port7413_mutex", "fastrtps_3b1d",
                           "fast_datasharing_01.0f", "cyclonedds_x", "sem.other", "fastrtps"}) {
    std::ofstream(dir_ / name) << "x";
  }
  const auto d = dir_.string() + "/";
  EXPECT_EQ(fastdds_shm_leftovers(dir_),
            (std::vector<std::string>{d + "fast_datasharing_01.0f", d + "fastrtps_3b1d",
                                      d + "fastrtps_port7413", d + "sem.fastrtps_port7413_mutex"}));
}

TEST_F(ShmLeftoversTest, AMissingDirectoryHasNone) {
  EXPECT_TRUE(fastdds_shm_leftovers(dir_ / "missing").empty());
}

}  // namespace
}  // namespace smcpc::launch::test
