// A fuzz target's body compiled with the ordinary compiler and run over its
// seeds (fuzz/seeds.hpp) and its kept findings (tests/fuzz/regressions/<target>/:
// each input that once crashed it, fixed since), so the suite keeps them.
// usage: fuzz_replay_<target> TARGET SOURCE_DIR
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "fuzz/seeds.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s TARGET SOURCE_DIR\n", argv[0]);
    return 2;
  }
  const std::string target = argv[1], source = argv[2];
  int seeds = 0, regressions = 0;
  for (const auto& s : mapunc::fuzz::SeedsFor(target, source)) {
    LLVMFuzzerTestOneInput(s.data(), s.size());
    ++seeds;
  }
  const std::filesystem::path dir = std::filesystem::path(source) / "tests/fuzz/regressions" / target;
  if (std::filesystem::is_directory(dir))
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      std::ifstream in(e.path(), std::ios::binary);
      const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                       std::istreambuf_iterator<char>());
      std::printf("replaying %s (%zu bytes)\n", e.path().filename().c_str(), bytes.size());
      LLVMFuzzerTestOneInput(bytes.data(), bytes.size());
      ++regressions;
    }
  std::printf("%s: %d seeds and %d regression inputs ran without a crash\n", target.c_str(), seeds,
              regressions);
  return seeds > 0 ? 0 : 1;
}
