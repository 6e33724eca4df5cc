// The files DDS Security needs, made with Debian's `openssl` command: a test
// identity CA and permissions CA, one certificate + private key per identity,
// and the governance and permissions documents S/MIME-signed by the
// permissions CA. `mapunc security init` is the front end; the steps are
// public so that tests (and integrators) can build variants, e.g. a document
// signed by another CA.
//
// Layout of a security directory (what dds/security_properties.hpp reads):
//   identity_ca.pem  permissions_ca.pem  governance.xml  governance.p7s
//   private/identity_ca.key  private/permissions_ca.key     (0600, dir 0700)
//   <identity>/cert.pem  <identity>/key.pem (0600)  <identity>/permissions.xml
//   <identity>/permissions.p7s
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace mapunc::dds {

class SecurityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SecurityInitOptions {
  std::string out_dir{};
  std::vector<std::string> identities{};  // each one of kSecurityIdentities
  int days{};                             // identity certificates and permissions; 0 = expired now
  int ca_days{};                          // the two test CAs
};

/// Creates (or refreshes) a security directory. Throws SecurityError naming the
/// file or the openssl command and its output; std::invalid_argument for an
/// unknown identity or a negative day count.
void InitSecurityDir(const SecurityInitOptions& options);

/// Runs `openssl args...`; throws SecurityError with the command line and
/// openssl's output when it fails.
void RunOpenssl(const std::vector<std::string>& args);

/// A self-signed P-256 CA (basicConstraints CA:TRUE), valid `days`.
void MakeCa(const std::string& key_out, const std::string& cert_out, const std::string& subject,
            int days);
/// A P-256 key and a certificate for `subject` (openssl -subj form) signed by the CA.
/// days 0: not_after == not_before == now, i.e. expired from the start.
void MakeIdentityCertificate(const std::string& ca_cert, const std::string& ca_key,
                             const std::string& subject, int days, const std::string& key_out,
                             const std::string& cert_out);
/// S/MIME-signs `in` (multipart/signed, text/plain part) with the signer's certificate.
void SignDocument(const std::string& signer_cert, const std::string& signer_key,
                  const std::string& in, const std::string& out);

void WriteTextFile(const std::string& path, const std::string& text);

/// Why Fast DDS may have refused `identity` of `dir` (it only logs "Cannot
/// create participant"): an expired or not yet valid certificate, one not
/// signed by the directory's identity CA, or documents not signed by its
/// permissions CA; else the remaining causes, listed.
std::string DiagnoseIdentity(const std::string& dir, const std::string& identity);

}  // namespace mapunc::dds
