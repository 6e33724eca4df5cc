// `mapunc view` to a Foxglove WebSocket client made of Foxglove's own
// @foxglove/ws-protocol (node, tests/recording/node/ws_client.js): the
// server listens on 127.0.0.1, advertises every topic with its omgidl schema
// and mapunc/scene as foxglove.SceneUpdate JSON; the client subscribes to all,
// and what `mapunc bag play` of the run recording publishes arrives and
// decodes (maps, predictions with six modes, tracks) and the scene draws map
// lines, ellipses and modes. Domain id 183; the recording is the one the
// bag.mapunc_run_recording fixture made.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <thread>

#include "recording/bag.hpp"
#include "run/child_process.hpp"
#include "tests/support/node_script.hpp"

namespace mapunc {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kBin = MAPUNC_BIN_DIR;
const std::string kRun = std::string(MAPUNC_BAG_RUN_DIR) + "/run";
constexpr int kDomain = 183;

std::string Slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

TEST(ViewCommandTest, FoxgloveClientSubscribesReceivesAndDecodesEveryLiveTopic) {
  ASSERT_TRUE(fs::exists(kRun + "/recording.mcap"))
      << "made by the fixture bag.mapunc_run_recording";
  const std::string dir = ::testing::TempDir() + "/mapunc_view_test_" + std::to_string(::getpid());
  fs::create_directories(dir);
  run::ChildProcess view(
      "view", {kBin + "/mapunc", "view", "--port", "0", "--domain-id", std::to_string(kDomain)},
      dir + "/view.log");
  // The server prints where it listens once the socket is bound.
  std::smatch m;
  const std::regex listening(R"(on ws://([0-9.]+):([0-9]+) \(foxglove\.websocket\.v1\))");
  std::string log;
  for (int i = 0; i < 300 && !std::regex_search(log, m, listening); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    log = Slurp(dir + "/view.log");
  }
  ASSERT_TRUE(std::regex_search(log, m, listening)) << log;
  EXPECT_EQ(m[1].str(), "127.0.0.1") << "the viewer listens on this machine only by default";
  const std::string url = "ws://127.0.0.1:" + m[2].str();

  // The client runs while the recording is played onto the viewer's domain,
  // until it has half of what the recording holds of each topic (a loaded
  // machine's run has fewer maps; reliable depth-1 topics may skip some).
  BagReader bag(kRun + "/recording.db3");
  auto half = [&](const char* topic) { return std::max<int64_t>(1, bag.Count(topic) / 2); };
  const std::string need =
      "mapunc/map:" + std::to_string(half("mapunc/map")) +
      ",mapunc/predictions:" + std::to_string(half("mapunc/predictions")) +
      ",mapunc/tracks:" + std::to_string(half("mapunc/tracks")) +
      ",mapunc/ego_state:" + std::to_string(half("mapunc/ego_state")) +
      ",mapunc/scene:" + std::to_string(half("mapunc/map") + half("mapunc/predictions"));
  testing::NodeResult client;
  std::thread client_thread([&] {
    client = testing::RunNode(testing::NodeScript("ws_client.js"),
                              {url, "--need", need, "--timeout-s", "120", "--modes", "6"});
  });
  std::this_thread::sleep_for(std::chrono::seconds(2));  // connected and subscribed
  run::ChildProcess play("play",
                         {kBin + "/mapunc", "bag", "play", kRun + "/recording.mcap", "--domain-id",
                          std::to_string(kDomain), "--wait-for-subscribers-s", "30"},
                         dir + "/play.log");
  client_thread.join();
  play.WaitFor(std::chrono::seconds(60));
  view.Stop();
  ASSERT_EQ(client.exit_code, 0) << client.err.substr(0, 4000)
                                 << "\nview: " << Slurp(dir + "/view.log");

  const json d = json::parse(client.out);
  EXPECT_EQ(d["serverInfo"]["name"], "mapunc");
  std::map<std::string, json> by_topic;
  for (const auto& c : d["channels"]) by_topic[c["topic"]] = c;
  for (const char* topic : {"mapunc/map", "mapunc/predictions", "mapunc/tracks", "mapunc/ego_state",
                            "mapunc/health", "mapunc/camera_rig"}) {
    ASSERT_TRUE(by_topic.count(topic)) << topic << " not advertised";
    EXPECT_EQ(by_topic[topic]["encoding"], "cdr");
    EXPECT_EQ(by_topic[topic]["schemaEncoding"], "omgidl");
  }
  EXPECT_EQ(by_topic["mapunc/map"]["schemaName"], "mapunc::msg::ProbVectorMap");
  ASSERT_TRUE(by_topic.count("mapunc/scene"));
  EXPECT_EQ(by_topic["mapunc/scene"]["encoding"], "json");
  EXPECT_EQ(by_topic["mapunc/scene"]["schemaName"], "foxglove.SceneUpdate");
  const json& scene = by_topic["mapunc/scene"]["totals"];
  EXPECT_GT(scene.value("map_lines", 0), 0);
  EXPECT_GT(scene.value("map_ellipses", 0), 0);
  EXPECT_GT(scene.value("predictions_lines", 0), 0);
  EXPECT_GT(scene.value("predictions_ellipses", 0), 0);
  EXPECT_GT(by_topic["mapunc/map"]["totals"].value("vertices", 0), 0);
  EXPECT_EQ(by_topic["mapunc/predictions"]["totals"].value("modes", 0),
            6 * by_topic["mapunc/predictions"]["totals"].value("agents", -1));
  fs::remove_all(dir);
}

TEST(ViewCommandTest, RefusesAnAddressItCannotListenOn) {
  const std::string log = ::testing::TempDir() + "/view_bad_" + std::to_string(::getpid()) + ".log";
  run::ChildProcess view("view",
                         {kBin + "/mapunc", "view", "--address", "203.0.113.7", "--port", "0",
                          "--domain-id", std::to_string(kDomain)},
                         log);
  const auto status = view.WaitFor(std::chrono::seconds(30));
  ASSERT_TRUE(status.has_value());
  EXPECT_FALSE(status->Success());
  EXPECT_NE(Slurp(log).find("203.0.113.7"), std::string::npos) << Slurp(log);
  std::remove(log.c_str());
}

}  // namespace
}  // namespace mapunc
