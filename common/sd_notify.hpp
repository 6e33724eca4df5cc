// The systemd notification protocol without libsystemd: a service started with
// Type=notify sends "READY=1" once it works and "WATCHDOG=1" at least every
// WatchdogSec/2, as datagrams to the AF_UNIX socket named by $NOTIFY_SOCKET.
// Outside systemd (no $NOTIFY_SOCKET) every call is a cheap no-op, so services
// call these unconditionally.
#pragma once

#include <cstdint>
#include <string>

namespace mapunc::sd {

/// Sends `state` ("READY=1", "STATUS=...", ...). False when not under systemd
/// or when the send failed.
bool Notify(const std::string& state);
inline bool NotifyReady() { return Notify("READY=1"); }
inline bool NotifyStopping() { return Notify("STOPPING=1"); }
inline bool NotifyStatus(const std::string& status) { return Notify("STATUS=" + status); }

/// The watchdog period systemd asks for ($WATCHDOG_USEC, for this process
/// when $WATCHDOG_PID is set), in nanoseconds; 0 when none.
int64_t WatchdogPeriodNs();

/// Feeds the watchdog from a service loop: call Feed() every iteration; it
/// sends "WATCHDOG=1" at most every period/4, so a loop running at 10 Hz does
/// not flood the socket, and a loop that stalls stops feeding.
class Watchdog {
 public:
  Watchdog();
  void Feed();
  bool Enabled() const { return period_ns_ > 0; }

 private:
  int64_t period_ns_ = 0;
  int64_t last_feed_ns_ = 0;
};

}  // namespace mapunc::sd
