// Stale Fast DDS files of dead processes are removed, those of live ones kept;
// a participant starts by doing so, and its segments are not world-readable.
#include "dds/shm_cleanup.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "dds/participant.hpp"

namespace mapunc::dds {
namespace {

namespace fs = std::filesystem;

bool Exists(const std::string& p) { return ::access(p.c_str(), F_OK) == 0; }

void Touch(const std::string& p, size_t bytes = 16) { std::ofstream(p) << std::string(bytes, 'x'); }

// A pid whose low 16 bits no live process has (a child that has exited).
unsigned DeadPid16() {
  for (;;) {
    const pid_t child = ::fork();
    if (child == 0) ::_exit(0);
    ::waitpid(child, nullptr, 0);
    const unsigned low = static_cast<unsigned>(child) & 0xFFFF;
    bool taken = false;
    for (const auto& e : fs::directory_iterator("/proc")) {
      const std::string n = e.path().filename();
      if (!n.empty() && n.find_first_not_of("0123456789") == std::string::npos)
        taken |= (static_cast<unsigned>(std::stoul(n)) & 0xFFFF) == low;
    }
    if (!taken) return low;
  }
}

std::string DataSharingName(unsigned pid16) {
  char name[96];
  std::snprintf(name, sizeof(name),
                "fast_datasharing_01.0f.78.fd.%02x.%02x.12.34.00.00.00.00_0.0.1.3", pid16 & 0xFF,
                pid16 >> 8);
  return name;
}

TEST(ShmCleanup, RemovesFilesOfDeadOwnersAndKeepsLiveOnes) {
  const std::string dir = ::testing::TempDir() + "/shm_" + std::to_string(::getpid());
  fs::create_directories(dir);
  // SHM transport segments: one whose owner died (its lock is free), one held.
  Touch(dir + "/fastrtps_dead000000000001", 1000);
  Touch(dir + "/fastrtps_dead000000000001_el");
  Touch(dir + "/fastrtps_port7413", 500);
  Touch(dir + "/fastrtps_port7413_el");
  Touch(dir + "/sem.fastrtps_port7413_mutex");
  Touch(dir + "/fastrtps_live000000000002");
  Touch(dir + "/fastrtps_live000000000002_el");
  const int held = ::open((dir + "/fastrtps_live000000000002_el").c_str(), O_RDONLY);
  ASSERT_GE(held, 0);
  ASSERT_EQ(::flock(held, LOCK_EX), 0);  // as a live Fast DDS owner holds it
  // A segment without its lock file cannot be judged: kept.
  Touch(dir + "/fastrtps_port7415");
  // Data-sharing pools: of a dead pid, and of this (live) process.
  const std::string dead = DataSharingName(DeadPid16());
  const std::string mine = DataSharingName(static_cast<unsigned>(::getpid()) & 0xFFFF);
  Touch(dir + "/" + dead, 2000);
  Touch(dir + "/" + mine);
  Touch(dir + "/unrelated_file");

  const ShmCleanup r = RemoveStaleShmFiles(dir);
  EXPECT_FALSE(Exists(dir + "/fastrtps_dead000000000001"));
  EXPECT_FALSE(Exists(dir + "/fastrtps_dead000000000001_el"));
  EXPECT_FALSE(Exists(dir + "/fastrtps_port7413"));
  EXPECT_FALSE(Exists(dir + "/fastrtps_port7413_el"));
  EXPECT_FALSE(Exists(dir + "/sem.fastrtps_port7413_mutex"));
  EXPECT_FALSE(Exists(dir + "/" + dead));
  EXPECT_TRUE(Exists(dir + "/fastrtps_live000000000002"));
  EXPECT_TRUE(Exists(dir + "/fastrtps_live000000000002_el"));
  EXPECT_TRUE(Exists(dir + "/fastrtps_port7415"));
  EXPECT_TRUE(Exists(dir + "/" + mine));
  EXPECT_TRUE(Exists(dir + "/unrelated_file"));
  EXPECT_EQ(r.files_removed, 6);
  EXPECT_GE(r.bytes_removed, 3500u);
  ::close(held);
  fs::remove_all(dir);
}

// The first participant of a process reclaims /dev/shm and creates its own
// segments without permissions for others (Fast DDS made them 0644).
TEST(ShmCleanup, AParticipantStartsByCleaningAndItsSegmentsAreNotWorldReadable) {
  const std::string stale = "/dev/shm/" + DataSharingName(DeadPid16());
  Touch(stale, 4096);
  ASSERT_TRUE(Exists(stale));
  DdsOptions o = LocalDdsOptions();
  o.domain_id = 134;
  o.profiles_file = std::string(MAPUNC_SOURCE_DIR) + "/configs/dds/localhost.xml";
  Participant p(o, "shm_test");
  EXPECT_FALSE(Exists(stale)) << "a dead process's data-sharing pool survived the start";
  // A bounded type: data-sharing creates this process's pool in /dev/shm.
  auto writer = p.CreateWriter<msg::EgoState>("mapunc/ego_state");
  const unsigned me = static_cast<unsigned>(::getpid()) & 0xFFFF;
  int checked = 0;
  for (const auto& e : fs::directory_iterator("/dev/shm")) {
    const std::string n = e.path().filename();
    char mine[16];
    std::snprintf(mine, sizeof(mine), ".%02x.%02x.", me & 0xFF, me >> 8);
    if (n.rfind("fast_datasharing_", 0) != 0 || n.find(mine) != 28) continue;  // not this process's
    struct stat st {};
    ASSERT_EQ(::stat(e.path().c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 0007, 0u) << n << " is accessible to other users";
    ++checked;
  }
  EXPECT_GT(checked, 0) << "no data-sharing pool of this process found";
}

}  // namespace
}  // namespace mapunc::dds
