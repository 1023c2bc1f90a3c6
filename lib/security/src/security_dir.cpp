// write_security_dir: the order of the work and where each file goes. What
// the files hold is made in certificates, documents and smime.

#include "smcpc/security/security_dir.hpp"

#include <ctime>
#include <stdexcept>
#include <system_error>

#include "certificates.hpp"
#include "documents.hpp"
#include "files.hpp"
#include "names.hpp"
#include "plan_check.hpp"
#include "smime.hpp"

namespace smcpc::security {

namespace fs = std::filesystem;

IdentityFiles identity_files(const fs::path& dir, const std::string& process_id) {
  const fs::path root = fs::absolute(dir).lexically_normal();
  const fs::path slot = root / slot_of(process_id);
  return {.identity_ca = root / "ca.pem",
          .identity_certificate = slot / "identity.pem",
          .private_key = slot / "identity.key",
          .permissions_ca = root / "ca.pem",
          .governance = root / "governance.p7s",
          .permissions = slot / "permissions.p7s"};
}

void write_security_dir(const Plan& plan, const fs::path& dir) {
  using detail::FileMode;
  using detail::write_file;
  detail::check_plan(plan);

  std::error_code error;
  fs::create_directories(dir, error);
  if (error) throw std::runtime_error("creating " + dir.string() + ": " + error.message());
  const detail::DirectoryLock lock(dir);

  // ca.pem is written last: a directory holding it is complete, and a run
  // that died halfway leaves one this function may write again.
  const fs::path ca_pem = fs::absolute(dir).lexically_normal() / "ca.pem";
  const bool has_ca = fs::exists(ca_pem, error);
  if (error) throw std::runtime_error("checking " + ca_pem.string() + ": " + error.message());
  if (has_ca) {
    throw std::runtime_error(ca_pem.string() +
                             " exists: refusing to replace a security directory's CA (its "
                             "identities and permissions would no longer verify)");
  }

  const detail::Validity validity = detail::validity_from(std::time(nullptr), plan.valid_years);
  const detail::Credential ca = detail::make_ca(validity);

  const fs::path root = ca_pem.parent_path();
  const std::string governance = detail::governance_xml(plan.domain_id);
  write_file(root / "governance.xml", governance, FileMode::kPublic);
  write_file(root / "governance.p7s", detail::smime_sign(ca, governance), FileMode::kPublic);

  for (const Member& m : plan.members) {
    const IdentityFiles files = identity_files(root, m.id);
    const fs::path slot = files.identity_certificate.parent_path();
    fs::create_directories(slot, error);
    if (error) throw std::runtime_error("creating " + slot.string() + ": " + error.message());

    const detail::Credential id =
        detail::make_identity(ca, detail::common_name_of(m.id, plan.subject_key), validity);
    write_file(files.private_key, detail::private_key_pem(id.key.get()), FileMode::kSecret);
    write_file(files.identity_certificate, detail::certificate_pem(id.cert.get()),
               FileMode::kPublic);
    const std::string permissions = detail::permissions_xml(m, plan, validity);
    write_file(slot / "permissions.xml", permissions, FileMode::kPublic);
    write_file(files.permissions, detail::smime_sign(ca, permissions), FileMode::kPublic);
  }

  write_file(root / "identities.json", detail::identities_json(plan), FileMode::kPublic);
  for (const SecretFile& secret : plan.secrets) {
    write_file(root / secret.name, secret.content, FileMode::kSecret);
  }
  write_file(root / "ca.key", detail::private_key_pem(ca.key.get()), FileMode::kSecret);
  write_file(ca_pem, detail::certificate_pem(ca.cert.get()), FileMode::kPublic);
  lock.sync();
}

}  // namespace smcpc::security
