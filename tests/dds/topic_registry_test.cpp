// The topic registry and the XML profiles agree: every topic is listed once,
// every role has a writer and a reader profile in both shipped profile files,
// and the promised QoS of the key roles is what the files say.
#include "dds/topic_registry.hpp"

#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <map>
#include <set>
#include <string>
#include <vector>

#include "dds/msg_types.hpp"

namespace mapunc::dds {
namespace {

const std::string kLocalhost = std::string(MAPUNC_SOURCE_DIR) + "/configs/dds/localhost.xml";
const std::string kVehicle = std::string(MAPUNC_SOURCE_DIR) + "/deploy/dds/vehicle.xml";

// The <profiles> element of a Fast DDS XML file.
struct ProfilesFile {
  explicit ProfilesFile(const std::string& path) : path(path) {
    ok = doc.LoadFile(path.c_str()) == tinyxml2::XML_SUCCESS;
    if (!ok) return;
    const tinyxml2::XMLElement* dds = doc.FirstChildElement("dds");
    profiles = dds != nullptr ? dds->FirstChildElement("profiles") : nullptr;
    ok = profiles != nullptr;
  }
  // Profile element of the given kind ("data_writer", "data_reader", "participant") and name.
  const tinyxml2::XMLElement* Profile(const char* kind, const std::string& name) const {
    for (auto* e = profiles->FirstChildElement(kind); e; e = e->NextSiblingElement(kind)) {
      const char* n = e->Attribute("profile_name");
      if (n != nullptr && name == n) return e;
    }
    return nullptr;
  }
  std::set<std::string> Names(const char* kind) const {
    std::set<std::string> out;
    for (auto* e = profiles->FirstChildElement(kind); e; e = e->NextSiblingElement(kind))
      if (e->Attribute("profile_name")) out.insert(e->Attribute("profile_name"));
    return out;
  }
  std::string path;
  tinyxml2::XMLDocument doc;
  const tinyxml2::XMLElement* profiles = nullptr;
  bool ok = false;
};

// Text at a path of child elements, "" when absent.
std::string TextAt(const tinyxml2::XMLElement* e, const std::vector<const char*>& path) {
  for (const char* p : path) {
    if (e == nullptr) return "";
    e = e->FirstChildElement(p);
  }
  return e != nullptr && e->GetText() != nullptr ? e->GetText() : "";
}

std::set<std::string> Roles() {
  std::set<std::string> roles;
  for (const auto& t : AllTopics()) roles.insert(t.qos_profile);
  return roles;
}

TEST(TopicRegistryTest, TopicNamesAreUniqueAndLookupsWork) {
  std::set<std::string> names;
  for (const auto& t : AllTopics()) {
    EXPECT_TRUE(names.insert(t.name).second) << t.name << " is registered twice";
    EXPECT_EQ(FindTopic(t.name).type_name, t.type_name);
    EXPECT_GE(t.nominal_rate_hz, 0.0) << t.name;
    EXPECT_FALSE(t.qos_profile.empty()) << t.name;
  }
  EXPECT_EQ(names.size(), 6u + 6u) << "six camera topics and six others";
  EXPECT_THROW(FindTopic("mapunc/nope"), std::out_of_range);
  EXPECT_EQ(CameraImageTopic("CAM_BACK"), "mapunc/camera/CAM_BACK/image");
}

TEST(TopicRegistryTest, RegisteredTypesAreGeneratedTypes) {
  const std::set<std::string> generated = {
      msg::CameraRigPubSubType().getName(),     msg::CameraImagePubSubType().getName(),
      msg::EgoStatePubSubType().getName(),      msg::TrackedObjectsPubSubType().getName(),
      msg::ProbVectorMapPubSubType().getName(), msg::PredictedTrajectoriesPubSubType().getName(),
      msg::ServiceHealthPubSubType().getName()};
  for (const auto& t : AllTopics())
    EXPECT_TRUE(generated.count(t.type_name)) << t.name << " carries unknown type " << t.type_name;
}

TEST(TopicRegistryTest, EveryRoleHasWriterAndReaderProfilesInBothFiles) {
  for (const std::string& path : {kLocalhost, kVehicle}) {
    ProfilesFile f(path);
    ASSERT_TRUE(f.ok) << "cannot parse " << path;
    for (const std::string& role : Roles()) {
      EXPECT_NE(f.Profile("data_writer", role + "_writer"), nullptr)
          << path << ": no data_writer profile " << role << "_writer";
      EXPECT_NE(f.Profile("data_reader", role + "_reader"), nullptr)
          << path << ": no data_reader profile " << role << "_reader";
    }
    // No stale profiles for roles nobody uses.
    for (const std::string& n : f.Names("data_writer"))
      EXPECT_TRUE(Roles().count(n.substr(0, n.rfind("_writer")))) << path << ": unused " << n;
    for (const std::string& n : f.Names("data_reader"))
      EXPECT_TRUE(Roles().count(n.substr(0, n.rfind("_reader")))) << path << ": unused " << n;
  }
  EXPECT_NE(ProfilesFile(kLocalhost).Profile("participant", "mapunc_localhost"), nullptr);
  EXPECT_NE(ProfilesFile(kVehicle).Profile("participant", "mapunc_vehicle"), nullptr);
}

TEST(TopicRegistryTest, LateJoinerRolesAreReliableTransientLocalDepthOne) {
  for (const std::string& path : {kLocalhost, kVehicle}) {
    ProfilesFile f(path);
    ASSERT_TRUE(f.ok) << path;
    for (const std::string role : {"calibration", "map"}) {
      for (const auto& [kind, suffix] :
           {std::pair{"data_writer", "_writer"}, std::pair{"data_reader", "_reader"}}) {
        const auto* p = f.Profile(kind, role + suffix);
        ASSERT_NE(p, nullptr);
        EXPECT_EQ(TextAt(p, {"qos", "reliability", "kind"}), "RELIABLE") << path << " " << role;
        EXPECT_EQ(TextAt(p, {"qos", "durability", "kind"}), "TRANSIENT_LOCAL")
            << path << " " << role << suffix;
        EXPECT_EQ(TextAt(p, {"topic", "historyQos", "kind"}), "KEEP_LAST") << path << " " << role;
        EXPECT_EQ(TextAt(p, {"topic", "historyQos", "depth"}), "1") << path << " " << role;
      }
    }
    // 10 Hz state streams: deadline of about 150 ms.
    for (const std::string role : {"tracks", "predictions", "ego_state"}) {
      const auto* p = f.Profile("data_reader", role + "_reader");
      ASSERT_NE(p, nullptr);
      EXPECT_EQ(TextAt(p, {"qos", "deadline", "period", "nanosec"}), "150000000") << role;
      EXPECT_EQ(TextAt(p, {"topic", "historyQos", "depth"}), "1") << role;
    }
  }
}

TEST(TopicRegistryTest, LocalhostProfileStaysOnLoopback) {
  ProfilesFile f(kLocalhost);
  ASSERT_TRUE(f.ok);
  const auto* participant = f.Profile("participant", "mapunc_localhost");
  ASSERT_NE(participant, nullptr);
  const auto* rtps = participant->FirstChildElement("rtps");
  ASSERT_NE(rtps, nullptr);
  EXPECT_EQ(TextAt(rtps, {"useBuiltinTransports"}), "false");
  // Every UDP transport is whitelisted to 127.0.0.1 and nothing else.
  int udp = 0;
  const auto* descriptors = f.profiles->FirstChildElement("transport_descriptors");
  ASSERT_NE(descriptors, nullptr);
  for (auto* d = descriptors->FirstChildElement("transport_descriptor"); d;
       d = d->NextSiblingElement("transport_descriptor")) {
    const std::string type = TextAt(d, {"type"});
    EXPECT_TRUE(type == "SHM" || type == "UDPv4") << "unexpected transport " << type;
    if (type != "UDPv4") continue;
    ++udp;
    const auto* wl = d->FirstChildElement("interfaceWhiteList");
    ASSERT_NE(wl, nullptr) << "UDP transport without an interface whitelist";
    int addresses = 0;
    for (auto* a = wl->FirstChildElement("address"); a; a = a->NextSiblingElement("address")) {
      EXPECT_STREQ(a->GetText(), "127.0.0.1");
      ++addresses;
    }
    EXPECT_EQ(addresses, 1);
  }
  // mapunc_udp_loopback, and its twin with a 4 MiB receive buffer for the
  // participant off shared memory: a new one must be added here knowingly.
  EXPECT_EQ(udp, 2);
  const auto* builtin = rtps->FirstChildElement("builtin");
  ASSERT_NE(builtin, nullptr);
  EXPECT_EQ(builtin->FirstChildElement("metatrafficMulticastLocatorList"), nullptr);
  EXPECT_EQ(rtps->FirstChildElement("defaultMulticastLocatorList"), nullptr);
  for (const char* list : {"metatrafficUnicastLocatorList", "initialPeersList"}) {
    const auto* l = builtin->FirstChildElement(list);
    ASSERT_NE(l, nullptr) << list;
    int n = 0;
    for (auto* loc = l->FirstChildElement("locator"); loc;
         loc = loc->NextSiblingElement("locator")) {
      EXPECT_EQ(TextAt(loc, {"udpv4", "address"}), "127.0.0.1") << list;
      ++n;
    }
    EXPECT_GE(n, 1) << list;
  }
}

}  // namespace
}  // namespace mapunc::dds
