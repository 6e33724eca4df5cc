// The DDS Security documents and grants, as text: least privilege per
// identity, every name from the topic registry, well-formed XML of the shapes
// the Access-Permissions plugin reads.
#include "dds/security_documents.hpp"

#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <algorithm>
#include <set>

#include "dds/security_grants.hpp"
#include "dds/security_pki.hpp"
#include "dds/security_properties.hpp"
#include "dds/topic_registry.hpp"

namespace mapunc::dds {
namespace {

std::set<std::string> Set(const std::vector<std::string>& v) { return {v.begin(), v.end()}; }

std::set<std::string> Cameras() {
  std::set<std::string> s;
  for (const auto& t : AllTopics())
    if (t.type_name == "mapunc::msg::CameraImage") s.insert(t.name);
  return s;
}

std::set<std::string> Union(std::set<std::string> a, const std::set<std::string>& b) {
  a.insert(b.begin(), b.end());
  return a;
}

TEST(SecurityGrantsTest, EachServiceMayPublishOnlyItsOutputsAndHealth) {
  EXPECT_EQ(Cameras().size(), 6u);
  const SecurityGrant bridge = GrantFor("bridge");
  EXPECT_EQ(Set(bridge.publish),
            Union(Cameras(), {kCameraRigTopic, kEgoStateTopic, kTracksTopic, kHealthTopic}));
  EXPECT_EQ(Set(bridge.subscribe), (std::set<std::string>{kMapTopic, kPredictionsTopic}));

  const SecurityGrant mapper = GrantFor("mapper");
  EXPECT_EQ(Set(mapper.publish), (std::set<std::string>{kMapTopic, kHealthTopic}));
  EXPECT_EQ(Set(mapper.subscribe),
            Union(Cameras(), {kCameraRigTopic, kEgoStateTopic, kTracksTopic}));

  const SecurityGrant predictor = GrantFor("predictor");
  EXPECT_EQ(Set(predictor.publish), (std::set<std::string>{kPredictionsTopic, kHealthTopic}));
  EXPECT_EQ(Set(predictor.subscribe),
            (std::set<std::string>{kMapTopic, kTracksTopic, kEgoStateTopic}));

  const SecurityGrant observer = GrantFor("observer");
  EXPECT_TRUE(observer.publish.empty());
  EXPECT_EQ(observer.subscribe.size(), AllTopics().size());

  EXPECT_THROW(GrantFor("mallory"), std::invalid_argument);
}

TEST(SecurityGrantsTest, SubjectIsInRfc2253Order) {
  EXPECT_EQ(SubjectName("mapper"), "CN=mapunc-mapper,O=mapunc");
  EXPECT_EQ(OpensslSubject("mapper"), "/O=mapunc/CN=mapunc-mapper");
}

std::vector<std::string> Texts(const tinyxml2::XMLElement* parent, const char* child) {
  std::vector<std::string> out;
  if (parent == nullptr) return out;
  for (auto* e = parent->FirstChildElement(child); e; e = e->NextSiblingElement(child))
    out.push_back(e->GetText() ? e->GetText() : "");
  return out;
}

TEST(SecurityDocumentsTest, GovernanceProtectsEveryRegisteredTopicAndRefusesOutsiders) {
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(GovernanceXml().c_str()), tinyxml2::XML_SUCCESS);
  auto* rule =
      doc.RootElement()->FirstChildElement("domain_access_rules")->FirstChildElement("domain_rule");
  ASSERT_NE(rule, nullptr);
  EXPECT_STREQ(rule->FirstChildElement("allow_unauthenticated_participants")->GetText(), "false");
  EXPECT_STREQ(rule->FirstChildElement("enable_join_access_control")->GetText(), "true");
  EXPECT_STREQ(rule->FirstChildElement("discovery_protection_kind")->GetText(), "ENCRYPT");
  EXPECT_STREQ(rule->FirstChildElement("liveliness_protection_kind")->GetText(), "ENCRYPT");
  std::set<std::string> protected_topics;
  for (auto* t = rule->FirstChildElement("topic_access_rules")->FirstChildElement("topic_rule"); t;
       t = t->NextSiblingElement("topic_rule")) {
    const std::string name = t->FirstChildElement("topic_expression")->GetText();
    protected_topics.insert(name);
    const std::string registry_name = name.rfind("rt/", 0) == 0 ? name.substr(3) : name;
    EXPECT_STREQ(t->FirstChildElement("metadata_protection_kind")->GetText(),
                 FindTopic(registry_name).type_name == "mapunc::msg::CameraImage" ? "NONE" : "SIGN")
        << name;
    EXPECT_STREQ(t->FirstChildElement("data_protection_kind")->GetText(), "ENCRYPT");
    EXPECT_STREQ(t->FirstChildElement("enable_read_access_control")->GetText(), "true");
    EXPECT_STREQ(t->FirstChildElement("enable_write_access_control")->GetText(), "true");
    EXPECT_STREQ(t->FirstChildElement("enable_discovery_protection")->GetText(), "true");
  }
  std::set<std::string> registry;
  for (const auto& t : AllTopics()) registry.insert({t.name, "rt/" + t.name});
  // Both namings (native and ROS 2's rt/) and nothing else: no wildcard rule.
  EXPECT_EQ(protected_topics, registry);
}

TEST(SecurityDocumentsTest, PermissionsListExactlyTheGrantWithDefaultDeny) {
  const SecurityGrant g = GrantFor("predictor");
  const Validity v{1'700'000'000, 1'700'000'000 + 86400};
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(PermissionsXml(g, SubjectName("predictor"), v).c_str()),
            tinyxml2::XML_SUCCESS);
  auto* grant = doc.RootElement()->FirstChildElement("permissions")->FirstChildElement("grant");
  ASSERT_NE(grant, nullptr);
  EXPECT_STREQ(grant->FirstChildElement("subject_name")->GetText(), "CN=mapunc-predictor,O=mapunc");
  EXPECT_STREQ(grant->FirstChildElement("validity")->FirstChildElement("not_before")->GetText(),
               "2023-11-14T22:13:20");
  EXPECT_STREQ(grant->FirstChildElement("validity")->FirstChildElement("not_after")->GetText(),
               "2023-11-15T22:13:20");
  EXPECT_STREQ(grant->FirstChildElement("default")->GetText(), "DENY");
  auto* allow = grant->FirstChildElement("allow_rule");
  ASSERT_NE(allow, nullptr);
  // Each granted topic under its native and its ROS 2 name.
  auto both = [](const std::vector<std::string>& topics) {
    std::vector<std::string> out;
    for (const auto& t : topics) out.insert(out.end(), {t, "rt/" + t});
    return out;
  };
  EXPECT_EQ(Texts(allow->FirstChildElement("publish")->FirstChildElement("topics"), "topic"),
            both(g.publish));
  EXPECT_EQ(Texts(allow->FirstChildElement("subscribe")->FirstChildElement("topics"), "topic"),
            both(g.subscribe));

  // The observer's rule has no publish section at all.
  tinyxml2::XMLDocument obs;
  ASSERT_EQ(obs.Parse(PermissionsXml(GrantFor("observer"), SubjectName("observer"), v).c_str()),
            tinyxml2::XML_SUCCESS);
  auto* obs_allow = obs.RootElement()
                        ->FirstChildElement("permissions")
                        ->FirstChildElement("grant")
                        ->FirstChildElement("allow_rule");
  EXPECT_EQ(obs_allow->FirstChildElement("publish"), nullptr);
  EXPECT_NE(obs_allow->FirstChildElement("subscribe"), nullptr);
}

TEST(SecurityPropertiesTest, NamesTheMissingFileAndWhatMakesIt) {
  try {
    SecurityProperties("/nonexistent-mapunc-security", "mapper");
    FAIL() << "no error for a missing directory";
  } catch (const SecurityError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-mapunc-security"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("mapunc security init"), std::string::npos);
  }
  const std::string dir = ::testing::TempDir();  // exists, holds no identity
  try {
    SecurityProperties(dir, "mapper");
    FAIL() << "no error for a directory without the CA";
  } catch (const SecurityError& e) {
    EXPECT_NE(std::string(e.what()).find("identity_ca.pem"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mapunc::dds
