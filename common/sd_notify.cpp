#include "common/sd_notify.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstddef>
#include <cstdlib>
#include <cstring>

#include "common/time.hpp"

namespace mapunc::sd {

bool Notify(const std::string& state) {
  const char* path = std::getenv("NOTIFY_SOCKET");
  if (!path || !*path) return false;
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  const size_t len = std::strlen(path);
  if (len >= sizeof(addr.sun_path) || (path[0] != '/' && path[0] != '@')) return false;
  std::memcpy(addr.sun_path, path, len);
  if (path[0] == '@') addr.sun_path[0] = '\0';  // abstract namespace
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return false;
  const socklen_t addr_len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + len);
  const ssize_t sent = ::sendto(fd, state.data(), state.size(), MSG_NOSIGNAL,
                                reinterpret_cast<const sockaddr*>(&addr), addr_len);
  ::close(fd);
  return sent == static_cast<ssize_t>(state.size());
}

int64_t WatchdogPeriodNs() {
  const char* usec = std::getenv("WATCHDOG_USEC");
  if (!usec || !*usec) return 0;
  const char* pid = std::getenv("WATCHDOG_PID");
  if (pid && *pid && std::strtoll(pid, nullptr, 10) != static_cast<long long>(::getpid())) return 0;
  const long long us = std::strtoll(usec, nullptr, 10);
  return us > 0 ? us * 1000LL : 0;
}

Watchdog::Watchdog() : period_ns_(WatchdogPeriodNs()) {}

void Watchdog::Feed() {
  if (period_ns_ <= 0) return;
  const int64_t now = MonoNowNs();
  if (last_feed_ns_ != 0 && now - last_feed_ns_ < period_ns_ / 4) return;
  if (Notify("WATCHDOG=1")) last_feed_ns_ = now;
}

}  // namespace mapunc::sd
