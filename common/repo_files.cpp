#include "common/repo_files.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <climits>
#include <cstdlib>

namespace mapunc {
namespace {

bool FileExists(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

// One spelling per file, so that a file reached by two paths is loaded once.
std::string Canonical(const std::string& path) {
  char buf[PATH_MAX];
  return ::realpath(path.c_str(), buf) != nullptr ? std::string(buf) : path;
}

}  // namespace

std::string ExecutableDir() {
  char buf[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n <= 0) return ".";
  std::string exe(buf, static_cast<size_t>(n));
  const size_t slash = exe.rfind('/');
  return slash == std::string::npos ? "." : exe.substr(0, slash);
}

std::string ResolveRepoFile(const std::string& path) {
  if (path.empty()) return path;
  if (FileExists(path)) return Canonical(path);
  if (path.front() == '/') return path;
  const std::string from_exe = ExecutableDir() + "/../../" + path;
  if (FileExists(from_exe)) return Canonical(from_exe);
  return path;
}

}  // namespace mapunc
