// smcpc security init: what a secure run needs, for every process of a
// scenario (docs/security.md).

#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "cli_args.hpp"
#include "commands.hpp"
#include "device_keys.hpp"
#include "load_scenario.hpp"
#include "secure_files.hpp"
#include "security_plan.hpp"
#include "smcpc/security/keyed_name.hpp"
#include "smcpc/security/security_dir.hpp"

namespace smcpc::cli {

int run_security_init(const Args& args) {
  const auto scenario = load_or_report(args);
  if (!scenario) return service::kExitUsage;
  const std::filesystem::path out = std::filesystem::absolute(*args.out);
  // Cyclone DDS's security documents take domain ids 0..230.
  if (scenario->transport.domain_id > 230) {
    std::cerr << "smcpc security init: " << scenario->source << ": transport.domain_id "
              << scenario->transport.domain_id
              << " is above 230, the largest DDS Security domain id (Cyclone DDS)\n";
    return service::kExitUsage;
  }
  security::Plan plan;
  try {
    const std::string key = security::random_hex(32);
    plan = service::security_plan(*scenario, service::OpaqueNames(key));
    // One key names the topics, partitions and run (opaque_names) and the
    // certificates' subjects: whoever has it can tell them all apart anyway.
    plan.subject_key = key;
    // Readable by their owner only, like the private keys: whoever holds the
    // names key can tell which opaque name is which, and a device key forges
    // frames. Written before ca.pem, with the rest of the directory.
    plan.secrets = {{service::names_key_file(out).filename().string(), key + "\n"},
                    {"devices.keys", service::new_device_key_file(*scenario)}};
    security::write_security_dir(plan, out);
  } catch (const std::runtime_error& e) {
    std::cerr << "smcpc security init: " << e.what() << '\n';
    return service::kExitFailed;
  }
  std::cout << "smcpc security init: wrote a CA, " << plan.members.size()
            << " identities and their permissions for " << scenario->source << " (domain "
            << plan.domain_id << ") into " << out.string() << "\n"
            << "  turn it on with: transport: {security: {dir: " << out.string() << "}}\n"
            << "  and authenticate the device frames with: devices: {keys: "
            << (out / "devices.keys").string() << "}\n"
            << "  keep " << (out / "ca.key").string()
            << " off the run's hosts; give each host only the slots of its processes\n";
  return service::kExitOk;
}

}  // namespace smcpc::cli
