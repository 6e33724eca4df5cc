// Test helper process: the attacker on the bus. Publishes what a real mapunc
// service would, claiming to be the mapper ("mapunc-mapper"):
//   --kind map     a valid map every 100 ms for the tick the wall clock is at
//                  (k = (now - start) / 100 ms, as the test's ticks), stamped
//                  one nanosecond after the real tick stamp, so predictions
//                  that used it are recognisable;
//   --kind health  "mapunc-mapper OK" every 200 ms.
// With the DDS flags it runs unsecured (localhost.xml) or secured with any
// identity (--security DIR --security-identity NAME). Prints "forger: writing"
// once its writer exists; exits 1 (with the reason) when the writer is refused.
// --wait-match-s S first waits up to S seconds for a reader to match: a control
// run that must be delivered then does not depend on how fast the secured
// handshake is on a loaded machine.
#include <chrono>
#include <cstdio>
#include <exception>

#include "common/args.hpp"
#include "common/time.hpp"
#include "dds/adapters.hpp"
#include "dds/participant.hpp"
#include "dds/shutdown.hpp"
#include "tests/prediction/engine_fixtures.hpp"

int main(int argc, char** argv) {
  using namespace mapunc;
  using namespace mapunc::prediction::testing;
  try {
    std::vector<std::string> flags = {"kind", "start-wall-ns", "duration-s", "wait-match-s"};
    flags.insert(flags.end(), dds::kDdsValueFlags.begin(), dds::kDdsValueFlags.end());
    const Args args(argc, argv, flags, {});
    dds::InstallShutdownHandlers();
    dds::DdsOptions opts = dds::LocalDdsOptions();
    dds::ApplyDdsArgs(opts, args);
    const std::string kind = args.Required("kind");
    const int64_t start = std::stoll(args.Get("start-wall-ns", std::to_string(WallNowNs())));
    const double duration_s = args.Double("duration-s", 10.0);
    dds::Participant participant(opts, "mapunc-mapper");
    std::unique_ptr<dds::Writer<msg::ProbVectorMap>> map_writer;
    std::unique_ptr<dds::Writer<msg::ServiceHealth>> health_writer;
    if (kind == "map")
      map_writer = participant.CreateWriter<msg::ProbVectorMap>(dds::kMapTopic);
    else if (kind == "health")
      health_writer = participant.CreateWriter<msg::ServiceHealth>(dds::kHealthTopic);
    else
      throw ArgError("--kind must be map or health");
    const auto wait_match =
        std::chrono::milliseconds(static_cast<int64_t>(args.Double("wait-match-s", 0.0) * 1e3));
    const bool matched = map_writer ? map_writer->WaitForMatch(1, wait_match)
                                    : health_writer->WaitForMatch(1, wait_match);
    if (wait_match.count() > 0 && !matched) std::printf("forger: no reader matched\n");
    std::printf("forger: writing\n");
    std::fflush(stdout);
    const int64_t end = MonoNowNs() + static_cast<int64_t>(duration_s * 1e9);
    uint64_t written = 0;
    while (MonoNowNs() < end && !dds::ShutdownRequested()) {
      if (map_writer) {
        const int k = static_cast<int>((WallNowNs() - start) / kStep);
        VectorMap m = Map(k);
        m.stamp_ns += 1;  // the forgery's mark
        m.producer = "mapunc-mapper";
        msg::ProbVectorMap out;
        if (!dds::ToMsg(m, true, &out).ok()) throw std::runtime_error("map conversion failed");
        written += map_writer->Write(out);
        dds::SleepUnlessShutdown(std::chrono::milliseconds(100));
      } else {
        msg::ServiceHealth h;
        h.header().stamp_ns(WallNowNs());
        h.header().producer("mapunc-mapper");
        h.service("mapunc-mapper");
        h.state(msg::HEALTH_OK);
        written += health_writer->Write(h);
        dds::SleepUnlessShutdown(std::chrono::milliseconds(200));
      }
    }
    std::printf("forger: wrote %llu\n", static_cast<unsigned long long>(written));
    return 0;
  } catch (const std::exception& e) {
    std::printf("forger: refused: %s\n", e.what());
    std::fprintf(stderr, "security_forger: %s\n", e.what());
    return 1;
  }
}
