// The notification protocol, against a datagram socket standing in for systemd.
#include "common/sd_notify.hpp"

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <string>

namespace mapunc::sd {
namespace {

class FakeSystemd {
 public:
  explicit FakeSystemd(const std::string& path) : path_(path) {
    ::unlink(path.c_str());
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::strncpy(addr.sun_path, path.c_str(), sizeof(addr.sun_path) - 1);
    bound_ = ::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0;
    timeval tv{1, 0};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv));
  }
  ~FakeSystemd() {
    ::close(fd_);
    ::unlink(path_.c_str());
  }
  bool bound() const { return bound_; }
  std::string Receive() {
    char buf[256];
    const ssize_t n = ::recv(fd_, buf, sizeof(buf), 0);
    return n > 0 ? std::string(buf, static_cast<size_t>(n)) : std::string();
  }
  bool Pending() {
    char buf[8];
    return ::recv(fd_, buf, sizeof(buf), MSG_DONTWAIT | MSG_PEEK) > 0;
  }

 private:
  std::string path_;
  int fd_ = -1;
  bool bound_ = false;
};

std::string SocketPath() { return "/tmp/mapunc_notify_" + std::to_string(::getpid()); }

TEST(SdNotifyTest, WithoutSystemdEverythingIsANoOp) {
  ::unsetenv("NOTIFY_SOCKET");
  ::unsetenv("WATCHDOG_USEC");
  EXPECT_FALSE(NotifyReady());
  EXPECT_EQ(WatchdogPeriodNs(), 0);
  Watchdog w;
  EXPECT_FALSE(w.Enabled());
  w.Feed();
}

TEST(SdNotifyTest, SendsStatesToTheNotifySocket) {
  FakeSystemd systemd(SocketPath());
  ASSERT_TRUE(systemd.bound());
  ::setenv("NOTIFY_SOCKET", SocketPath().c_str(), 1);
  EXPECT_TRUE(NotifyReady());
  EXPECT_EQ(systemd.Receive(), "READY=1");
  EXPECT_TRUE(NotifyStatus("mapping at 10.0 Hz"));
  EXPECT_EQ(systemd.Receive(), "STATUS=mapping at 10.0 Hz");
  ::unsetenv("NOTIFY_SOCKET");
}

TEST(SdNotifyTest, WatchdogFeedsOnlyForThisProcessAndNotTooOften) {
  FakeSystemd systemd(SocketPath());
  ASSERT_TRUE(systemd.bound());
  ::setenv("NOTIFY_SOCKET", SocketPath().c_str(), 1);
  ::setenv("WATCHDOG_USEC", "4000000", 1);
  ::setenv("WATCHDOG_PID", std::to_string(::getpid() + 1).c_str(), 1);
  EXPECT_EQ(WatchdogPeriodNs(), 0) << "the watchdog belongs to another process";
  ::setenv("WATCHDOG_PID", std::to_string(::getpid()).c_str(), 1);
  EXPECT_EQ(WatchdogPeriodNs(), 4'000'000'000LL);
  Watchdog w;
  ASSERT_TRUE(w.Enabled());
  w.Feed();
  EXPECT_EQ(systemd.Receive(), "WATCHDOG=1");
  for (int i = 0; i < 100; ++i) w.Feed();  // within period/4 = 1 s: no more datagrams
  EXPECT_FALSE(systemd.Pending());
  for (const char* v : {"NOTIFY_SOCKET", "WATCHDOG_USEC", "WATCHDOG_PID"}) ::unsetenv(v);
}

}  // namespace
}  // namespace mapunc::sd
