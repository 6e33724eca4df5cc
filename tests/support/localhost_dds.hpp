// DDS options of a test participant: the loopback profile
// (configs/dds/localhost.xml) on the test's own domain.
#pragma once

#include <string>

#include "dds/dds_options.hpp"

namespace mapunc::testing {

inline dds::DdsOptions LocalhostDds(int domain_id) {
  dds::DdsOptions o = dds::LocalDdsOptions();
  o.domain_id = domain_id;
  o.profiles_file = std::string(MAPUNC_SOURCE_DIR) + "/configs/dds/localhost.xml";
  return o;
}

}  // namespace mapunc::testing
