// Every kind of bad configuration stops with a message naming the file and
// the full key path.
#include "common/config_reader.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <functional>

namespace mapunc {
namespace {

const char* const kYaml = R"(mapper:
  rate_hz: 10.0
  bev:
    cell_size_m: 0.15
    cells: 400
    enabled: true
    classes: [divider, boundary]
    weights: [0.5, 1.0, 2.0]
  mode: fast
)";

// The ConfigError message of f, or "" if it does not throw one.
std::string ConfigErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// Writes `text` to a scratch file and returns its path.
std::string WriteTemp(const std::string& text) {
  const std::string path = "/tmp/mapunc_config_reader_test_" + std::to_string(::getpid()) + ".yaml";
  std::ofstream(path) << text;
  return path;
}

TEST(ConfigReaderTest, ReadsTypedValuesAndAcceptsAFullyReadFile) {
  const std::string path = WriteTemp(kYaml);
  ConfigReader cfg = ConfigReader::FromFile(path);
  ConfigReader mapper = cfg.Child("mapper");
  EXPECT_DOUBLE_EQ(mapper.Double("rate_hz", 0.1, 100.0), 10.0);
  ConfigReader bev = mapper.Child("bev");
  EXPECT_DOUBLE_EQ(bev.Double("cell_size_m", 0.01, 1.0), 0.15);
  EXPECT_EQ(bev.Int("cells", 1, 10000), 400);
  EXPECT_TRUE(bev.Bool("enabled"));
  EXPECT_EQ(bev.StringList("classes"), (std::vector<std::string>{"divider", "boundary"}));
  EXPECT_EQ(bev.DoubleList("weights", 0.0, 5.0), (std::vector<double>{0.5, 1.0, 2.0}));
  EXPECT_EQ(mapper.Enum("mode", {"fast", "accurate"}), "fast");
  EXPECT_NO_THROW(cfg.Finish());
  EXPECT_EQ(cfg.origin(), path);
  ::unlink(path.c_str());
}

TEST(ConfigReaderTest, MissingKeyNamesFileAndKeyPath) {
  const std::string path = WriteTemp(kYaml);
  ConfigReader cfg = ConfigReader::FromFile(path);
  ConfigReader bev = cfg.Child("mapper").Child("bev");
  const std::string e = ConfigErrorOf([&] { bev.Double("max_height_m", 0.0, 10.0); });
  EXPECT_EQ(e, path + ": mapper.bev.max_height_m: missing required key");
  const std::string c = ConfigErrorOf([&] { cfg.Child("predictor"); });
  EXPECT_EQ(c, path + ": predictor: missing required key");
  ::unlink(path.c_str());
}

TEST(ConfigReaderTest, UnknownKeyNamesFileAndKeyPath) {
  std::string text = kYaml;
  text += "  unused_typo: 3\n";  // under mapper
  ConfigReader cfg = ConfigReader::FromString(text, "configs/mapper.yaml");
  ConfigReader mapper = cfg.Child("mapper");
  (void)mapper.Double("rate_hz", 0.0, 100.0);
  (void)mapper.Enum("mode", {"fast"});
  ConfigReader bev = mapper.Child("bev");
  (void)bev.Double("cell_size_m", 0.0, 1.0);
  (void)bev.Int("cells", 0, 1000);
  (void)bev.Bool("enabled");
  (void)bev.StringList("classes");
  // "weights" is never read: an unknown key to this program.
  const std::string e = ConfigErrorOf([&] { cfg.Finish(); });
  EXPECT_NE(e.find("configs/mapper.yaml: mapper."), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
  EXPECT_TRUE(e.find("mapper.unused_typo") != std::string::npos ||
              e.find("mapper.bev.weights") != std::string::npos)
      << e;
  (void)bev.DoubleList("weights", 0.0, 5.0);
  EXPECT_EQ(ConfigErrorOf([&] { cfg.Finish(); }),
            "configs/mapper.yaml: mapper.unused_typo: unknown key");
}

TEST(ConfigReaderTest, AnUnknownKeySuggestsTheNearestKeyTheProgramAskedFor) {
  ConfigReader cfg = ConfigReader::FromString("rate_hz: 10\nmax_agnets: 5\n", "p.yaml");
  (void)cfg.Double("rate_hz", 0.0, 100.0);
  EXPECT_FALSE(cfg.Has("max_agents"));  // optional: asked for, absent
  EXPECT_EQ(ConfigErrorOf([&] { cfg.Finish(); }),
            "p.yaml: max_agnets: unknown key (did you mean 'max_agents'?)");
  // Nothing near: no suggestion.
  ConfigReader far = ConfigReader::FromString("rate_hz: 10\ncolour: red\n", "p.yaml");
  (void)far.Double("rate_hz", 0.0, 100.0);
  EXPECT_EQ(ConfigErrorOf([&] { far.Finish(); }), "p.yaml: colour: unknown key");
}

TEST(ConfigReaderTest, AKeyWrittenTwiceIsAnErrorNamingBothLines) {
  EXPECT_EQ(ConfigErrorOf([] { ConfigReader::FromString("a: 1\nb: 2\na: 3\n", "d.yaml"); }),
            "d.yaml: a: duplicate key (lines 1 and 3)");
  ConfigReader cfg = ConfigReader::FromString("m:\n  x: 1\n  x: 2\n", "d.yaml");
  EXPECT_EQ(ConfigErrorOf([&] { cfg.Child("m"); }), "d.yaml: m.x: duplicate key (lines 2 and 3)");
  // The same key in two mappings is no duplicate.
  EXPECT_NO_THROW(ConfigReader::FromString("m:\n  x: 1\nn:\n  x: 2\n", "d.yaml"));
}

TEST(ConfigReaderTest, AKeyThatIsAListOrMappingIsAnErrorNamingItsLine) {
  // Found by fuzzing ("? o:\n9 "): it escaped as yaml-cpp's bad conversion.
  ConfigReader top = ConfigReader::FromString("rate_hz: 10\n? {o: 1}\n: 9\n", "k.yaml");
  (void)top.Double("rate_hz", 0.0, 100.0);
  EXPECT_EQ(ConfigErrorOf([&] { top.Finish(); }),
            "k.yaml: line 2: a key must be a plain name, not a list or mapping");
  ConfigReader nested = ConfigReader::FromString("m:\n  x: 1\n  ? [a, b]\n  : 2\n", "k.yaml");
  ConfigReader m = nested.Child("m");
  (void)m.Int("x", 0, 10);
  EXPECT_EQ(ConfigErrorOf([&] { nested.Finish(); }),
            "k.yaml: m: line 3: a key must be a plain name, not a list or mapping");
}

TEST(ConfigReaderTest, WrongTypeNamesFileAndKeyPath) {
  const char* text = R"(svc:
  rate_hz: fast
  count: 2.5
  flag: maybe
  name: {a: 1}
  section: 3
  list: 4
  numbers: [1, x, 3]
)";
  ConfigReader cfg = ConfigReader::FromString(text, "bad.yaml");
  ConfigReader svc = cfg.Child("svc");
  EXPECT_EQ(ConfigErrorOf([&] { svc.Double("rate_hz", 0, 100); }),
            "bad.yaml: svc.rate_hz: 'fast' is not a number");
  EXPECT_EQ(ConfigErrorOf([&] { svc.Int("count", 0, 100); }),
            "bad.yaml: svc.count: '2.5' is not an integer");
  EXPECT_NE(ConfigErrorOf([&] { svc.Bool("flag"); }).find("bad.yaml: svc.flag: 'maybe'"),
            std::string::npos);
  EXPECT_EQ(ConfigErrorOf([&] { svc.String("name"); }), "bad.yaml: svc.name: must be a string");
  EXPECT_EQ(ConfigErrorOf([&] { svc.Child("section"); }),
            "bad.yaml: svc.section: must be a mapping");
  EXPECT_EQ(ConfigErrorOf([&] { svc.StringList("list"); }), "bad.yaml: svc.list: must be a list");
  EXPECT_EQ(ConfigErrorOf([&] { svc.DoubleList("numbers", 0, 10); }),
            "bad.yaml: svc.numbers[1]: is not a number");
}

TEST(ConfigReaderTest, OutOfRangeNamesFileAndKeyPath) {
  const char* text = R"(svc:
  rate_hz: 250.0
  domain_id: 300
  weights: [0.5, 7.0]
  mode: turbo
)";
  ConfigReader cfg = ConfigReader::FromString(text, "range.yaml");
  ConfigReader svc = cfg.Child("svc");
  const std::string d = ConfigErrorOf([&] { svc.Double("rate_hz", 0.1, 100.0); });
  EXPECT_EQ(d.rfind("range.yaml: svc.rate_hz: 250", 0), 0u) << d;
  EXPECT_NE(d.find("out of range [0.1, 100]"), std::string::npos) << d;
  EXPECT_EQ(ConfigErrorOf([&] { svc.Int("domain_id", 0, 232); }),
            "range.yaml: svc.domain_id: 300 is out of range [0, 232]");
  EXPECT_EQ(ConfigErrorOf([&] { svc.DoubleList("weights", 0.0, 5.0); }),
            "range.yaml: svc.weights[1]: 7 is out of range [0, 5]");
  EXPECT_EQ(ConfigErrorOf([&] {
              svc.Enum("mode", {"fast", "accurate"});
            }),
            "range.yaml: svc.mode: 'turbo' is not one of fast accurate");
}

TEST(ConfigReaderTest, UnreadableOrInvalidFilesNameTheFile) {
  EXPECT_EQ(ConfigErrorOf([] { ConfigReader::FromFile("/nonexistent/x.yaml"); }),
            "/nonexistent/x.yaml: cannot open the configuration file");
  const std::string path = WriteTemp("a: [1, 2\n");
  EXPECT_EQ(ConfigErrorOf([&] { ConfigReader::FromFile(path); }).rfind(path + ": invalid YAML", 0),
            0u);
  ::unlink(path.c_str());
  EXPECT_EQ(ConfigErrorOf([] { ConfigReader::FromString("- 1\n- 2\n", "list.yaml"); }),
            "list.yaml: the top level must be a mapping");
}

TEST(ConfigReaderTest, KeyWithoutValueIsReported) {
  ConfigReader cfg = ConfigReader::FromString("svc:\n  rate_hz:\n", "empty.yaml");
  ConfigReader svc = cfg.Child("svc");
  EXPECT_EQ(ConfigErrorOf([&] { svc.Double("rate_hz", 0, 1); }),
            "empty.yaml: svc.rate_hz: has no value");
}

TEST(ConfigReaderTest, AListOfMappingsNamesEachItemByIndex) {
  ConfigReader cfg = ConfigReader::FromString(
      "items:\n  - {name: a, n: 1}\n  - {name: b, n: 2, typo: 3}\n", "list.yaml");
  std::vector<ConfigReader> items = cfg.ChildList("items");
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items[0].String("name"), "a");
  EXPECT_EQ(items[1].Int("n", 0, 9), 2);
  EXPECT_EQ(ConfigErrorOf([&] { items[1].Int("m", 0, 9); }),
            "list.yaml: items[1].m: missing required key");
  items[0].Int("n", 0, 9);
  items[1].String("name");
  EXPECT_EQ(ConfigErrorOf([&] { cfg.Finish(); }), "list.yaml: items[1].typo: unknown key");
  ConfigReader bad = ConfigReader::FromString("items: [1, 2]\nflat: 3\n", "bad.yaml");
  EXPECT_EQ(ConfigErrorOf([&] { bad.ChildList("items"); }),
            "bad.yaml: items[0]: must be a mapping");
  EXPECT_EQ(ConfigErrorOf([&] { bad.ChildList("flat"); }), "bad.yaml: flat: must be a list");
}

}  // namespace
}  // namespace mapunc
