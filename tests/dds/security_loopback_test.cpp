// DDS Security on loopback (configs/dds/localhost-secure.xml), with identities
// made by `mapunc security init`: outsiders see and get nothing, forged
// health and maps from outsiders or from identities without the grant are
// not delivered, expired certificates and half-configured participants are
// refused. Every in-process participant is secured; every outsider is a
// separate process (`mapunc topic`, security_forger) on the plain profile.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "common/time.hpp"
#include "dds/participant.hpp"
#include "dds/security_documents.hpp"
#include "dds/security_grants.hpp"
#include "dds/security_pki.hpp"
#include "dds/topic_registry.hpp"
#include "tests/dds/security_fixtures.hpp"
#include "tests/dds/subprocess.hpp"

namespace mapunc::dds {
namespace {

using namespace std::chrono_literals;
using namespace testing;

// Writes ego states at 10 Hz from a thread until destroyed.
class EgoPublisher {
 public:
  explicit EgoPublisher(Participant& p) : writer_(p.CreateWriter<msg::EgoState>(kEgoStateTopic)) {
    thread_ = std::thread([this] {
      while (!stop_) {
        msg::EgoState e;
        e.header().stamp_ns(WallNowNs());
        writer_->Write(e);
        std::this_thread::sleep_for(100ms);
      }
    });
  }
  ~EgoPublisher() {
    stop_ = true;
    thread_.join();
  }
  Writer<msg::EgoState>& writer() { return *writer_; }

 private:
  std::unique_ptr<Writer<msg::EgoState>> writer_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

std::string LineOf(const std::vector<std::string>& lines, const std::string& prefix) {
  for (const auto& l : lines)
    if (l.rfind(prefix, 0) == 0) return l;
  return "";
}

TEST(SecurityLoopback, ParticipantWithoutCertificateDiscoversNoTopicAndReceivesNothing) {
  constexpr int kDomain = 60;
  const std::string dir = InitSecurity("nocert");
  ASSERT_FALSE(dir.empty());
  Participant bridge(Secure(kDomain, dir, "bridge"), "mapunc-bridge");
  EgoPublisher ego(bridge);
  const std::vector<std::string> domain = {"--domain-id", std::to_string(kDomain)};

  // The outsider: plain configs/dds/localhost.xml, no certificate.
  Subprocess list(kMapunc, With({"topic", "list", "--wait-s", "4"}, domain));
  Subprocess echo(kMapunc, With({"topic", "echo", std::string(kEgoStateTopic), "--count", "1",
                                 "--timeout-s", "5"},
                                domain));
  ASSERT_TRUE(list.started() && echo.started());
  EXPECT_FALSE(echo.WaitForLine("# mapunc/ego_state", 8s));
  EXPECT_EQ(echo.Wait(10s), 1);          // "nothing on mapunc/ego_state"
  list.WaitForLine("no-such-line", 8s);  // reads every line until list exits
  EXPECT_EQ(list.Wait(5s), 0);
  const std::string row = LineOf(list.lines(), kEgoStateTopic);
  ASSERT_FALSE(row.empty());
  EXPECT_EQ(row.back(), '-') << row;  // no publisher seen
  for (const auto& l : list.lines()) EXPECT_EQ(l.find("mapunc-bridge"), std::string::npos) << l;
  EXPECT_EQ(ego.writer().Stats().matched, 0u);

  // The same tools with the observer identity see the writer and its samples.
  Subprocess secured_list(kMapunc,
                          With(With({"topic", "list", "--wait-s", "4"}, domain), SecureFlags(dir)));
  Subprocess secured_echo(
      kMapunc,
      With(With({"topic", "echo", std::string(kEgoStateTopic), "--count", "1", "--timeout-s", "20"},
                domain),
           SecureFlags(dir)));
  EXPECT_TRUE(secured_echo.WaitForLine("# mapunc/ego_state", 25s));
  EXPECT_EQ(secured_echo.Wait(10s), 0);
  secured_list.WaitForLine("no-such-line", 10s);
  EXPECT_EQ(secured_list.Wait(5s), 0);
  const std::string secured_row = LineOf(secured_list.lines(), kEgoStateTopic);
  EXPECT_NE(secured_row.find("mapunc-bridge"), std::string::npos) << secured_row;
}

TEST(SecurityLoopback, ForgedHealthDoesNotReachASecuredObserver) {
  constexpr int kDomain = 61;
  const std::string dir = InitSecurity("health");
  ASSERT_FALSE(dir.empty());
  Participant observer(Secure(kDomain, dir, "observer"), "observer");
  Inbox inbox;
  auto health = observer.CreateReader<msg::ServiceHealth>(kHealthTopic, &inbox, 64);
  const std::vector<std::string> forge = {"--kind", "health",      "--duration-s",
                                          "5",      "--domain-id", std::to_string(kDomain)};
  {
    Subprocess outsider(kForger, forge);  // plain profile, no certificate
    ASSERT_TRUE(outsider.WaitForLine("forger: writing", 20s));
    EXPECT_TRUE(outsider.WaitForLine("forger: wrote", 20s));
    EXPECT_EQ(outsider.Wait(10s), 0);
  }
  EXPECT_EQ(health->Stats().received, 0u);
  EXPECT_EQ(health->Stats().matched, 0u);

  // Control: the same process with the observer's security directory and an
  // identity granted health (the bridge) is delivered, so the reader works.
  // (A granted identity can still name any service in the sample: health
  // permission is per topic, not per service name.)
  Subprocess insider(kForger, With(With(forge, kWaitForReader), SecureFlags(dir, "bridge")));
  ASSERT_TRUE(insider.WaitForLine("forger: writing", 40s));
  EXPECT_TRUE(insider.WaitForLine("forger: wrote", 20s));
  EXPECT_EQ(insider.Wait(10s), 0);
  EXPECT_GT(health->Stats().received, 0u);
}

TEST(SecurityLoopback, ValidIdentityWithoutTheGrantCannotPublishTheMap) {
  constexpr int kDomain = 62;
  const std::string dir = InitSecurity("grant");
  ASSERT_FALSE(dir.empty());
  {
    Participant bridge(Secure(kDomain, dir, "bridge"), "mapunc-bridge");
    try {
      bridge.CreateWriter<msg::ProbVectorMap>(kMapTopic);
      ADD_FAILURE() << "the bridge identity created a mapunc/map writer";
    } catch (const DdsError& e) {
      EXPECT_NE(std::string(e.what()).find("permissions of 'bridge'"), std::string::npos)
          << e.what();
    }
    EXPECT_NO_THROW(bridge.CreateWriter<msg::TrackedObjects>(kTracksTopic));
    Participant observer(Secure(kDomain, dir, "observer"), "observer");
    EXPECT_THROW(observer.CreateWriter<msg::ServiceHealth>(kHealthTopic), DdsError);
    EXPECT_NO_THROW(observer.CreateReader<msg::ProbVectorMap>(kMapTopic, nullptr));
  }

  // A genuine bridge certificate with permissions to publish the map, signed by
  // a rogue permissions CA: the local checks pass (the forger gets its writer),
  // the secured reader refuses the participant.
  Participant observer(Secure(kDomain, dir, "observer"), "observer");
  auto maps = observer.CreateReader<msg::ProbVectorMap>(kMapTopic, nullptr, 64);
  const std::vector<std::string> forge = {"--kind", "map",         "--duration-s",
                                          "5",      "--domain-id", std::to_string(kDomain)};
  const std::string rogue = ForgePermissions(dir, "bridge");
  {
    Subprocess forger(kForger, With(forge, SecureFlags(rogue, "bridge")));
    ASSERT_TRUE(forger.WaitForLine("forger: writing", 20s));
    EXPECT_TRUE(forger.WaitForLine("forger: wrote", 20s));
    EXPECT_EQ(forger.Wait(10s), 0);
  }
  EXPECT_EQ(maps->Stats().received, 0u);
  EXPECT_EQ(maps->Stats().matched, 0u);
  {  // The genuine bridge permissions: the forger's writer is refused outright.
    Subprocess forger(kForger, With(forge, SecureFlags(dir, "bridge")));
    EXPECT_TRUE(forger.WaitForLine("forger: refused", 20s));
    EXPECT_NE(forger.matched_line().find("permissions of 'bridge'"), std::string::npos)
        << forger.matched_line();
    EXPECT_EQ(forger.Wait(10s), 1);
  }
  EXPECT_EQ(maps->Stats().received, 0u);
  {  // Control: the mapper identity is delivered.
    Subprocess mapper(kForger, With(With(forge, kWaitForReader), SecureFlags(dir, "mapper")));
    ASSERT_TRUE(mapper.WaitForLine("forger: writing", 40s));
    EXPECT_TRUE(mapper.WaitForLine("forger: wrote", 20s));
    EXPECT_EQ(mapper.Wait(10s), 0);
  }
  EXPECT_GT(maps->Stats().received, 0u);
}

TEST(SecurityLoopback, ExpiredCertificateIsRefused) {
  constexpr int kDomain = 63;
  const std::string expired = InitSecurity("expired", "--days 0 --services mapper");
  ASSERT_FALSE(expired.empty());
  try {
    Participant p(Secure(kDomain, expired, "mapper"), "mapunc-mapper");
    ADD_FAILURE() << "a participant was created with an expired certificate";
  } catch (const DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("has expired"), std::string::npos) << e.what();
  }
  // Renewing in place (same CAs) makes the identity usable again.
  const std::string log = expired + ".renew.log";
  ASSERT_EQ(std::system((kMapunc + " security init --out " + expired +
                         " --days 1 --services mapper > " + log + " 2>&1")
                            .c_str()),
            0)
      << ReadFile(log);
  EXPECT_NO_THROW(Participant(Secure(kDomain, expired, "mapper"), "mapunc-mapper"));
}

TEST(SecurityLoopback, HalfConfiguredSecurityIsRefusedWithTheFix) {
  constexpr int kDomain = 65;
  const std::string dir = InitSecurity("half", "--services observer");
  ASSERT_FALSE(dir.empty());
  try {  // a secure profile without a security directory
    Participant p(Secure(kDomain, "", "observer"), "observer");
    ADD_FAILURE() << "secure profile without a security directory accepted";
  } catch (const DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("--security DIR"), std::string::npos) << e.what();
  }
  try {  // an identity the directory does not hold
    Participant p(Secure(kDomain, dir, "mapper"), "mapunc-mapper");
    ADD_FAILURE() << "missing identity accepted";
  } catch (const DdsError& e) {
    EXPECT_NE(std::string(e.what()).find(fs::canonical(dir).string() + "/mapper/cert.pem"),
              std::string::npos)
        << e.what();
  }
  // A security directory with the plain profile (a separate process: it loads
  // configs/dds/localhost.xml).
  const std::string log = dir + ".plain.log";
  const int rc = std::system(
      (kMapunc + " topic list --wait-s 0 --domain-id 65 --security " + dir + " > " + log + " 2>&1")
          .c_str());
  EXPECT_NE(rc, 0);
  EXPECT_NE(ReadFile(log).find("localhost-secure.xml"), std::string::npos) << ReadFile(log);
}

}  // namespace
}  // namespace mapunc::dds
