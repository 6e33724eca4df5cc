// How many samples of `topic` a health report says were refused for `reason` (its
// inputs[].rejected_by_reason), for the services' bad-input tests.
#pragma once

#include <cstdint>
#include <string>

#include "dds/msg_types.hpp"

namespace mapunc::testing {

inline uint64_t RejectedAs(const msg::ServiceHealth& h, const std::string& topic,
                           const std::string& reason) {
  for (const auto& in : h.inputs())
    if (std::string(in.topic().c_str()) == topic)
      for (const auto& r : in.rejected_by_reason())
        if (std::string(r.reason().c_str()) == reason) return r.count();
  return 0;
}

}  // namespace mapunc::testing
