// The strict YAML config reader (common/config_reader.hpp) with the mapper's
// and the DDS option parsers on top, as a service reads configs/*.yaml. Any
// input either parses or fails with a ConfigError naming file and key;
// anything else escaping is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "common/config_reader.hpp"
#include "dds/dds_options.hpp"
#include "fuzz/fuzz_check.hpp"
#include "mapping/mapper_options.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    mapunc::ConfigReader root = mapunc::ConfigReader::FromString(text, "fuzz.yaml");
    if (root.Has("mapper")) (void)mapunc::mapping::ParseMapperOptions(root.Child("mapper"));
    if (root.Has("dds")) (void)mapunc::dds::ParseDdsOptions(root.Child("dds"));
    root.Finish();
  } catch (const mapunc::ConfigError& e) {
    MAPUNC_FUZZ_CHECK(std::string(e.what()).find("fuzz.yaml") != std::string::npos,
                      "a config error names the file");
  }
  return 0;
}
