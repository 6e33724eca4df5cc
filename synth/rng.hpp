// A small deterministic random source for the drive generator.
// SplitMix64 with integer-only derived draws, so the same seed gives the same
// stream on every machine and standard library (std:: distributions are
// implementation-defined and would break byte-identical output).
#pragma once

#include <cstdint>
#include <string>

namespace mapunc::synth {

/// Mixes a 64-bit value (SplitMix64 finaliser).
inline uint64_t Mix64(uint64_t z) {
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// FNV-1a of a string, mixed; used to derive independent streams by name.
inline uint64_t HashString(const std::string& s, uint64_t seed = 0) {
  uint64_t h = 1469598103934665603ULL ^ Mix64(seed);
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return Mix64(h);
}

class Rng {
 public:
  explicit Rng(uint64_t seed) : state_(Mix64(seed)) {}
  Rng(uint64_t seed, const std::string& stream) : state_(HashString(stream, seed)) {}

  uint64_t Next() {
    state_ += 0x9E3779B97F4A7C15ULL;
    uint64_t z = state_;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1) with 53 bits.
  double Uniform() { return static_cast<double>(Next() >> 11) * (1.0 / 9007199254740992.0); }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  /// Uniform integer in [0, n).
  int Int(int n) { return n <= 1 ? 0 : static_cast<int>(Next() % static_cast<uint64_t>(n)); }
  /// Integer in [lo, hi] inclusive.
  int Range(int lo, int hi) { return lo + Int(hi - lo + 1); }
  bool Chance(double p) { return Uniform() < p; }
  /// Approximately standard normal (Irwin-Hall of 4 uniforms, rescaled): no libm calls.
  double Normalish() {
    double s = 0.0;
    for (int i = 0; i < 4; ++i) s += Uniform();
    return (s - 2.0) * 1.7320508075688772;  // var(sum of 4 U) = 1/3
  }

 private:
  uint64_t state_;
};

/// A 32-hex-digit token (as nuScenes uses) derived from a name; stable for a seed.
inline std::string MakeToken(uint64_t seed, const std::string& name) {
  static const char* kHex = "0123456789abcdef";
  const uint64_t a = HashString(name, seed);
  const uint64_t b = HashString(name, seed ^ 0x5bd1e9955bd1e995ULL);
  std::string out(32, '0');
  for (int i = 0; i < 16; ++i) {
    out[i] = kHex[(a >> (60 - 4 * i)) & 0xF];
    out[16 + i] = kHex[(b >> (60 - 4 * i)) & 0xF];
  }
  return out;
}

}  // namespace mapunc::synth
