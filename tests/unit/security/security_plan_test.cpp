// What a secure run grants and how it names things (services/common):
// the permission plan of the paper's topology, the opaque names, the files
// a process needs, and the device key file's format and errors.

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "device_keys.hpp"
#include "opaque_names.hpp"
#include "secure_files.hpp"
#include "security_plan.hpp"
#include "smcpc/config/load.hpp"
#include "smcpc/transport/topics.hpp"

namespace smcpc::service {
namespace {

namespace fs = std::filesystem;
using bus::Topic;

config::Scenario paper(std::vector<std::string> sets = {}) {
  return config::load_scenario(std::string(SMCPC_SOURCE_DIR) + "/config/paper-experiment.yaml",
                               sets);
}

const security::Member& member(const security::Plan& plan, const std::string& id) {
  for (const auto& m : plan.members) {
    if (m.id == id) return m;
  }
  throw std::runtime_error("no member " + id);
}

// The partitions a member is granted for a topic, or nullptr when not at all.
const std::vector<std::string>* granted(const std::vector<security::TopicGrant>& grants,
                                        const std::string& topic) {
  for (const auto& g : grants) {
    if (g.topic == topic) return &g.partitions;
  }
  return nullptr;
}

TEST(SecurityPlan, EachProcessMayPublishOnlyWhatItsRoleNeeds) {
  const auto sc = paper();
  const OpaqueNames names("00112233445566778899aabbccddeeff");
  const auto plan = security_plan(sc, names);
  const std::string pose = names.topic(Topic::pose), command = names.topic(Topic::command),
                    prediction = names.topic(Topic::prediction), truth = names.topic(Topic::truth),
                    status = names.topic(Topic::status);
  const std::string a = "smcpc/run/*/" + names.partition("smcpc/cloud/cloud-a");
  const std::string b = "smcpc/run/*/" + names.partition("smcpc/cloud/cloud-b");
  // Commands and predictions: each cloud node only into its own partition.
  for (const auto& [id, own] : {std::pair{"cloud-node/cloud-a", a}, {"cloud-node/cloud-b", b}}) {
    const auto& m = member(plan, id);
    ASSERT_NE(granted(m.publish, command), nullptr) << id;
    EXPECT_EQ(*granted(m.publish, command), std::vector<std::string>{own}) << id;
    EXPECT_EQ(*granted(m.publish, prediction), std::vector<std::string>{own}) << id;
    EXPECT_EQ(granted(m.publish, pose), nullptr) << id;
    EXPECT_EQ(granted(m.publish, truth), nullptr) << id;
  }
  // Poses: the sensor gateway only, into every partition; truth: the plant only.
  for (const auto& m : plan.members) {
    const bool sensor = m.id == "sensor-gateway";
    EXPECT_EQ(granted(m.publish, pose) != nullptr, sensor) << m.id;
    EXPECT_EQ(granted(m.publish, truth) != nullptr, m.id == "plant") << m.id;
    const bool node = m.id.rfind("cloud-node/", 0) == 0;
    EXPECT_EQ(granted(m.publish, command) != nullptr, node) << m.id;
    // Everyone its own status, in the run's partition; the launcher only reads.
    EXPECT_EQ(granted(m.publish, status) != nullptr, m.id != kLauncherSlot) << m.id;
  }
  auto pose_partitions = *granted(member(plan, "sensor-gateway").publish, pose);
  std::sort(pose_partitions.begin(), pose_partitions.end());
  EXPECT_EQ(pose_partitions, (std::vector<std::string>{std::min(a, b), std::max(a, b)}));
  // abs3's gateway reads commands from cloud-b's partition only.
  EXPECT_EQ(*granted(member(plan, "actuator-gateway/abs3").subscribe, command),
            std::vector<std::string>{b});
  EXPECT_EQ(*granted(member(plan, "plant").publish, truth),
            std::vector<std::string>{"smcpc/run/*"});
  EXPECT_EQ(plan.domain_id, sc.transport.domain_id);
}

TEST(SecurityPlan, AGivenRunIdIsGrantedExactlyAndOpaquely) {
  const auto sc = paper({"transport.run_id=r42"});
  const OpaqueNames names("k");
  const auto plan = security_plan(sc, names);
  const auto& truth = *granted(member(plan, "plant").publish, names.topic(Topic::truth));
  EXPECT_EQ(truth, std::vector<std::string>{"smcpc/run/" + names.run("r42")});
  EXPECT_EQ(truth[0].find("r42"), std::string::npos);
}

TEST(OpaqueNames, NameNothingAndDependOnTheKey) {
  const OpaqueNames one("key-one"), two("key-two");
  for (Topic t : bus::kTopics) {
    const std::string n = one.topic(t);
    EXPECT_EQ(n.rfind("smcpc_", 0), 0u) << "a DDS topic name has no '-'";
    EXPECT_EQ(n.size(), 6u + 16u);
    EXPECT_EQ(n.find(bus::topic_key(t)), std::string::npos) << n;
    EXPECT_NE(n, two.topic(t));
    EXPECT_EQ(n, OpaqueNames("key-one").topic(t)) << "the same key names alike in every process";
  }
  EXPECT_EQ(one.partition(""), "");
  EXPECT_EQ(one.run(""), "");
  EXPECT_EQ(one.run("*"), "*");
  EXPECT_NE(one.partition("smcpc/cloud/a"), one.partition("smcpc/cloud/b"));
  EXPECT_NE(one.partition("x"), one.run("x")) << "a run and a partition of one name differ";
}

TEST(OpaqueNames, ApplyRenamesTopicsRunAndEveryRoutePartition) {
  const OpaqueNames names("k");
  transport::DdsOptions o;
  o.run = "run-7";
  auto& r = o.routes[bus::index(Topic::command)];
  r.partition_of_agent = {"smcpc/cloud/a", "smcpc/cloud/b"};
  r.writes = {"smcpc/cloud/a"};
  r.reads = {"smcpc/cloud/b"};
  names.apply(o);
  EXPECT_EQ(o.run, names.run("run-7"));
  EXPECT_EQ(o.topic_names[bus::index(Topic::pose)], names.topic(Topic::pose));
  EXPECT_EQ(r.partition_of_agent[1], names.partition("smcpc/cloud/b"));
  EXPECT_EQ(r.writes[0], names.partition("smcpc/cloud/a"));
  EXPECT_EQ(r.reads[0], names.partition("smcpc/cloud/b"));
}

class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string t = (fs::temp_directory_path() / "smcpc-plan-XXXXXX").string();
    ASSERT_NE(::mkdtemp(t.data()), nullptr);
    dir_ = t;
  }
  void TearDown() override { fs::remove_all(dir_); }
  void write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
  }
  // The paper's scenario as if its file were in dir_, so that relative
  // paths resolve there.
  config::Scenario scenario(const std::vector<std::string>& sets) {
    std::ifstream in(std::string(SMCPC_SOURCE_DIR) + "/config/paper-experiment.yaml");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return config::load_scenario_from_string(text, (dir_ / "scenario.yaml").string(), sets);
  }
  std::string message(const config::Scenario& sc) {
    try {
      (void)device_keys(sc);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

constexpr const char* kKey = "000102030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1e1f";

TEST_F(TempDir, DeviceKeysAreReadByAgentRelativeToTheScenario) {
  write("keys", std::string("# comment\n\nabs3 ") + kKey + "\nabs1 " + kKey + "  # one\nabs2\t" +
                    kKey + "\n");
  const auto keys = device_keys(scenario({"devices.keys=keys"}));
  ASSERT_EQ(keys.by_agent.size(), 3u);
  EXPECT_EQ(keys.by_agent[0][1], 0x01);
  EXPECT_EQ(keys.by_agent[2][31], 0x1f);
  EXPECT_TRUE(device_keys(scenario({})).empty());
}

TEST_F(TempDir, BadDeviceKeyFilesNameTheLineColumnAndWhatWasExpected) {
  const std::string k = kKey;
  struct Case {
    std::string text, expected;
  } cases[] = {
      {"abs1 " + k + "\nabs9 " + k + "\n", "keys:2:1: expected an agent of the scenario, got abs9"},
      {"abs1 " + k.substr(2) + "\n", "keys:1:6: expected 64 hex digits, got 62 characters"},
      {"abs1 " + k.substr(0, 63) + "g\n", "keys:1:69: expected a hex digit, got 'g'"},
      {"abs1\n", "keys:1:5: expected an agent name and its key, got only a name"},
      {"abs1 " + k + "\nabs1 " + k + "\n", "keys:2:1: expected each agent once, got abs1 again"},
      {"abs1 " + k + "\nabs2 " + k + "\n", "expected a key for every agent, got none for abs3"},
  };
  for (const auto& c : cases) {
    write("keys", c.text);
    const std::string m = message(scenario({"devices.keys=keys"}));
    EXPECT_NE(m.find(c.expected), std::string::npos) << m;
  }
  const std::string missing = message(scenario({"devices.keys=nowhere"}));
  EXPECT_NE(missing.find("devices.keys: cannot read"), std::string::npos) << missing;
}

TEST_F(TempDir, DeviceKeysAreDerivedPerRun) {
  write("keys", std::string("abs1 ") + kKey + "\nabs2 " + kKey + "\nabs3 " + kKey + "\n");
  const auto plain = device_keys(scenario({"devices.keys=keys"}));
  const auto one = device_keys(scenario({"devices.keys=keys", "transport.run_id=one"}));
  const auto again = device_keys(scenario({"devices.keys=keys", "transport.run_id=one"}));
  const auto two = device_keys(scenario({"devices.keys=keys", "transport.run_id=two"}));
  EXPECT_EQ(plain.by_agent[0][1], 0x01) << "without a run id, the file's key";
  EXPECT_NE(one.by_agent[0], plain.by_agent[0]);
  EXPECT_EQ(one.by_agent[0], again.by_agent[0]) << "every process of a run derives alike";
  EXPECT_NE(one.by_agent[0], two.by_agent[0]) << "a frame of one run verifies in no other";
}

TEST_F(TempDir, ANewKeyFileHasAFreshKeyForEveryAgentAndReadsBack) {
  const auto sc = scenario({"devices.keys=keys"});
  const std::string one = new_device_key_file(sc);
  write("keys", one);
  EXPECT_EQ(device_keys(sc).by_agent.size(), 3u);
  EXPECT_NE(one, new_device_key_file(sc)) << "random keys";
}

TEST_F(TempDir, ASecureProcessNeedsItsSlotTheDomainAndARunId) {
  auto sc = scenario({"transport.security={dir: sec}"});
  transport::DdsOptions o;
  o.run = "r";
  auto what = [&](const std::string& id) {
    try {
      apply_security(sc, id, o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(what("plant").find("has no " + (dir_ / "sec" / "ca.pem").string()), std::string::npos)
      << what("plant");
  EXPECT_NE(what("plant").find("smcpc security init"), std::string::npos);
  // Without transport.security nothing changes.
  transport::DdsOptions plain;
  apply_security(scenario({}), "plant", plain);
  EXPECT_FALSE(plain.security.has_value());
  EXPECT_TRUE(plain.topic_names[0].empty());
}

}  // namespace
}  // namespace smcpc::service
