// Whole-file reads for tools that load images and tables.
#pragma once

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace mapunc {

/// Reads a whole file; false when it cannot be opened, is empty or is cut short.
inline bool ReadFileBytes(const std::string& path, std::vector<uint8_t>* out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return false;
  f.seekg(0, std::ios::end);
  const std::streamoff n = f.tellg();
  if (n <= 0) return false;
  out->resize(static_cast<size_t>(n));
  f.seekg(0);
  f.read(reinterpret_cast<char*>(out->data()), n);
  return static_cast<bool>(f);
}

}  // namespace mapunc
