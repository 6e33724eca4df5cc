#include "common/repo_files.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <climits>
#include <filesystem>
#include <fstream>

namespace mapunc {
namespace {

// Runs in another working directory and comes back.
class InDirectory {
 public:
  explicit InDirectory(const std::string& dir) {
    char buf[PATH_MAX];
    if (::getcwd(buf, sizeof(buf)) != nullptr) back_ = buf;
    EXPECT_EQ(::chdir(dir.c_str()), 0);
  }
  ~InDirectory() { EXPECT_EQ(::chdir(back_.c_str()), 0); }

 private:
  std::string back_;
};

TEST(RepoFiles, AShippedFileIsFoundFromAnyWorkingDirectory) {
  // The tests run from build/bin, beside the repository's configs/.
  const std::string dir = ::testing::TempDir() + "/mapunc_repo_files_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  {
    InDirectory there(dir);
    const std::string found = ResolveRepoFile("configs/mapper.yaml");
    EXPECT_EQ(found.front(), '/') << found;
    EXPECT_TRUE(std::filesystem::is_regular_file(found)) << found;
    EXPECT_EQ(std::filesystem::path(found).filename(), "mapper.yaml");
    // A file of the working directory wins.
    std::filesystem::create_directories("configs");
    std::ofstream("configs/mapper.yaml") << "mapper: {}\n";
    EXPECT_EQ(ResolveRepoFile("configs/mapper.yaml"),
              std::filesystem::canonical(dir + "/configs/mapper.yaml").string());
    // Nothing anywhere: the path as given, for the caller's error.
    EXPECT_EQ(ResolveRepoFile("configs/no-such.yaml"), "configs/no-such.yaml");
    EXPECT_EQ(ResolveRepoFile("/no/such/file.yaml"), "/no/such/file.yaml");
  }
  std::filesystem::remove_all(dir);
}

TEST(RepoFiles, TheExecutablesDirectoryHoldsThisTest) {
  EXPECT_TRUE(std::filesystem::is_directory(ExecutableDir()));
  EXPECT_NE(ExecutableDir(), ".");
}

}  // namespace
}  // namespace mapunc
