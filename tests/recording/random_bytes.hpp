// Random payloads for the recording round-trip tests.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

namespace mapunc::testing {

inline std::vector<uint8_t> RandomBytes(std::mt19937& rng, size_t n) {
  std::uniform_int_distribution<int> byte(0, 255);
  std::vector<uint8_t> v(n);
  for (auto& b : v) b = static_cast<uint8_t>(byte(rng));
  return v;
}

}  // namespace mapunc::testing
