#include "dds/shm_cleanup.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <set>
#include <vector>

namespace mapunc::dds {
namespace {

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool StartsWith(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

// True when nobody holds the flock on `lock_path` (its owner died).
bool LockIsFree(const std::string& lock_path) {
  const int fd = ::open(lock_path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool free = ::flock(fd, LOCK_EX | LOCK_NB) == 0;
  if (free) ::flock(fd, LOCK_UN);
  ::close(fd);
  return free;
}

// The low 16 bits of every live pid (what a data-sharing GUID prefix carries).
std::set<unsigned> LivePidsLow16() {
  std::set<unsigned> out;
  DIR* d = ::opendir("/proc");
  if (d == nullptr) return out;
  while (dirent* e = ::readdir(d)) {
    char* end = nullptr;
    const long pid = std::strtol(e->d_name, &end, 10);
    if (end != e->d_name && *end == '\0' && pid > 0) out.insert(static_cast<unsigned>(pid) & 0xFFFF);
  }
  ::closedir(d);
  return out;
}

// "fast_datasharing_01.0f.78.fd.1f.1e.84.35.00.00.00.00_0.0.6.3" -> 0x1e1f.
bool DataSharingPid(const std::string& name, unsigned* pid16) {
  const std::string prefix = "fast_datasharing_";
  std::vector<unsigned> bytes;
  size_t i = prefix.size();
  while (bytes.size() < 6 && i + 2 <= name.size()) {
    char* end = nullptr;
    const std::string hex = name.substr(i, 2);
    const unsigned long v = std::strtoul(hex.c_str(), &end, 16);
    if (end != hex.c_str() + 2) return false;
    bytes.push_back(static_cast<unsigned>(v));
    i += 3;  // two digits and a '.'
  }
  if (bytes.size() < 6) return false;
  *pid16 = bytes[4] | (bytes[5] << 8);
  return true;
}

}  // namespace

ShmCleanup RemoveStaleShmFiles(const std::string& dir) {
  ShmCleanup result;
  std::vector<std::string> names;
  if (DIR* d = ::opendir(dir.c_str())) {
    while (dirent* e = ::readdir(d)) names.emplace_back(e->d_name);
    ::closedir(d);
  }
  const std::set<std::string> present(names.begin(), names.end());
  const std::set<unsigned> live = LivePidsLow16();
  const auto remove = [&](const std::string& name) {
    const std::string path = dir + "/" + name;
    struct stat st{};
    const bool sized = ::stat(path.c_str(), &st) == 0;
    if (::unlink(path.c_str()) == 0) {
      ++result.files_removed;
      if (sized) result.bytes_removed += static_cast<uint64_t>(st.st_size);
    }
  };
  for (const std::string& name : names) {
    if (StartsWith(name, "fast_datasharing_")) {
      unsigned pid16 = 0;
      if (DataSharingPid(name, &pid16) && live.count(pid16) == 0) remove(name);
      continue;
    }
    if (!StartsWith(name, "fastrtps_") || EndsWith(name, "_el") || EndsWith(name, "_sl")) continue;
    const std::string lock = name + "_el";
    if (present.count(lock) == 0 || !LockIsFree(dir + "/" + lock)) continue;
    remove(name);
    remove(lock);
    if (present.count("sem." + name + "_mutex")) remove("sem." + name + "_mutex");
  }
  return result;
}

void RestrictOwnShmFiles(const std::string& dir) {
  DIR* d = ::opendir(dir.c_str());
  if (d == nullptr) return;
  const uid_t me = ::geteuid();
  while (dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (!StartsWith(name, "fast_datasharing_") && !StartsWith(name, "fastrtps_") &&
        !StartsWith(name, "sem.fastrtps_"))
      continue;
    const std::string path = dir + "/" + name;
    struct stat st{};
    if (::lstat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode) || st.st_uid != me) continue;
    if ((st.st_mode & 0007) != 0) ::chmod(path.c_str(), st.st_mode & 07770);
  }
  ::closedir(d);
}

void RestrictNewFilesToUserAndGroup() {
  const mode_t old = ::umask(0);
  ::umask(old | 007);
}

}  // namespace mapunc::dds
