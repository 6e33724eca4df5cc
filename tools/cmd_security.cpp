// `mapunc security init`: a test PKI and the signed DDS Security documents for
// the mapunc identities (dds/security_pki.hpp), ready for `--security DIR`.
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "common/args.hpp"
#include "dds/security_grants.hpp"
#include "dds/security_pki.hpp"
#include "tools/command_registry.hpp"

namespace mapunc::tools {
namespace {

constexpr const char* kHelp =
    "usage: mapunc security init --out DIR [--services bridge,mapper,predictor,observer]\n"
    "                            [--days N] [--ca-days N]\n"
    "\n"
    "Creates a TEST identity CA and permissions CA (kept in DIR/private/), a certificate\n"
    "and private key per identity, the governance document and one permissions document\n"
    "per identity (least privilege, from the topic registry), all S/MIME-signed by the\n"
    "permissions CA with openssl. Existing CAs in DIR are kept, so running it again\n"
    "renews the identities' certificates and documents. Then run any mapunc program\n"
    "with --security DIR --dds-profiles configs/dds/localhost-secure.xml\n"
    "(docs/deploy.md: DDS Security, replacing the test CAs, rotation).\n"
    "\n"
    "options:\n"
    "  --out DIR        the security directory (created if missing)\n"
    "  --services LIST  identities to create (default bridge,mapper,predictor,observer)\n"
    "  --days N         validity of certificates and permissions (default 365; 0: already\n"
    "                   expired, for tests)\n"
    "  --ca-days N      validity of new test CAs (default 3650)\n";

std::vector<std::string> SplitList(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream ss(list);
  for (std::string t; std::getline(ss, t, ',');)
    if (!t.empty()) out.push_back(t);
  return out;
}

int RunInit(int argc, char** argv) {
  const Args args(argc, argv, {"out", "services", "days", "ca-days"}, {});
  if (args.Help()) {
    std::printf("%s", kHelp);
    return 0;
  }
  dds::SecurityInitOptions o;
  o.out_dir = args.Required("out");
  o.identities = args.Has("services") ? SplitList(args.Get("services")) : dds::kSecurityIdentities;
  if (o.identities.empty()) throw ArgError("--services: no identity given");
  o.days = args.Int("days", 365);
  o.ca_days = args.Int("ca-days", 3650);
  if (o.days < 0) throw ArgError("--days must be >= 0");
  if (o.ca_days <= 0) throw ArgError("--ca-days must be > 0");
  for (const auto& id : o.identities) dds::GrantFor(id);  // an unknown name stops here
  dds::InitSecurityDir(o);
  std::printf("security directory %s:\n", o.out_dir.c_str());
  std::printf("  identity_ca.pem permissions_ca.pem governance.p7s (CA keys in private/)\n");
  for (const auto& id : o.identities) {
    const dds::SecurityGrant g = dds::GrantFor(id);
    std::printf("  %s/ (%s): publishes %zu topics, subscribes to %zu, valid %d days\n", id.c_str(),
                dds::SubjectName(id).c_str(), g.publish.size(), g.subscribe.size(), o.days);
  }
  return 0;
}

int RunSecurity(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    std::fputs(kHelp, argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  const std::string sub = argv[1];
  if (sub == "init") return RunInit(argc - 1, argv + 1);
  std::fprintf(stderr, "mapunc security: unknown subcommand '%s' (known: init)\n", sub.c_str());
  return 2;
}

const RegisterCommand kRegister("security",
                                "DDS Security: create test CAs, identities and signed permissions",
                                RunSecurity);

}  // namespace
}  // namespace mapunc::tools
