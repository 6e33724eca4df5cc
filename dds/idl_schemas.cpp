#include "dds/idl_schemas.hpp"

#include <map>
#include <stdexcept>

#include "mapunc_idl_text.hpp"  // generated: generated::kIdlFiles, kIdlStructs

namespace mapunc::dds {

const std::string& IdlSchemaText(const std::string& type_name) {
  static const std::map<std::string, std::string> by_type = [] {
    std::map<std::string, std::string> m;
    for (const auto& s : generated::kIdlStructs)
      m[std::string("mapunc::msg::") + s.name] = generated::kIdlFiles[s.file].text;
    return m;
  }();
  auto it = by_type.find(type_name);
  if (it == by_type.end())
    throw std::out_of_range("type '" + type_name + "' is defined in no idl/ file");
  return it->second;
}

}  // namespace mapunc::dds
