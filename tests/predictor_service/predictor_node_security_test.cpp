// The secured predictor (configs/dds/localhost-secure.xml, identity
// "predictor") against forged maps: from an outsider without a certificate,
// and from a genuine identity whose map grant is signed by a rogue
// permissions CA. Neither is used (no prediction has map_used or names a
// forged stamp); the same forger with the mapper identity is, so the attack
// would work if security did not stop it.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "dds/adapters.hpp"
#include "dds/topic_registry.hpp"
#include "predictor_service/predictor_node.hpp"
#include "tests/dds/security_fixtures.hpp"
#include "tests/dds/subprocess.hpp"
#include "tests/predictor_service/service_fixtures.hpp"

namespace mapunc::predictor_service {
namespace {

using namespace std::chrono_literals;
using namespace testing;
using dds::testing::Subprocess;

constexpr int kDomain = 64;

struct RunningNode {
  PredictorNode node;
  std::thread thread;
  explicit RunningNode(const PredictorServiceConfig& c) : node(c), thread([this] { node.Run(); }) {}
  ~RunningNode() {
    node.Stop();
    thread.join();
  }
};

// The bridge's side: ego states and tracks on the wall-clock tick, predictions back.
struct SecuredWorld {
  dds::Participant p;
  std::unique_ptr<dds::Writer<msg::TrackedObjects>> tracks;
  std::unique_ptr<dds::Writer<msg::EgoState>> ego;
  dds::Inbox inbox;
  std::unique_ptr<dds::Reader<msg::PredictedTrajectories>> predictions;
  explicit SecuredWorld(const dds::DdsOptions& o) : p(o, "mapunc-bridge") {
    tracks = p.CreateWriter<msg::TrackedObjects>(dds::kTracksTopic);
    ego = p.CreateWriter<msg::EgoState>(dds::kEgoStateTopic);
    predictions = p.CreateReader<msg::PredictedTrajectories>(dds::kPredictionsTopic, &inbox, 256);
  }
  // Runs `seconds` of 10 Hz ticks, k from the wall clock since `start`.
  std::vector<msg::PredictedTrajectories> Run(int64_t start, double seconds) {
    std::vector<msg::PredictedTrajectories> got;
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
      const int k = static_cast<int>((WallNowNs() - start) / kStep);
      msg::EgoState e;
      EXPECT_TRUE(dds::ToMsg(Ego(k), &e).ok());
      ego->Write(e);
      msg::TrackedObjects t;
      EXPECT_TRUE(dds::ToMsg(Tracks(k), &t).ok());
      tracks->Write(t);
      const auto tick_end = std::chrono::steady_clock::now() + 100ms;
      while (std::chrono::steady_clock::now() < tick_end) {
        inbox.WaitFor(10ms);
        while (auto m = predictions->Take()) got.push_back(*m);
      }
    }
    return got;
  }
};

struct MapUse {
  size_t predictions = 0, map_used = 0, forged_stamp = 0;
};

MapUse Count(const std::vector<msg::PredictedTrajectories>& got) {
  MapUse u;
  for (const auto& m : got) {
    ++u.predictions;
    u.map_used += m.map_used();
    // Genuine stamps are kT0 + k * kStep (even); the forger adds 1 ns.
    if (!m.header().input_stamps_ns().empty() && m.header().input_stamps_ns()[0] % 2 != 0)
      ++u.forged_stamp;
  }
  return u;
}

TEST(PredictorNodeSecurity, ForgedMapsAreNotUsed) {
  const std::string dir = dds::testing::InitSecurity("predictor");
  ASSERT_FALSE(dir.empty());
  PredictorServiceConfig c = Config(kDomain);
  c.dds.profiles_file = dds::testing::kSecureProfiles;
  c.dds.security_dir = dir;
  ASSERT_EQ(c.dds.security_identity, "predictor");  // the service's loader names it
  SecuredWorld w(dds::testing::Secure(kDomain, dir, "bridge"));
  RunningNode run(c);
  ASSERT_TRUE(w.tracks->WaitForMatch(1, 20s));
  ASSERT_TRUE(w.predictions->WaitForMatch(1, 20s));

  const int64_t start = WallNowNs();
  const std::vector<std::string> forge = {
      "--kind",       "map", "--start-wall-ns", std::to_string(start),
      "--duration-s", "6",   "--domain-id",     std::to_string(kDomain)};
  {  // An outsider on the plain profile.
    Subprocess forger(dds::testing::kForger, forge);
    ASSERT_TRUE(forger.WaitForLine("forger: writing", 20s));
    const MapUse u = Count(w.Run(start, 4.0));
    EXPECT_GE(u.predictions, 20u);
    EXPECT_EQ(u.map_used, 0u);
    EXPECT_EQ(u.forged_stamp, 0u);
  }
  {  // The genuine bridge certificate with a map grant from a rogue permissions CA.
    const std::string rogue = dds::testing::ForgePermissions(dir, "bridge");
    Subprocess forger(dds::testing::kForger,
                      dds::testing::With(forge, dds::testing::SecureFlags(rogue, "bridge")));
    ASSERT_TRUE(forger.WaitForLine("forger: writing", 20s));
    const MapUse u = Count(w.Run(start, 4.0));
    EXPECT_GE(u.predictions, 20u);
    EXPECT_EQ(u.map_used, 0u);
    EXPECT_EQ(u.forged_stamp, 0u);
  }
  {  // Control: with the mapper's identity the same maps are used.
    Subprocess forger(dds::testing::kForger,
                      dds::testing::With(dds::testing::With(forge, dds::testing::kWaitForReader),
                                         dds::testing::SecureFlags(dir, "mapper")));
    ASSERT_TRUE(forger.WaitForLine("forger: writing", 40s));
    const MapUse u = Count(w.Run(start, 4.0));
    EXPECT_GT(u.map_used, 0u);
    EXPECT_GT(u.forged_stamp, 0u);
  }
}

}  // namespace
}  // namespace mapunc::predictor_service
