#include "dds/security_pki.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>

#include "dds/security_documents.hpp"
#include "dds/security_grants.hpp"

extern char** environ;

namespace mapunc::dds {
namespace {

void MakeDir(const std::string& path, mode_t mode) {
  if (::mkdir(path.c_str(), mode) != 0 && errno != EEXIST)
    throw SecurityError("cannot create directory '" + path + "': " + std::strerror(errno));
  ::chmod(path.c_str(), mode);
}

void MakePrivate(const std::string& path) {
  if (::chmod(path.c_str(), 0600) != 0)
    throw SecurityError("cannot restrict '" + path + "' to its owner: " + std::strerror(errno));
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

void WriteTextFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::trunc);
  out << text;
  if (!out) throw SecurityError("cannot write '" + path + "'");
}

void RunOpenssl(const std::vector<std::string>& args) {
  char log_path[] = "/tmp/mapunc-openssl-XXXXXX";
  const int log_fd = ::mkstemp(log_path);
  if (log_fd < 0)
    throw SecurityError(std::string("cannot create a temporary file: ") + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, log_fd, STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, log_fd, STDERR_FILENO);
  std::vector<std::string> all = {"openssl"};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int spawn_error = posix_spawnp(&pid, "openssl", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(log_fd);
  int status = 0;
  if (spawn_error == 0) ::waitpid(pid, &status, 0);
  const std::string output = ReadAll(log_path);
  ::unlink(log_path);
  std::string command;
  for (const auto& a : all) command += (command.empty() ? "" : " ") + a;
  if (spawn_error != 0)
    throw SecurityError("cannot run '" + command + "': " + std::strerror(spawn_error) +
                        " (install Debian's openssl package: scripts/ensure_deps)");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw SecurityError("'" + command + "' failed: " + output);
}

void MakeCa(const std::string& key_out, const std::string& cert_out, const std::string& subject,
            int days) {
  RunOpenssl(
      {"genpkey", "-algorithm", "EC", "-pkeyopt", "ec_paramgen_curve:P-256", "-out", key_out});
  MakePrivate(key_out);
  RunOpenssl({"req", "-x509", "-new", "-key", key_out, "-sha256", "-days", std::to_string(days),
              "-subj", subject, "-addext", "basicConstraints=critical,CA:TRUE", "-addext",
              "keyUsage=critical,keyCertSign,cRLSign,digitalSignature", "-out", cert_out});
}

void MakeIdentityCertificate(const std::string& ca_cert, const std::string& ca_key,
                             const std::string& subject, int days, const std::string& key_out,
                             const std::string& cert_out) {
  RunOpenssl(
      {"genpkey", "-algorithm", "EC", "-pkeyopt", "ec_paramgen_curve:P-256", "-out", key_out});
  MakePrivate(key_out);
  const std::string csr = cert_out + ".csr";
  RunOpenssl({"req", "-new", "-key", key_out, "-sha256", "-subj", subject, "-out", csr});
  // Serials from a file beside the CA key: certificates re-issued on rotation stay distinct.
  RunOpenssl({"x509", "-req", "-in", csr, "-CA", ca_cert, "-CAkey", ca_key, "-sha256", "-days",
              std::to_string(days), "-CAserial", ca_key + ".srl", "-CAcreateserial", "-out",
              cert_out});
  ::unlink(csr.c_str());
}

void SignDocument(const std::string& signer_cert, const std::string& signer_key,
                  const std::string& in, const std::string& out) {
  RunOpenssl({"smime", "-sign", "-text", "-in", in, "-out", out, "-signer", signer_cert, "-inkey",
              signer_key});
}

namespace {
bool OpensslSucceeds(const std::vector<std::string>& args) {
  try {
    RunOpenssl(args);
    return true;
  } catch (const SecurityError&) {
    return false;
  }
}
}  // namespace

std::string DiagnoseIdentity(const std::string& dir, const std::string& identity) {
  const std::string cert = dir + "/" + identity + "/cert.pem";
  if (!OpensslSucceeds({"x509", "-noout", "-checkend", "0", "-in", cert}))
    return "the certificate " + cert + " has expired (renew it: docs/deploy.md, rotation)";
  if (!OpensslSucceeds({"verify", "-CAfile", dir + "/identity_ca.pem", cert}))
    return "the certificate " + cert + " is not valid under " + dir +
           "/identity_ca.pem (not yet valid, or issued by another CA)";
  for (const std::string& doc :
       {dir + "/governance.p7s", dir + "/" + identity + "/permissions.p7s"})
    if (!OpensslSucceeds({"smime", "-verify", "-in", doc, "-CAfile", dir + "/permissions_ca.pem",
                          "-out", "/dev/null"}))
      return doc + " is not signed by " + dir + "/permissions_ca.pem";
  return "certificate and signatures check out; see the Fast DDS log above (permissions "
         "subject or validity, governance content)";
}

void InitSecurityDir(const SecurityInitOptions& o) {
  if (o.days < 0) throw std::invalid_argument("--days must be >= 0");
  if (o.ca_days <= 0) throw std::invalid_argument("CA validity must be > 0 days");
  if (o.out_dir.empty()) throw std::invalid_argument("no output directory");
  std::vector<SecurityGrant> grants;
  for (const auto& id : o.identities) grants.push_back(GrantFor(id));  // unknown: throws first

  const std::string& d = o.out_dir;
  MakeDir(d, 0755);
  MakeDir(d + "/private", 0700);
  const std::string identity_ca = d + "/identity_ca.pem";
  const std::string identity_ca_key = d + "/private/identity_ca.key";
  const std::string permissions_ca = d + "/permissions_ca.pem";
  const std::string permissions_ca_key = d + "/private/permissions_ca.key";
  // The CAs are made once: re-running init for more identities or to renew
  // certificates keeps every identity already issued valid.
  if (::access(identity_ca.c_str(), F_OK) != 0 || ::access(identity_ca_key.c_str(), F_OK) != 0)
    MakeCa(identity_ca_key, identity_ca, "/O=mapunc/CN=mapunc test identity CA", o.ca_days);
  if (::access(permissions_ca.c_str(), F_OK) != 0 ||
      ::access(permissions_ca_key.c_str(), F_OK) != 0)
    MakeCa(permissions_ca_key, permissions_ca, "/O=mapunc/CN=mapunc test permissions CA",
           o.ca_days);

  WriteTextFile(d + "/governance.xml", GovernanceXml());
  SignDocument(permissions_ca, permissions_ca_key, d + "/governance.xml", d + "/governance.p7s");

  const int64_t now = static_cast<int64_t>(std::time(nullptr));
  const Validity validity{now, now + static_cast<int64_t>(o.days) * 86400};
  for (const auto& g : grants) {
    const std::string dir = d + "/" + g.identity;
    MakeDir(dir, 0755);
    MakeIdentityCertificate(identity_ca, identity_ca_key, OpensslSubject(g.identity), o.days,
                            dir + "/key.pem", dir + "/cert.pem");
    WriteTextFile(dir + "/permissions.xml", PermissionsXml(g, SubjectName(g.identity), validity));
    SignDocument(permissions_ca, permissions_ca_key, dir + "/permissions.xml",
                 dir + "/permissions.p7s");
  }
}

}  // namespace mapunc::dds
