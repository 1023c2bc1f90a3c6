#include "secure_files.hpp"

#include <fstream>
#include <iterator>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "opaque_names.hpp"
#include "smcpc/security/security_dir.hpp"

namespace smcpc::service {
namespace fs = std::filesystem;

fs::path security_dir(const config::Scenario& scenario) {
  const std::string& dir = scenario.transport.security_dir;
  if (dir.empty()) return {};
  fs::path p(dir);
  if (p.is_absolute()) return p;
  return fs::path(scenario.source).parent_path() / p;
}

namespace {

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

fs::path names_key_file(const fs::path& dir) {
  return dir / "names.key";
}

void apply_security(const config::Scenario& scenario, const std::string& process_id,
                    transport::DdsOptions& options) {
  const fs::path dir = security_dir(scenario);
  if (dir.empty()) return;
  const std::string where = scenario.source + ": transport.security.dir " + dir.string();
  const auto f = security::identity_files(dir, process_id);
  const std::string again =
      "; make it with `smcpc security init " + scenario.source + " --out " + dir.string() + "`";
  const fs::path key_file = names_key_file(dir);
  for (const fs::path* p : {&f.identity_ca, &f.identity_certificate, &f.private_key,
                            &f.permissions_ca, &f.governance, &f.permissions, &key_file}) {
    std::error_code ec;
    if (!fs::is_regular_file(*p, ec)) {
      std::string message = where;
      message += " has no " + p->string();
      message += " (for " + process_id + ")";
      message += again;
      throw std::invalid_argument(message);
    }
  }
  // The governance names the one domain it was made for; another domain
  // would fail later, inside the vendor, with a less helpful message.
  const std::string domain = "<id>" + std::to_string(scenario.transport.domain_id) + "</id>";
  if (read_text(f.governance).find(domain) == std::string::npos) {
    throw std::invalid_argument(where +
                                " was made for another DDS domain than transport.domain_id " +
                                std::to_string(scenario.transport.domain_id) + again);
  }
  if (options.run.empty() && !options.watch_every_run) {
    throw std::invalid_argument(
        scenario.source +
        " has transport.security but no transport.run_id: the permissions grant the run's "
        "partitions only. smcpc launch makes one; a process started on its own needs --set "
        "transport.run_id=NAME, the same for every process of the run");
  }
  std::string key = read_text(key_file);
  while (!key.empty() && (key.back() == '\n' || key.back() == '\r')) key.pop_back();
  if (key.empty())
    throw std::invalid_argument(where + ": " + key_file.string() + " is empty" + again);
  options.security = transport::SecurityFiles{
      f.identity_ca.string(),    f.identity_certificate.string(), f.private_key.string(),
      f.permissions_ca.string(), f.governance.string(),           f.permissions.string()};
  OpaqueNames(std::move(key)).apply(options);
}

}  // namespace smcpc::service
