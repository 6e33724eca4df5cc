// fuzz_seeds OUT_DIR SOURCE_DIR: writes each target's seeds to OUT_DIR/<target>/seed_<n>
// (scripts/fuzz starts every libFuzzer run from them).
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "fuzz/seeds.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: fuzz_seeds OUT_DIR SOURCE_DIR\n");
    return 2;
  }
  for (const std::string& t : mapunc::fuzz::TargetNames()) {
    const std::filesystem::path dir = std::filesystem::path(argv[1]) / t;
    std::filesystem::create_directories(dir);
    int n = 0;
    for (const auto& seed : mapunc::fuzz::SeedsFor(t, argv[2])) {
      std::ofstream out(dir / ("seed_" + std::to_string(n++)), std::ios::binary);
      out.write(reinterpret_cast<const char*>(seed.data()), static_cast<std::streamsize>(seed.size()));
    }
    std::printf("%s: %d seeds\n", t.c_str(), n);
  }
  return 0;
}
