// Test helper process: reads the six camera topics for --duration-s and
// prints, per topic, samples received, sequence gaps between the first and
// the last received (lost on the way), and write-to-receive latency p50/p99:
//   camera TOPIC received N gaps G first F last L p50_ms A p99_ms B
#include <algorithm>
#include <array>
#include <cstdio>
#include <exception>
#include <map>
#include <vector>

#include "common/args.hpp"
#include "common/camera_model.hpp"
#include "common/time.hpp"
#include "dds/participant.hpp"
#include "dds/shutdown.hpp"

int main(int argc, char** argv) {
  using namespace mapunc;
  try {
    std::vector<std::string> flags = {"duration-s"};
    flags.insert(flags.end(), dds::kDdsValueFlags.begin(), dds::kDdsValueFlags.end());
    const Args args(argc, argv, flags, {});
    dds::InstallShutdownHandlers();
    dds::DdsOptions opts = dds::LocalDdsOptions();
    dds::ApplyDdsArgs(opts, args);
    dds::Participant participant(opts, "camera_link_probe");
    dds::Inbox inbox;
    std::array<std::unique_ptr<dds::Reader<msg::CameraImage>>, 6> readers;
    for (int c = 0; c < 6; ++c)
      readers[c] = participant.CreateReader<msg::CameraImage>(
          dds::CameraImageTopic(kCameraChannels[c]), &inbox, 4);
    std::printf("probe: ready\n");
    std::fflush(stdout);
    struct Seen {
      std::vector<uint32_t> seq;
      std::vector<double> latency_ms;
    };
    std::array<Seen, 6> seen;
    const int64_t end = MonoNowNs() + static_cast<int64_t>(args.Double("duration-s", 10.0) * 1e9);
    while (MonoNowNs() < end && !dds::ShutdownRequested()) {
      inbox.WaitFor(std::chrono::milliseconds(20));
      for (int c = 0; c < 6; ++c)
        while (auto r = readers[c]->TakeReceived()) {
          seen[c].seq.push_back(r->sample.header().seq());
          seen[c].latency_ms.push_back(
              static_cast<double>(WallNowNs() - r->sample.header().publish_time_ns()) * 1e-6);
        }
    }
    for (int c = 0; c < 6; ++c) {
      auto& s = seen[c];
      std::sort(s.seq.begin(), s.seq.end());
      std::sort(s.latency_ms.begin(), s.latency_ms.end());
      uint64_t gaps = 0;
      for (size_t i = 1; i < s.seq.size(); ++i)
        if (s.seq[i] > s.seq[i - 1] + 1) gaps += s.seq[i] - s.seq[i - 1] - 1;
      auto pct = [&](double p) {
        return s.latency_ms.empty()
                   ? 0.0
                   : s.latency_ms[std::min(s.latency_ms.size() - 1,
                                           static_cast<size_t>(p * (s.latency_ms.size() - 1)))];
      };
      std::printf("camera %s received %zu gaps %llu first %u last %u p50_ms %.2f p99_ms %.2f\n",
                  dds::CameraImageTopic(kCameraChannels[c]).c_str(), s.seq.size(),
                  static_cast<unsigned long long>(gaps), s.seq.empty() ? 0 : s.seq.front(),
                  s.seq.empty() ? 0 : s.seq.back(), pct(0.5), pct(0.99));
    }
    std::fflush(stdout);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "camera_link_probe: %s\n", e.what());
    return 1;
  }
}
