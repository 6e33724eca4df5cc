// The participant wrapper in one process: profile loading errors, registry
// checks, header filling, inbox hand-over, queue bound, domain overrides.
#include "dds/participant.hpp"

#include <dirent.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "dds/dds_options.hpp"

namespace mapunc::dds {
namespace {

DdsOptions Domain(int id) {
  DdsOptions o = LocalDdsOptions();
  o.domain_id = id;
  o.profiles_file = std::string(MAPUNC_SOURCE_DIR) + "/configs/dds/localhost.xml";
  return o;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(ParticipantTest, SetupErrorsNameWhatIsWrong) {
  DdsOptions missing = Domain(10);
  missing.profiles_file = "/nonexistent/profiles.xml";
  std::string e = ErrorOf([&] { Participant p(missing, "t"); });
  EXPECT_NE(e.find("/nonexistent/profiles.xml"), std::string::npos) << e;

  DdsOptions unknown = Domain(10);
  unknown.participant_profile = "no_such_profile";
  e = ErrorOf([&] { Participant p(unknown, "t"); });
  EXPECT_NE(e.find("no_such_profile"), std::string::npos) << e;

  Participant p(Domain(10), "setup_errors");
  e = ErrorOf([&] { p.CreateWriter<msg::ProbVectorMap>("mapunc/unregistered"); });
  EXPECT_NE(e.find("mapunc/unregistered"), std::string::npos) << e;
  e = ErrorOf([&] { p.CreateReader<msg::EgoState>(kMapTopic, nullptr); });
  EXPECT_NE(e.find("mapunc::msg::ProbVectorMap"), std::string::npos) << e;
  EXPECT_NE(e.find("mapunc::msg::EgoState"), std::string::npos) << e;
}

TEST(ParticipantTest, WriterFillsHeaderAndReaderHandsSamplesToTheInbox) {
  Participant p(Domain(10), "in_process");
  Inbox inbox;
  auto reader = p.CreateReader<msg::EgoState>(kEgoStateTopic, &inbox);
  auto writer = p.CreateWriter<msg::EgoState>(kEgoStateTopic);
  ASSERT_TRUE(writer->WaitForMatch(1, std::chrono::seconds(30)));
  ASSERT_TRUE(reader->WaitForMatch(1, std::chrono::seconds(30)));
  EXPECT_EQ(writer->Matched(), 1u);

  std::vector<msg::EgoState> got;
  for (int i = 0; i < 3; ++i) {
    msg::EgoState e;
    e.header().stamp_ns(100 + i);
    e.header().frame_id("global");
    e.yaw_rate_rps(0.5 * i);
    ASSERT_TRUE(writer->Write(e));
    EXPECT_EQ(e.header().seq(), static_cast<uint32_t>(i + 1)) << "Write fills seq in place";
    // Wait for each before writing the next: the ego_state reader keeps depth 1.
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    size_t before = got.size();
    while (got.size() == before && std::chrono::steady_clock::now() < end) {
      inbox.WaitFor(std::chrono::milliseconds(100));
      while (auto r = reader->TakeReceived()) {
        EXPECT_GT(r->receive_mono_ns, 0);
        EXPECT_GT(r->source_timestamp_ns, 0);
        got.push_back(std::move(r->sample));
      }
    }
  }
  ASSERT_EQ(got.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(got[i].header().stamp_ns(), 100 + i);
    EXPECT_EQ(got[i].header().seq(), static_cast<uint32_t>(i + 1));
    EXPECT_GT(got[i].header().publish_time_ns(), 0);
    EXPECT_EQ(std::string(got[i].header().producer().c_str()), "in_process");
    EXPECT_DOUBLE_EQ(got[i].yaw_rate_rps(), 0.5 * i);
  }
  EXPECT_EQ(writer->Stats().published, 3u);
  EXPECT_EQ(reader->Stats().received, 3u);
  EXPECT_FALSE(reader->Take().has_value());
}

TEST(ParticipantTest, FullQueueDropsTheOldestAndCountsIt) {
  Participant p(Domain(14), "queue_bound");
  // Health readers keep 10 in DDS; our queue holds 2, and nobody takes.
  auto reader = p.CreateReader<msg::ServiceHealth>(kHealthTopic, nullptr, 2);
  auto writer = p.CreateWriter<msg::ServiceHealth>(kHealthTopic);
  ASSERT_TRUE(reader->WaitForMatch(1, std::chrono::seconds(30)));
  for (int i = 0; i < 5; ++i) {
    msg::ServiceHealth h;
    h.service("svc" + std::to_string(i));
    ASSERT_TRUE(writer->Write(h));
  }
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (reader->Stats().received < 5 && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_EQ(reader->Stats().received, 5u);
  EXPECT_EQ(reader->Queued(), 2u);
  EXPECT_EQ(reader->Stats().dropped_queue_full, 3u);
  EXPECT_EQ(std::string(reader->Take()->service().c_str()), "svc3") << "newest two are kept";
  EXPECT_EQ(std::string(reader->Take()->service().c_str()), "svc4");
}

TEST(ParticipantTest, OneProfilesFileReachedByTwoPathsLoadsOnce) {
  DdsOptions a = Domain(14);
  DdsOptions b = Domain(14);
  b.profiles_file = std::string(MAPUNC_SOURCE_DIR) + "/configs/../configs/dds/localhost.xml";
  Participant pa(a, "path_a");
  Participant pb(b, "path_b");  // a second load logs duplicate-profile errors
  EXPECT_EQ(pa.profiles_file(), pb.profiles_file()) << "one canonical path, loaded once";
}

TEST(ParticipantTest, SampleBeyondItsBoundsIsRefusedNotSent) {
  Participant p(Domain(14), "over_bound");
  auto writer = p.CreateWriter<msg::CameraImage>(CameraImageTopic("CAM_FRONT"));
  msg::CameraImage image;
  image.header().frame_id("camera:CAM_FRONT");
  image.data().resize(4320000 + 4096);  // over sequence<octet, 4320000>
  EXPECT_FALSE(writer->Write(image));
  EXPECT_EQ(writer->Stats().write_failures, 1u);
  EXPECT_EQ(writer->Stats().published, 0u);
  image.data().resize(4320000);
  EXPECT_TRUE(writer->Write(image));
  EXPECT_EQ(writer->Stats().published, 1u);
}

TEST(ParticipantTest, EndpointsMayOutliveTheParticipantObject) {
  std::unique_ptr<Writer<msg::TrackedObjects>> writer;
  {
    Participant p(Domain(14), "outlive");
    writer = p.CreateWriter<msg::TrackedObjects>(kTracksTopic);
  }
  msg::TrackedObjects t;
  t.header().frame_id("global");
  EXPECT_TRUE(writer->Write(t));
  writer.reset();
}

// Inodes of the sockets this process holds (from /proc/self/fd).
std::set<std::string> OwnSocketInodes() {
  std::set<std::string> inodes;
  DIR* d = ::opendir("/proc/self/fd");
  if (d == nullptr) return inodes;
  while (dirent* e = ::readdir(d)) {
    char target[256];
    const std::string link = std::string("/proc/self/fd/") + e->d_name;
    const ssize_t n = ::readlink(link.c_str(), target, sizeof(target) - 1);
    if (n <= 0) continue;
    const std::string t(target, static_cast<size_t>(n));
    if (t.rfind("socket:[", 0) == 0) inodes.insert(t.substr(8, t.size() - 9));
  }
  ::closedir(d);
  return inodes;
}

// Local addresses (hex, as /proc shows them) of this process's sockets in a /proc/net table.
std::vector<std::string> OwnLocalAddresses(const char* table) {
  const std::set<std::string> own = OwnSocketInodes();
  std::vector<std::string> out;
  std::ifstream in(table);
  std::string line;
  std::getline(in, line);  // column titles
  while (std::getline(in, line)) {
    std::istringstream f(line);
    std::string sl, local, remote, st, queues, timer, retr, uid, timeout, inode;
    f >> sl >> local >> remote >> st >> queues >> timer >> retr >> uid >> timeout >> inode;
    if (own.count(inode)) out.push_back(local);
  }
  return out;
}

TEST(ParticipantTest, LocalhostProfileBindsLoopbackOnly) {
  Participant p(Domain(14), "sockets");
  auto writer = p.CreateWriter<msg::PredictedTrajectories>(kPredictionsTopic);
  auto reader = p.CreateReader<msg::PredictedTrajectories>(kPredictionsTopic, nullptr);
  ASSERT_TRUE(reader->WaitForMatch(1, std::chrono::seconds(30)));
  const auto v4 = OwnLocalAddresses("/proc/net/udp");
  ASSERT_FALSE(v4.empty()) << "no UDP socket found for this process";
  for (const auto& a : v4)
    EXPECT_EQ(a.substr(0, 8), "0100007F") << "UDP socket bound to " << a << ", not 127.0.0.1";
  EXPECT_TRUE(OwnLocalAddresses("/proc/net/udp6").empty()) << "an IPv6 UDP socket is open";
  EXPECT_TRUE(OwnLocalAddresses("/proc/net/tcp").empty()) << "a TCP socket is open";
}

// Data-sharing files of this process in /dev/shm (named by the GUID prefix,
// whose bytes 4-5 are the low 16 bits of the pid).
int OwnDataSharingFiles() {
  char own[16];
  const unsigned pid16 = static_cast<unsigned>(::getpid()) & 0xFFFF;
  std::snprintf(own, sizeof(own), ".%02x.%02x.", pid16 & 0xFF, pid16 >> 8);
  int n = 0;
  if (DIR* d = ::opendir("/dev/shm")) {
    while (dirent* e = ::readdir(d)) {
      const std::string name = e->d_name;
      n += name.rfind("fast_datasharing_", 0) == 0 && name.find(own) == 28;
    }
    ::closedir(d);
  }
  return n;
}

// The soak's observer must survive peers killed mid-write: a participant whose
// profile has no shared-memory transport keeps off data-sharing too, so it
// holds no segment (and no interprocess lock) a dead peer could leave locked.
TEST(ParticipantTest, AProfileWithoutSharedMemoryHoldsNoSharedMemoryAndStillTalks) {
  const int before = OwnDataSharingFiles();
  {
    // The control: on the default profile a reader of the bounded map topic
    // makes its data-sharing segment.
    Participant p(Domain(98), "on_shm");
    auto reader = p.CreateReader<msg::ProbVectorMap>(kMapTopic, nullptr);
    EXPECT_GT(OwnDataSharingFiles(), before) << "the control found no data-sharing file";
  }
  const int baseline = OwnDataSharingFiles();
  DdsOptions udp = Domain(98);
  udp.participant_profile = "mapunc_localhost_udp";
  Participant observer(udp, "off_shm");
  Inbox inbox;
  auto reader = observer.CreateReader<msg::ProbVectorMap>(kMapTopic, &inbox);
  auto camera_reader =
      observer.CreateReader<msg::CameraImage>(CameraImageTopic("CAM_FRONT"), nullptr);
  auto health_writer = observer.CreateWriter<msg::ServiceHealth>(kHealthTopic);
  EXPECT_EQ(OwnDataSharingFiles(), baseline) << "an endpoint off shared memory uses data-sharing";

  // It still hears a service on the default profile (by UDP on loopback).
  Participant service(Domain(98), "service");
  auto writer = service.CreateWriter<msg::ProbVectorMap>(kMapTopic);
  ASSERT_TRUE(reader->WaitForMatch(1, std::chrono::seconds(30)));
  ASSERT_TRUE(writer->WaitForMatch(1, std::chrono::seconds(30)));
  msg::ProbVectorMap map;
  map.header().stamp_ns(42);
  ASSERT_TRUE(writer->Write(map));
  std::optional<Received<msg::ProbVectorMap>> got;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!got && std::chrono::steady_clock::now() < end) {
    inbox.WaitFor(std::chrono::milliseconds(100));
    got = reader->TakeReceived();
  }
  ASSERT_TRUE(got.has_value()) << "the map did not reach the participant off shared memory";
  EXPECT_EQ(got->sample.header().stamp_ns(), 42);
}

TEST(DdsOptionsTest, DomainOverrideFromFlagThenEnvironment) {
  DdsOptions o = LocalDdsOptions();
  o.domain_id = 3;
  ::unsetenv(kDomainIdEnv);
  ApplyDomainOverride(o, -1);
  EXPECT_EQ(o.domain_id, 3);
  ::setenv(kDomainIdEnv, "42", 1);
  ApplyDomainOverride(o, -1);
  EXPECT_EQ(o.domain_id, 42);
  ApplyDomainOverride(o, 7);
  EXPECT_EQ(o.domain_id, 7) << "the flag wins over the environment";
  ::setenv(kDomainIdEnv, "400", 1);
  EXPECT_THROW(ApplyDomainOverride(o, -1), std::invalid_argument);
  ::setenv(kDomainIdEnv, "12abc", 1);
  EXPECT_THROW(ApplyDomainOverride(o, -1), std::invalid_argument);
  ::unsetenv(kDomainIdEnv);
}

TEST(DdsOptionsTest, ParsesTheDdsSectionAndNamesBadKeys) {
  auto cfg = ConfigReader::FromString(
      "dds:\n  domain_id: 5\n  profiles_file: configs/dds/localhost.xml\n"
      "  participant_profile: mapunc_localhost\n  security_dir: \"\"\n  naming: ros2\n",
      "svc.yaml");
  const DdsOptions o = ParseDdsOptions(cfg.Child("dds"));
  cfg.Finish();
  EXPECT_EQ(o.domain_id, 5);
  EXPECT_EQ(o.profiles_file, "configs/dds/localhost.xml");
  EXPECT_EQ(o.participant_profile, "mapunc_localhost");
  EXPECT_EQ(o.security_dir, "");
  EXPECT_EQ(o.naming, TopicNaming::kRos2);

  auto bad = ConfigReader::FromString(
      "dds:\n  domain_id: 300\n  profiles_file: x.xml\n  participant_profile: p\n"
      "  security_dir: \"\"\n  naming: native\n",
      "svc.yaml");
  std::string e = ErrorOf([&] { ParseDdsOptions(bad.Child("dds")); });
  EXPECT_NE(e.find("svc.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("dds.domain_id"), std::string::npos) << e;

  auto missing =
      ConfigReader::FromString("dds:\n  domain_id: 1\n  profiles_file: x.xml\n", "svc.yaml");
  e = ErrorOf([&] { ParseDdsOptions(missing.Child("dds")); });
  EXPECT_NE(e.find("dds.participant_profile"), std::string::npos) << e;

  // security_dir is required like every key ("" = DDS Security off).
  auto no_security = ConfigReader::FromString(
      "dds:\n  domain_id: 1\n  profiles_file: x.xml\n  participant_profile: p\n", "svc.yaml");
  e = ErrorOf([&] { ParseDdsOptions(no_security.Child("dds")); });
  EXPECT_NE(e.find("dds.security_dir"), std::string::npos) << e;

  // naming is required too, and only native or ros2.
  auto no_naming = ConfigReader::FromString(
      "dds:\n  domain_id: 1\n  profiles_file: x.xml\n  participant_profile: p\n"
      "  security_dir: \"\"\n",
      "svc.yaml");
  e = ErrorOf([&] { ParseDdsOptions(no_naming.Child("dds")); });
  EXPECT_NE(e.find("dds.naming"), std::string::npos) << e;
  auto bad_naming = ConfigReader::FromString(
      "dds:\n  domain_id: 1\n  profiles_file: x.xml\n  participant_profile: p\n"
      "  security_dir: \"\"\n  naming: ros\n",
      "svc.yaml");
  e = ErrorOf([&] { ParseDdsOptions(bad_naming.Child("dds")); });
  EXPECT_NE(e.find("dds.naming"), std::string::npos) << e;
  EXPECT_NE(e.find("'ros'"), std::string::npos) << e;
}

TEST(DdsOptionsTest, DdsNamingFlagOverridesTheConfig) {
  const char* argv[] = {"prog", "--dds-naming", "ros2"};
  const Args args(3, const_cast<char**>(argv), kDdsValueFlags, {});
  DdsOptions o = LocalDdsOptions();
  EXPECT_EQ(o.naming, TopicNaming::kNative) << "native unless asked";
  ApplyDdsArgs(o, args);
  EXPECT_EQ(o.naming, TopicNaming::kRos2);
  const char* bad_argv[] = {"prog", "--dds-naming", "ROS2"};
  const Args bad(3, const_cast<char**>(bad_argv), kDdsValueFlags, {});
  EXPECT_THROW(ApplyDdsArgs(o, bad), std::invalid_argument);
}

TEST(DdsOptionsTest, RelativeProfilesFileIsFoundFromTheExecutable) {
  // Tests run in build/tests/...; build/bin/../../configs is the source tree.
  const std::string resolved = ResolveProfilesFile("configs/dds/localhost.xml");
  EXPECT_NE(resolved.find("configs/dds/localhost.xml"), std::string::npos);
  EXPECT_EQ(::access(resolved.c_str(), R_OK), 0) << resolved;
  EXPECT_EQ(ResolveProfilesFile("/abs/missing.xml"), "/abs/missing.xml");
}

}  // namespace
}  // namespace mapunc::dds
