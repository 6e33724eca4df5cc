// mapunc-bridge: replays a recorded drive (nuScenes v1.0 layout) onto DDS.
// Data flow: tables -> replay plan (images + 10 Hz ticks) -> pacing -> DDS.
#include <chrono>
#include <cstdio>

#include "bridge/bridge_options.hpp"
#include "bridge/dds_sink.hpp"
#include "bridge/fault_control.hpp"
#include "bridge/faulting_sink.hpp"
#include "bridge/replay_runner.hpp"
#include "bridge/start_signal.hpp"
#include "common/log.hpp"
#include "common/sd_notify.hpp"
#include "dds/shutdown.hpp"
#include "drive/nuscenes_drive.hpp"

namespace {
// How long the end of a replay waits for its last samples to be acknowledged.
constexpr double kFlushTimeoutS = 2.0;
// Best-effort readers (every camera reader, a recorder's too) acknowledge nothing, and one
// takes data only from writers it still has matched: when the writers' end, announced on
// discovery's socket, is handled before the last image's fragments in the data socket,
// that image is dropped (twice in the two-host test, both times the replay's very last
// sample). The writers stay this long after the last publication, the acknowledgement wait
// included.
constexpr std::chrono::milliseconds kLastSampleLinger{500};
}  // namespace

int main(int argc, char** argv) {
  using namespace mapunc;
  try {
    const Args args(argc, argv, bridge::BridgeValueFlags(), bridge::BridgeBoolFlags());
    if (args.Help()) {
      std::printf("%s", bridge::BridgeUsage().c_str());
      return 0;
    }
    ConfigReader config = ConfigReader::FromFile(args.Required("config"));
    bridge::BridgeOptions options = bridge::ParseBridgeOptions(config);
    bridge::ApplyBridgeArgs(options, args);
    options.version = bridge::ResolveVersion(options.dataroot, options.version);
    dds::InstallShutdownHandlers();
    if (options.start_on_signal) bridge::InstallStartSignalHandler();

    LOG_INFO("bridge", "loading " << options.dataroot << "/" << options.version);
    const drive::NuScenesDrive drive =
        drive::NuScenesDrive::Load(options.dataroot, options.version);
    bridge::DdsSink dds_sink(options);
    // Faults on request (mapunc soak); without --fault-control it passes all through.
    bridge::FaultControl faults(options.fault_control);
    bridge::FaultingSink sink(dds_sink, faults);
    dds_sink.SetImageTamper([&sink](std::vector<uint8_t>& jpeg) { sink.TamperImage(jpeg); });
    dds_sink.SetTracksTamper([&sink](msg::TrackedObjects& t) { sink.TamperTracks(t); });
    // The runner asks "stop?" between publications: that is where the
    // systemd watchdog is fed (a replay loop that stalls stops feeding it).
    sd::Watchdog watchdog;
    bridge::ReplayRunner runner(options, drive, sink, dds::SleepUnlessShutdown, [&watchdog] {
      watchdog.Feed();
      return dds::ShutdownRequested();
    });
    if (!dds_sink.WaitForSubscribers(options.wait_for_subscribers_s))
      LOG_WARN("bridge", "not every camera topic has a subscriber after "
                             << options.wait_for_subscribers_s << " s; replaying anyway");
    if (options.start_on_signal && !bridge::WaitForStartSignal(options.wait_for_subscribers_s) &&
        !dds::ShutdownRequested())
      LOG_WARN("bridge", "no start signal (SIGUSR1) within " << options.wait_for_subscribers_s
                                                             << " s; replaying anyway");

    sd::NotifyReady();
    const bridge::ReplaySummary summary = runner.Run();
    // The last samples reach every reader before the writers go.
    const auto last_publication = std::chrono::steady_clock::now();
    if (!dds::ShutdownRequested() && !dds_sink.WaitForAcknowledgments(kFlushTimeoutS))
      LOG_WARN("bridge",
               "not every reader acknowledged the last samples within " << kFlushTimeoutS << " s");
    dds::SleepUnlessShutdown(kLastSampleLinger -
                             (std::chrono::steady_clock::now() - last_publication));
    sd::NotifyStopping();
    std::printf("%s", summary.ToText().c_str());
    std::fflush(stdout);
    if (!options.summary_json.empty()) {
      std::string error;
      if (!summary.WriteJson(options.summary_json, &error)) {
        LOG_ERROR("bridge", error);
        return 1;
      }
    }
    return 0;
  } catch (const std::exception& e) {
    return ReportFailure("mapunc-bridge", e);
  }
}
