#include "participant.hpp"

#include <fastrtps/attributes/LibrarySettingsAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <cstdlib>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>

#include "smcpc/transport/loopback_configs.hpp"
#include "smcpc/transport/network_profiles.hpp"

namespace smcpc::transport::fastdds {

using eprosima::fastdds::dds::DomainParticipant;
using eprosima::fastdds::dds::DomainParticipantFactory;
using eprosima::fastdds::dds::DomainParticipantQos;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

// Intra-process delivery would run a same-process reader's handler on the
// writer's thread, so publish() would block on subscribers, which the bus
// contract rules out. Set once, before the first participant.
void disable_intraprocess_delivery() {
  static std::once_flag once;
  std::call_once(once, [] {
    eprosima::fastrtps::LibrarySettingsAttributes settings;
    settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
    eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
  });
}

// Parses each profile text once per process and returns the name of its
// participant profile, to be fetched by name: the factory's cached default
// QoS is not refreshed by a later load (docs/transport.md#profile-loading-pitfall).
std::string load_profile(const std::optional<LanOptions>& lan) {
  static std::mutex mutex;
  static std::map<std::string, std::string> loaded;  // profile text -> participant profile
  const std::lock_guard lock(mutex);
  std::string name = kFastDdsLoopbackProfile;
  std::string xml;
  if (lan) {
    name = "smcpc_lan_" + std::to_string(loaded.size());
    xml = fastdds_lan_profiles(*lan, name);
    // The same interface and peers again: the same text but for the name.
    for (const auto& [text, known] : loaded) {
      if (text == fastdds_lan_profiles(*lan, known)) return known;
    }
  } else {
    xml = std::string(fastdds_loopback_profile());
    if (const auto it = loaded.find(xml); it != loaded.end()) return it->second;
  }
  auto* factory = DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_string(xml.data(), xml.size()) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error(
        "fastdds: cannot load the participant profile '" + name + "'" +
        (lan ? " made for interface " + lan->interface : std::string(" (config/dds/fastdds-loopback.xml)")));
  }
  loaded.emplace(xml, name);
  return name;
}

// The participant's listener gets no entity statuses: a participant
// listener that took data_on_readers would take over every reader's
// data_available. Authentication is not a status and still arrives.
const eprosima::fastdds::dds::StatusMask kListenerMask = eprosima::fastdds::dds::StatusMask::none();

// The builtin plugins and their files, as participant properties (Fast DDS
// reads them when the participant is created). Paths are file:// URIs.
void add_security(DomainParticipantQos& qos, const SecurityFiles& files) {
  auto& props = qos.properties().properties();
  auto file = [](const std::string& path) { return "file://" + path; };
  const std::pair<const char*, std::string> kv[] = {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {"dds.sec.auth.builtin.PKI-DH.identity_ca", file(files.identity_ca)},
      {"dds.sec.auth.builtin.PKI-DH.identity_certificate", file(files.identity_certificate)},
      {"dds.sec.auth.builtin.PKI-DH.private_key", file(files.private_key)},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {"dds.sec.access.builtin.Access-Permissions.permissions_ca", file(files.permissions_ca)},
      {"dds.sec.access.builtin.Access-Permissions.governance", file(files.governance)},
      {"dds.sec.access.builtin.Access-Permissions.permissions", file(files.permissions)},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
  for (const auto& [name, value] : kv) props.emplace_back(name, value);
}

}  // namespace

DomainParticipant* create_participant(const DdsOptions& options,
                                      eprosima::fastdds::dds::DomainParticipantListener* listener) {
  const int domain_id = options.domain_id;
  const bool loopback_only = options.loopback_only;
  const auto& lan = options.lan;
  disable_intraprocess_delivery();
  auto* factory = DomainParticipantFactory::get_instance();
  const char* user_file = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE");
  const bool user_profiles = user_file != nullptr && *user_file != '\0';
  DomainParticipant* p = nullptr;
  if (loopback_only && !user_profiles) {
    const std::string profile = load_profile(lan);
    DomainParticipantQos qos;
    if (factory->get_participant_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("fastdds: no participant profile '" + profile +
                               "' after loading it");
    }
    if (options.security) add_security(qos, *options.security);
    p = factory->create_participant(domain_id, qos, listener, kListenerMask);
  } else {
    // The user's FASTRTPS_DEFAULT_PROFILES_FILE (or the library default) wins.
    factory->load_profiles();
    DomainParticipantQos qos = factory->get_default_participant_qos();
    if (options.security) add_security(qos, *options.security);
    p = factory->create_participant(domain_id, qos, listener, kListenerMask);
  }
  if (p == nullptr) {
    throw std::runtime_error(
        "fastdds: cannot create a participant on domain " + std::to_string(domain_id) +
        (user_profiles ? std::string(" with FASTRTPS_DEFAULT_PROFILES_FILE=") + user_file : "") +
        (options.security ? " with DDS Security (its files: " + options.security->permissions +
                                " and the others beside it; Fast DDS's log says which failed)"
                          : std::string()));
  }
  return p;
}

}  // namespace smcpc::transport::fastdds
