#include "plan_check.hpp"

#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace smcpc::security::detail {

namespace {

[[noreturn]] void fault(const std::string& what) {
  throw std::runtime_error("security plan: " + what);
}

bool has_control_character(const std::string& text) {
  for (const char c : text) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) return true;
  }
  return false;
}

void check_grants(const Member& m, const std::vector<TopicGrant>& grants, const char* direction) {
  std::set<std::string> seen;
  for (const TopicGrant& g : grants) {
    const std::string where = "process \"" + m.id + "\" " + direction + " ";
    if (g.topic.empty()) fault(where + "an empty topic name");
    if (has_control_character(g.topic)) fault(where + "a topic with a control character");
    // Two grants of one topic would need two rules, and the vendors only
    // read the first rule naming a topic: merge the partitions instead.
    if (!seen.insert(g.topic).second) fault(where + "topic \"" + g.topic + "\" twice");
    for (const std::string& p : g.partitions) {
      if (has_control_character(p)) {
        fault(where + "topic \"" + g.topic + "\" in a partition with a control character");
      }
    }
  }
}

}  // namespace

void check_plan(const Plan& plan) {
  if (plan.domain_id < 0 || plan.domain_id > 232) {
    fault("domain id " + std::to_string(plan.domain_id) + " is outside 0..232");
  }
  if (plan.valid_years < 1 || plan.valid_years > 100) {
    fault("valid_years " + std::to_string(plan.valid_years) + " is outside 1..100");
  }
  std::set<std::string> slots;
  for (const Member& m : plan.members) {
    if (m.id.empty()) fault("a process with an empty id");
    if (m.id.find('\0') != std::string::npos) fault("a process id with a NUL character");
    const std::string slot = slot_of(m.id);
    if (slot == "." || slot == "..") fault("process id \"" + m.id + "\" cannot name a directory");
    // "a/b" and "a.b" share a slot: their files would overwrite each other.
    if (!slots.insert(slot).second) {
      fault("process id \"" + m.id + "\" repeats, or shares its slot \"" + slot + "\"");
    }
    if (m.publish.empty() && m.subscribe.empty()) {
      fault("process \"" + m.id + "\" is granted no topic");
    }
    check_grants(m, m.publish, "publishes");
    check_grants(m, m.subscribe, "subscribes to");
  }
  if (plan.subject_key.size() < 16) {
    fault("the subject key has " + std::to_string(plan.subject_key.size()) +
          " characters, fewer than 16");
  }
  // A secret shares the directory with the slots and the CA's files: it
  // must overwrite none of them, and stay in the directory.
  std::set<std::string> names{"ca.pem", "ca.key", "governance.xml", "governance.p7s",
                              "identities.json"};
  for (const SecretFile& secret : plan.secrets) {
    const std::string& n = secret.name;
    if (n.empty() || n.front() == '.' || n.find('/') != std::string::npos ||
        n.find('\0') != std::string::npos) {
      fault("secret file name \"" + n + "\" is not a plain visible file name");
    }
    if (slots.contains(n) || !names.insert(n).second) {
      fault("secret file name \"" + n + "\" names another file of the directory");
    }
  }
}

}  // namespace smcpc::security::detail
