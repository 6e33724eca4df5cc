#include "run/proc_sampler.hpp"

#include <dirent.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

namespace mapunc::run {
namespace {

std::optional<std::string> Slurp(const std::string& path) {
  std::ifstream f(path);
  if (!f) return std::nullopt;
  std::ostringstream os;
  os << f.rdbuf();
  return os.str();
}

int CountEntries(const std::string& dir) {
  DIR* d = ::opendir(dir.c_str());
  if (!d) return 0;
  int n = 0;
  while (dirent* e = ::readdir(d))
    if (e->d_name[0] != '.') ++n;
  ::closedir(d);
  return n;
}

}  // namespace

std::optional<uint64_t> ParseStatCpuTicks(const std::string& stat) {
  // "pid (comm) state ppid ..."; utime and stime are fields 14 and 15, i.e.
  // the 12th and 13th after the closing parenthesis of comm.
  const size_t close = stat.rfind(')');
  if (close == std::string::npos) return std::nullopt;
  std::istringstream is(stat.substr(close + 1));
  std::string field;
  uint64_t utime = 0, stime = 0;
  for (int i = 1; i <= 13; ++i) {
    if (!(is >> field)) return std::nullopt;
    try {
      if (i == 12) utime = std::stoull(field);
      if (i == 13) stime = std::stoull(field);
    } catch (const std::exception&) {
      return std::nullopt;
    }
  }
  return utime + stime;
}

std::optional<double> ParseStatusField(const std::string& status, const std::string& name) {
  std::istringstream is(status);
  std::string line;
  while (std::getline(is, line))
    if (line.compare(0, name.size() + 1, name + ":") == 0) {
      try {
        return std::stod(line.substr(name.size() + 1));
      } catch (const std::exception&) {
        return std::nullopt;
      }
    }
  return std::nullopt;
}

std::optional<ProcUsage> ReadProcUsage(pid_t pid) {
  const std::string dir = "/proc/" + std::to_string(pid);
  const auto stat = Slurp(dir + "/stat");
  const auto status = Slurp(dir + "/status");
  if (!stat || !status) return std::nullopt;
  const auto ticks = ParseStatCpuTicks(*stat);
  const auto rss_kb = ParseStatusField(*status, "VmRSS");
  const auto threads = ParseStatusField(*status, "Threads");
  if (!ticks || !rss_kb || !threads) return std::nullopt;  // a zombie has no VmRSS
  ProcUsage u;
  u.cpu_ticks = *ticks;
  u.rss_mb = *rss_kb / 1024.0;
  u.threads = static_cast<int>(*threads);
  u.open_files = CountEntries(dir + "/fd");
  return u;
}

double CpuPercent(uint64_t ticks_before, uint64_t ticks_now, double dt_s) {
  if (dt_s <= 0 || ticks_now < ticks_before) return 0.0;
  static const double hz = static_cast<double>(::sysconf(_SC_CLK_TCK));
  return 100.0 * static_cast<double>(ticks_now - ticks_before) / hz / dt_s;
}

}  // namespace mapunc::run
