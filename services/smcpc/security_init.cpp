// smcpc security init: what a secure run needs, for every process of a
// scenario (docs/security.md).

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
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
namespace {

// Readable by its owner only, like the private keys: whoever holds the
// names key can tell which opaque name is which, and a device key forges
// frames.
void write_secret(const std::filesystem::path& path, const std::string& text) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) {
    throw std::runtime_error("cannot create " + path.string() + ": " + std::strerror(errno));
  }
  const bool ok = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  ::close(fd);
  if (!ok) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace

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
    security::write_security_dir(plan, out);
    write_secret(service::names_key_file(out), key + "\n");
    write_secret(out / "devices.keys", service::new_device_key_file(*scenario));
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
