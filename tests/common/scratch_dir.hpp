// Scratch directories for tests: one root per test process, <tmp>/mapunc-test-<pid>,
// removed when the process exits, so repeated runs leave nothing behind. Set
// MAPUNC_KEEP_TEST_FILES to keep it for a look after a failure.
#pragma once
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

namespace mapunc::testing {

inline const std::filesystem::path& ScratchRoot() {
  struct Root {
    std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("mapunc-test-" + std::to_string(::getpid()));
    Root() { std::filesystem::create_directories(path); }
    ~Root() {
      std::error_code ignored;  // a failed clean-up must not fail the test run
      if (!std::getenv("MAPUNC_KEEP_TEST_FILES")) std::filesystem::remove_all(path, ignored);
    }
  };
  static const Root root;
  return root.path;
}

/// ScratchRoot()/name, emptied and created.
inline std::filesystem::path FreshScratchDir(const std::string& name) {
  const std::filesystem::path p = ScratchRoot() / name;
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

}  // namespace mapunc::testing
