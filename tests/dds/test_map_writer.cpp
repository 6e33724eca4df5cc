// Test helper process: publishes the deterministic test maps on mapunc/map,
// then keeps the writer alive (silent) so readers can observe deadline misses
// and transient-local delivery. Used by tests/dds/two_process_test.cpp.
#include <chrono>
#include <cstdio>
#include <exception>

#include "common/args.hpp"
#include "dds/participant.hpp"
#include "dds/shutdown.hpp"
#include "tests/dds/test_maps.hpp"

int main(int argc, char** argv) {
  using namespace mapunc;
  try {
    std::vector<std::string> flags = {"count", "rate-hz", "wait-readers", "linger-s"};
    flags.insert(flags.end(), dds::kDdsValueFlags.begin(), dds::kDdsValueFlags.end());
    Args args(argc, argv, flags, {});
    if (args.Help()) {
      std::printf(
          "test_map_writer: publishes test maps 0..count-1 on mapunc/map, then stays silent\n"
          "  --count N         maps to publish (default 20)\n"
          "  --rate-hz R       publishing rate (default 10)\n"
          "  --wait-readers N  wait up to 30 s for N matched readers first (default 1)\n"
          "  --linger-s S      keep the writer alive this long afterwards (default 5)\n%s",
          dds::kDdsFlagsHelp);
      return 0;
    }
    dds::InstallShutdownHandlers();
    dds::DdsOptions opts = dds::LocalDdsOptions();
    dds::ApplyDdsArgs(opts, args);
    const int count = args.Int("count", 20);
    const double rate = args.Double("rate-hz", 10.0);
    const int wait_readers = args.Int("wait-readers", 1);
    dds::Participant participant(opts, "test_map_writer");
    auto writer = participant.CreateWriter<msg::ProbVectorMap>(dds::kMapTopic);
    if (wait_readers > 0 &&
        !writer->WaitForMatch(static_cast<size_t>(wait_readers), std::chrono::seconds(30))) {
      std::fprintf(stderr, "test_map_writer: no reader matched within 30 s\n");
      return 3;
    }
    const auto period = std::chrono::nanoseconds(static_cast<int64_t>(1e9 / rate));
    for (int i = 0; i < count && !dds::ShutdownRequested(); ++i) {
      msg::ProbVectorMap m = dds::testing::MakeTestMap(static_cast<uint32_t>(i));
      if (!writer->Write(m)) std::fprintf(stderr, "test_map_writer: write %d failed\n", i);
      if (i + 1 < count) dds::SleepUnlessShutdown(period);
    }
    std::printf("published %d\n", count);
    std::fflush(stdout);
    dds::SleepUnlessShutdown(
        std::chrono::milliseconds(static_cast<int64_t>(1000.0 * args.Double("linger-s", 5.0))));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "test_map_writer: %s\n", e.what());
    return 1;
  }
}
