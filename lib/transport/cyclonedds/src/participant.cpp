#include "participant.hpp"

#include <cstdlib>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>

namespace smcpc::transport::cyclonedds {
namespace {

// Ports are 7400 + 250 d (16 bits), so 232 is the largest usable domain id.
constexpr int kMaxDomainId = 232;

struct SharedDomain {
  dds_entity_t domain = 0;
  int users = 0;
};

// Several buses of one domain id may live in one process (the contract tests
// put a publisher and a subscriber side by side), but dds_create_domain may be
// called only once per id: count the users. Created on first use and never
// destroyed, so that a bus in static storage can still release its domain
// during static destruction.
std::mutex& domains_mutex() {
  static auto* m = new std::mutex;
  return *m;
}
std::map<int, SharedDomain>& domains() {
  static auto* d = new std::map<int, SharedDomain>;
  return *d;
}

bool user_config_present() {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  return uri != nullptr && *uri != '\0';
}

void acquire_domain(int id, const std::string& config) {
  std::lock_guard<std::mutex> lock(domains_mutex());
  SharedDomain& d = domains()[id];
  if (d.users == 0) {
    const dds_entity_t dom = dds_create_domain(static_cast<dds_domainid_t>(id), config.c_str());
    if (dom < 0) {
      domains().erase(id);
      throw std::runtime_error(
          error_text("cyclonedds: cannot create domain " + std::to_string(id), dom));
    }
    d.domain = dom;
  }
  ++d.users;
}

void release_domain(int id) {
  std::lock_guard<std::mutex> lock(domains_mutex());
  auto it = domains().find(id);
  if (it == domains().end()) return;
  if (--it->second.users == 0) {
    dds_delete(it->second.domain);
    domains().erase(it);
  }
}

// The builtin plugins (Debian's libddsc0 ships them; found by their bare
// library names) and their files, as participant QoS properties.
void add_security(dds_qos_t* qos, const SecurityFiles& files) {
  auto file = [](const std::string& path) { return "file://" + path; };
  const std::pair<const char*, std::string> kv[] = {
      {"dds.sec.auth.library.path", "dds_security_auth"},
      {"dds.sec.auth.library.init", "init_authentication"},
      {"dds.sec.auth.library.finalize", "finalize_authentication"},
      {"dds.sec.auth.identity_ca", file(files.identity_ca)},
      {"dds.sec.auth.identity_certificate", file(files.identity_certificate)},
      {"dds.sec.auth.private_key", file(files.private_key)},
      {"dds.sec.access.library.path", "dds_security_ac"},
      {"dds.sec.access.library.init", "init_access_control"},
      {"dds.sec.access.library.finalize", "finalize_access_control"},
      {"dds.sec.access.permissions_ca", file(files.permissions_ca)},
      {"dds.sec.access.governance", file(files.governance)},
      {"dds.sec.access.permissions", file(files.permissions)},
      {"dds.sec.crypto.library.path", "dds_security_crypto"},
      {"dds.sec.crypto.library.init", "init_crypto"},
      {"dds.sec.crypto.library.finalize", "finalize_crypto"},
  };
  for (const auto& [name, value] : kv) dds_qset_prop(qos, name, value.c_str());
}

}  // namespace

std::string error_text(const std::string& what, dds_return_t rc) {
  return what + ": " + dds_strretcode(rc);
}

dds_return_t check(dds_return_t rc, const std::string& what) {
  if (rc < 0) throw std::runtime_error(error_text(what, rc));
  return rc;
}

Participant::Participant(int domain_id, bool loopback_only, const std::string& config,
                         const std::optional<SecurityFiles>& security)
    : domain_id_(domain_id) {
  if (domain_id < 0 || domain_id > kMaxDomainId) {
    throw std::invalid_argument("cyclonedds: domain id " + std::to_string(domain_id) +
                                " outside 0.." + std::to_string(kMaxDomainId));
  }
  // A user's CYCLONEDDS_URI wins: Cyclone reads it when the participant
  // creates the domain implicitly.
  if (loopback_only && !user_config_present()) {
    acquire_domain(domain_id, config);
    holds_domain_ = true;
  }
  dds_qos_t* qos = nullptr;
  if (security) {
    qos = dds_create_qos();
    add_security(qos, *security);
  }
  const dds_entity_t pp =
      dds_create_participant(static_cast<dds_domainid_t>(domain_id), qos, nullptr);
  if (qos != nullptr) dds_delete_qos(qos);
  if (pp < 0) {
    close();
    throw std::runtime_error(
        error_text("cyclonedds: cannot create participant on domain " + std::to_string(domain_id) +
                       (security ? " with DDS Security (its files: " + security->permissions +
                                       " and the others beside it; Cyclone's log says which failed)"
                                 : std::string()),
                   pp));
  }
  participant_ = pp;
}

Participant::~Participant() {
  close();
}

void Participant::close() {
  if (participant_ > 0) {
    dds_delete(participant_);
    participant_ = 0;
  }
  if (holds_domain_) {
    holds_domain_ = false;
    release_domain(domain_id_);
  }
}

}  // namespace smcpc::transport::cyclonedds
