// The geometric backend: BEV by ground-plane projection of the calibrated
// cameras, classical element extraction, vectorization with the documented b
// model, streaming memory. No learned weights.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "mapping/bev_image.hpp"
#include "mapping/bev_memory.hpp"
#include "mapping/ground_lookup.hpp"
#include "mapping/mapper_interface.hpp"
#include "mapping/road_cut_memory.hpp"
#include "mapping/streaming_memory.hpp"

namespace mapunc::mapping {

class GeometricMapper : public MapperInterface {
 public:
  explicit GeometricMapper(const MapperOptions& options);

  [[nodiscard]] bool Map(const CameraSet& set, VectorMap* map, MapReport* report) override;
  void Reset() override;
  std::string Name() const override { return "geometric"; }

  /// The BEV of the last Map() call (for figures and tests).
  const BevImage& last_bev() const { return last_bev_; }
  /// The lookup used by the last Map() call (nullptr before the first).
  const GroundLookup* last_lookup() const { return last_lookup_; }

 private:
  int RigIndex(const CameraCalibration& calib);
  const GroundLookup& LookupFor(uint32_t available_mask);
  void ForgetLookups();

  MapperOptions opt_;
  BevGrid grid_;
  std::vector<CameraCalibration> rig_;     // by rig index
  std::unique_ptr<GroundLookup> whole_;    // every camera of rig_
  std::unique_ptr<GroundLookup> partial_;  // the cameras of partial_mask_
  uint32_t partial_mask_ = 0;
  StreamingMemory memory_;
  RoadCutMemory cut_memory_;
  BevMemory bev_memory_;
  BevImage last_bev_;
  const GroundLookup* last_lookup_ = nullptr;
};

}  // namespace mapunc::mapping
