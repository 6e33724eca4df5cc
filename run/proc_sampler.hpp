// What /proc says about one process: resident memory, CPU time, threads and
// open files, and the CPU share between two samples. The parsers take the
// files' text, so they are tested on fixed text.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <optional>
#include <string>

namespace mapunc::run {

struct ProcUsage {
  double rss_mb = 0;
  uint64_t cpu_ticks = 0;  // utime + stime, in clock ticks
  int threads = 0;
  int open_files = 0;
};

/// utime + stime of /proc/PID/stat (the command name may hold spaces and
/// parentheses); nullopt when the text is not such a line.
std::optional<uint64_t> ParseStatCpuTicks(const std::string& stat);
/// A "Name:  value" field of /proc/PID/status as a number (VmRSS in kB,
/// Threads); nullopt when absent.
std::optional<double> ParseStatusField(const std::string& status, const std::string& name);

/// Reads /proc/PID; nullopt once the process is gone.
std::optional<ProcUsage> ReadProcUsage(pid_t pid);

/// CPU percent of one core from two samples `dt_s` apart.
double CpuPercent(uint64_t ticks_before, uint64_t ticks_now, double dt_s);

}  // namespace mapunc::run
