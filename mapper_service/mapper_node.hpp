// mapunc-mapper's DDS side: readers for the six camera image topics, the
// camera rig, the ego state and the tracks (their boxes are masked:
// mapping/object_mask.hpp); a writer for mapunc/map; health at 1 Hz.
// The loop runs on the caller's thread: it drains what the readers queued,
// decoding every image as it arrives, and maps a synchronised set the moment
// it is complete (CameraSetAssembler: at most one set per 1/rate slot), then
// publishes the map with the stamps of every camera used. It never waits for
// a particular input: a missing or late camera is left out after set_wait
// (health DEGRADED, its ground unobserved and so high b); a corrupt image is
// counted on its topic and skipped.
#pragma once

#include <array>
#include <atomic>
#include <memory>
#include <string>

#include "dds/health_reporter.hpp"
#include "dds/participant.hpp"
#include "mapper_service/camera_set_assembler.hpp"
#include "mapper_service/rig_change.hpp"
#include "mapper_service/service_options.hpp"
#include "mapping/body_tilt.hpp"
#include "mapping/mapper_interface.hpp"

namespace mapunc::mapper_service {

struct NodeCounters {
  uint64_t maps_published = 0;
  uint64_t images_rejected = 0;   // malformed messages or undecodable images
  uint64_t sets_degraded = 0;     // published with fewer cameras or without ego pose
  uint64_t maps_tilt_undone = 0;  // mapped with the body's tilt (from the ego states) undone
};

class MapperNode {
 public:
  /// Creates the participant, readers, writer and health reporter (throws at startup).
  explicit MapperNode(const MapperServiceConfig& config);
  ~MapperNode();

  /// Runs until Stop() or the process is asked to shut down.
  void Run();
  void Stop() { stop_ = true; }
  NodeCounters counters() const;

 private:
  void Drain();
  /// Validates and decodes one image into the assembler; the reason when rejected.
  std::string AddCameraImage(const std::string& channel, msg::CameraImage& m);
  void MapReadySet();
  void LogSynchronisationIfChanged();

  MapperServiceConfig config_;
  std::unique_ptr<dds::Participant> participant_;
  dds::Inbox inbox_;
  std::array<std::unique_ptr<dds::Reader<msg::CameraImage>>, kNumCameras> images_;
  std::unique_ptr<dds::Reader<msg::CameraRig>> rig_;
  std::unique_ptr<dds::Reader<msg::EgoState>> ego_;
  std::unique_ptr<dds::Reader<msg::TrackedObjects>> tracks_;
  TrackedObjects last_tracks_;  // the newest tracks message (object mask)
  std::unique_ptr<dds::Writer<msg::ProbVectorMap>> map_writer_;
  std::unique_ptr<dds::HealthReporter> health_;
  std::unique_ptr<mapping::MapperInterface> mapper_;
  CameraSetAssembler assembler_;
  mapping::BodyTilt body_tilt_;  // the body's tilt against the road, from the ego states
  int64_t last_ego_stamp_ns_ = 0;
  RigGate rig_gate_;
  AssemblerCounters logged_;
  int64_t next_sync_log_ns_ = 0;
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> published_{0}, rejected_{0}, degraded_{0}, tilt_undone_{0};
};

}  // namespace mapunc::mapper_service
