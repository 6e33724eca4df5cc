// `mapunc topic` against live writers in other processes (pub-test), on
// private domains. Rates are checked only loosely: timing figures belong to
// measurements, not to tests.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <vector>

#include "dds/adapters.hpp"
#include "dds/participant.hpp"
#include "dds/rejection_reason.hpp"
#include "dds/topic_registry.hpp"
#include "tests/dds/subprocess.hpp"

namespace mapunc::dds {
namespace {

using std::chrono::milliseconds;
using std::chrono::seconds;
using testing::Subprocess;

const std::string kMapunc = std::string(MAPUNC_BIN_DIR) + "/mapunc";

std::vector<std::string> Cmd(std::vector<std::string> args, int domain) {
  args.insert(args.begin(), "topic");
  args.insert(args.end(), {"--domain-id", std::to_string(domain), "--dds-profiles",
                           std::string(MAPUNC_SOURCE_DIR) + "/configs/dds/localhost.xml"});
  return args;
}

TEST(TopicToolTest, HzMeasuresAPubTestWriter) {
  constexpr int kDomain = 15;
  Subprocess pub(
      kMapunc,
      Cmd({"pub-test", "mapunc/ego_state", "--rate", "10", "--duration-s", "120"}, kDomain));
  ASSERT_TRUE(pub.started());
  Subprocess hz(kMapunc, Cmd({"hz", "mapunc/ego_state", "--duration-s", "6"}, kDomain));
  ASSERT_TRUE(hz.started());
  ASSERT_TRUE(hz.WaitForLine("final: average rate:", seconds(90))) << "hz printed no final rate";
  const std::string line = hz.matched_line();
  const double rate = std::atof(line.substr(line.find(':', 7) + 1).c_str());
  EXPECT_GT(rate, 5.0) << line;
  EXPECT_LT(rate, 15.0) << line;
  EXPECT_EQ(hz.Wait(seconds(30)), 0);
  pub.Stop();
}

TEST(TopicToolTest, ListShowsWhoPublishes) {
  constexpr int kDomain = 16;
  Subprocess pub(kMapunc,
                 Cmd({"pub-test", "mapunc/tracks", "--rate", "5", "--duration-s", "120"}, kDomain));
  ASSERT_TRUE(pub.started());
  ASSERT_TRUE(pub.WaitForLine("published", seconds(60)));
  Subprocess list(kMapunc, Cmd({"list", "--wait-s", "3"}, kDomain));
  ASSERT_TRUE(list.WaitForLine("mapunc/tracks", seconds(60)));
  EXPECT_NE(list.matched_line().find("mapunc_topic_pub_test"), std::string::npos)
      << list.matched_line();
  ASSERT_TRUE(list.WaitForLine("mapunc/map", seconds(30)));
  EXPECT_NE(list.matched_line().find(" -"), std::string::npos)
      << "nobody publishes the map here: " << list.matched_line();
  EXPECT_EQ(list.Wait(seconds(30)), 0);
  pub.Stop();
}

TEST(TopicToolTest, EchoSummarisesACameraFrameFromAnotherProcess) {
  constexpr int kDomain = 18;
  Subprocess pub(kMapunc, Cmd({"pub-test", "mapunc/camera/CAM_BACK/image", "--rate", "12",
                               "--duration-s", "120"},
                              kDomain));
  ASSERT_TRUE(pub.started());
  Subprocess echo(
      kMapunc,
      Cmd({"echo", "mapunc/camera/CAM_BACK/image", "--count", "1", "--timeout-s", "60"}, kDomain));
  // The full 4.32 MB bgr8 frame crossed processes; echo shows only its size.
  ASSERT_TRUE(echo.WaitForLine("data: {size_bytes: 4320000", seconds(90)));
  ASSERT_TRUE(echo.WaitForLine("---", seconds(30)));
  EXPECT_EQ(echo.Wait(seconds(30)), 0);
  std::string text;
  for (const auto& l : echo.lines()) text += l + "\n";
  EXPECT_LT(text.size(), 4000u) << "the byte payload must be summarised, not printed";
  // What echo prints is a YAML stream a program can read.
  const std::vector<YAML::Node> docs = YAML::LoadAll(text);
  ASSERT_GE(docs.size(), 1u) << text;
  EXPECT_EQ(docs[0]["camera_id"].as<std::string>(), "CAM_BACK") << text;
  EXPECT_EQ(docs[0]["data"]["size_bytes"].as<size_t>(), 4320000u) << text;
  EXPECT_EQ(docs[0]["header"]["frame_id"].as<std::string>(), "camera:CAM_BACK") << text;
  pub.Stop();
}

TEST(TopicToolTest, EchoOnceAFieldOfATopicWrittenWithASlashAndInfoNamesThePublisher) {
  constexpr int kDomain = 21;
  Subprocess pub(
      kMapunc,
      Cmd({"pub-test", "mapunc/ego_state", "--rate", "10", "--duration-s", "120"}, kDomain));
  ASSERT_TRUE(pub.started());
  Subprocess echo(kMapunc, Cmd({"echo", "/mapunc/ego_state", "--once", "--field", "header.frame_id",
                                "--timeout-s", "60"},
                               kDomain));
  ASSERT_TRUE(echo.WaitForLine("---", seconds(90)));
  EXPECT_EQ(echo.Wait(seconds(30)), 0);
  std::vector<std::string> body;
  for (const auto& l : echo.lines())
    if (!l.empty() && l[0] != '#' && l != "---") body.push_back(l);
  EXPECT_EQ(body, std::vector<std::string>{"global"});
  Subprocess info(kMapunc, Cmd({"info", "/mapunc/ego_state", "--wait-s", "3"}, kDomain));
  ASSERT_TRUE(info.WaitForLine("publishers:", seconds(60)));
  EXPECT_EQ(info.matched_line(), "publishers: 1");
  EXPECT_EQ(info.Wait(seconds(30)), 0);
  std::string text;
  for (const auto& l : info.lines()) text += l + "\n";
  EXPECT_NE(text.find("type: mapunc::msg::EgoState"), std::string::npos) << text;
  pub.Stop();
}

// `pub-bad` sends each bad sample after a good one; a subscriber's adapter
// refuses the bad ones for the reason the case names.
TEST(TopicToolTest, PubBadSendsTheCaseAfterAGoodSample) {
  constexpr int kDomain = 133;
  DdsOptions o = LocalDdsOptions();
  o.domain_id = kDomain;
  o.profiles_file = std::string(MAPUNC_SOURCE_DIR) + "/configs/dds/localhost.xml";
  Participant p(o, "pub_bad_test");
  Inbox inbox;
  auto reader = p.CreateReader<msg::TrackedObjects>(kTracksTopic, &inbox, 64);
  Subprocess pub(kMapunc, Cmd({"pub-bad", "--topic", "mapunc/tracks", "--case", "huge", "--count",
                               "3", "--rate", "2"},
                              kDomain));
  ASSERT_TRUE(pub.started());
  int good = 0, bad = 0;
  std::string reason;
  for (auto end = std::chrono::steady_clock::now() + seconds(60);
       good + bad < 6 && std::chrono::steady_clock::now() < end;) {
    inbox.WaitFor(milliseconds(100));
    while (auto m = reader->Take()) {
      TrackedObjects t;
      const Status st = FromMsg(*m, &t);
      if (st.ok()) {
        ++good;
      } else {
        ++bad;
        reason = RejectionReason(st.error());
      }
    }
  }
  EXPECT_EQ(pub.Wait(seconds(30)), 0);
  // Tracks are reliable with depth 1 (their contract) and each pair is written back to back:
  // on a loaded machine one sample of the six can be replaced before a slow reader has it.
  EXPECT_LE(good, 3);
  EXPECT_LE(bad, 3);
  EXPECT_GE(good + bad, 5) << good << " good, " << bad << " bad";
  EXPECT_GE(bad, 2);
  EXPECT_EQ(reason, "implausible");
}

TEST(TopicToolTest, PubBadHelpListsTheCasesAndACaseOfAnotherTopicIsRefused) {
  Subprocess help(kMapunc, {"topic", "--help"});
  ASSERT_TRUE(help.WaitForLine("pub-bad cases:", seconds(30)));
  ASSERT_TRUE(help.WaitForLine("corrupt_middle", seconds(30)));
  EXPECT_NE(help.matched_line().find("[corrupt_jpeg]"), std::string::npos) << help.matched_line();
  EXPECT_EQ(help.Wait(seconds(30)), 0);
  Subprocess bad(kMapunc, Cmd({"pub-bad", "--topic", "mapunc/map", "--case", "bomb"}, 133));
  EXPECT_NE(bad.Wait(seconds(30)), 0) << "a case of another topic is refused";
}

}  // namespace
}  // namespace mapunc::dds
