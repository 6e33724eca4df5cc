// The nuScenes table reader (drive/nuscenes_tables.hpp): a <name>.json table
// is a list of rows with unique tokens; anything else fails with a DriveError
// naming the file. The input is written to a per-process scratch directory
// (the reader takes files).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "drive/nuscenes_drive.hpp"
#include "drive/nuscenes_tables.hpp"
#include "fuzz/fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::filesystem::path dir = [] {
    const auto d = std::filesystem::temp_directory_path() /
                   ("mapunc_fuzz_nuscenes_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  {
    std::ofstream out(dir / "sample.json", std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const mapunc::drive::Table t = mapunc::drive::LoadTable(dir, "sample");
    MAPUNC_FUZZ_CHECK(t.index.size() == t.rows.size(), "one index entry per row");
    for (const auto& [token, row] : t.index) MAPUNC_FUZZ_CHECK(t.Has(token), "indexed tokens found");
  } catch (const mapunc::drive::DriveError& e) {
    MAPUNC_FUZZ_CHECK(std::string(e.what()).find("sample.json") != std::string::npos,
                      "a table error names the file");
  }
  return 0;
}
