#include "mapping/geometric_mapper.hpp"

#include <chrono>
#include <optional>
#include <stdexcept>

#include "mapping/body_registration.hpp"
#include "mapping/evidence_score.hpp"
#include "mapping/exposure_gains.hpp"
#include "mapping/object_mask.hpp"

namespace mapunc::mapping {
namespace {

// A tilt under this moves ground 30 m away by about 3 cm (d^2 / h x tilt, h
// 1.5 m): the BEV is sampled at rest (the warped sampling costs ~1.5 ms a map).
constexpr double kNegligibleTiltRad = 5e-5;

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

bool SameCalibration(const CameraCalibration& a, const CameraCalibration& b) {
  return a.width == b.width && a.height == b.height && a.fx == b.fx && a.fy == b.fy &&
         a.cx == b.cx && a.cy == b.cy &&
         (a.sensor_to_ego.translation - b.sensor_to_ego.translation).norm() < 1e-9 &&
         a.sensor_to_ego.rotation.angularDistance(b.sensor_to_ego.rotation) < 1e-9;
}

}  // namespace

GeometricMapper::GeometricMapper(const MapperOptions& options)
    : opt_(options),
      grid_(BevGrid::Make(options.range_x_m, options.range_y_m, options.bev.cell_size_m)),
      memory_(options.streaming, options.uncertainty, options.range_x_m, options.range_y_m),
      cut_memory_(options.streaming, options.range_x_m, options.range_y_m),
      bev_memory_(options.streaming.bev_decay, options.streaming.bev_seen_weight,
                  options.bev.max_gsd_m) {}

void GeometricMapper::Reset() {
  memory_.Reset();
  cut_memory_.Reset();
  bev_memory_.Reset();
}

void GeometricMapper::ForgetLookups() {
  whole_.reset();
  partial_.reset();
  last_lookup_ = nullptr;
}

int GeometricMapper::RigIndex(const CameraCalibration& calib) {
  for (size_t i = 0; i < rig_.size(); ++i) {
    if (rig_[i].channel != calib.channel) continue;
    if (!SameCalibration(rig_[i], calib)) {
      rig_[i] = calib;  // recalibrated: every lookup is stale
      ForgetLookups();
    }
    return static_cast<int>(i);
  }
  if (rig_.size() >= 32) return -1;
  rig_.push_back(calib);
  ForgetLookups();
  return static_cast<int>(rig_.size()) - 1;
}

const GroundLookup& GeometricMapper::LookupFor(uint32_t mask) {
  // Two lookups of ~6.5 MB each, built once: the whole rig's, and one rebuilt in place for
  // whichever cameras a set lacks. A camera that is gone stays gone for a while, but a
  // stream that (re)starts or a corrupt frame gives a new mask once; a lookup allocated per
  // mask grew the heap by one at every bridge restart in a soak (docs/robustness.md). The
  // partial one is made with the whole rig's, so the memory is taken at the first frame.
  const uint32_t whole_rig = rig_.size() >= 32 ? ~0u : (1u << rig_.size()) - 1u;
  if (!whole_) {
    whole_ = std::make_unique<GroundLookup>(rig_, grid_, opt_.bev, opt_.uncertainty);
    partial_ = std::make_unique<GroundLookup>(*whole_);
    partial_mask_ = whole_rig;
  }
  if (mask == whole_rig) return *whole_;
  if (mask != partial_mask_) {
    std::vector<CameraCalibration> rig = rig_;
    for (size_t i = 0; i < rig.size(); ++i)
      if (!(mask & (1u << i))) rig[i].width = rig[i].height = 0;  // sees nothing
    partial_->Rebuild(rig, grid_, opt_.bev, opt_.uncertainty);
    partial_mask_ = mask;
  }
  return *partial_;
}

bool GeometricMapper::Map(const CameraSet& set, VectorMap* map, MapReport* report) {
  using Clock = std::chrono::steady_clock;
  const auto t_start = Clock::now();
  MapReport local;
  MapReport& rep = report ? *report : local;
  rep = MapReport{};
  rep.cameras_given = static_cast<int>(set.cameras.size());
  // Without the ego's motion the remembered BEV, cuts and elements cannot be
  // moved into this frame: the map is this frame's alone.
  if (!set.has_ego_pose) Reset();
  *map = VectorMap{};
  map->stamp_ns = set.stamp_ns;
  map->ego_pose = set.ego_pose;
  map->range_x_m = opt_.range_x_m;
  map->range_y_m = opt_.range_y_m;
  map->producer = Name();

  // Decode each camera at the working scale.
  auto t0 = Clock::now();
  std::vector<cv::Mat> images;
  std::vector<std::optional<Pose2>> motion;
  uint32_t mask = 0;
  const Pose2 map_inv = set.ego_pose.Inverse();
  for (const CameraFrame& f : set.cameras) {
    if (f.calibration.width <= 0 || f.calibration.height <= 0 || f.calibration.fx <= 0 ||
        f.calibration.fy <= 0) {
      ++rep.cameras_rejected;
      rep.rejected_reasons.push_back(f.calibration.channel + ": invalid calibration");
      continue;
    }
    const int idx = RigIndex(f.calibration);
    if (idx < 0) {
      ++rep.cameras_rejected;
      rep.rejected_reasons.push_back(f.calibration.channel + ": too many cameras");
      continue;
    }
    std::string error;
    cv::Mat gray = DecodeToWorkingScale(f.jpeg, f.image, f.calibration.width, f.calibration.height,
                                        opt_.bev.decode_reduction, &error);
    if (gray.empty()) {
      ++rep.cameras_rejected;
      rep.rejected_reasons.push_back(f.calibration.channel + ": " + error);
      continue;
    }
    if (static_cast<int>(images.size()) <= idx) images.resize(idx + 1);
    images[idx] = gray;
    if (static_cast<int>(motion.size()) <= idx) motion.resize(idx + 1);
    motion[idx] = std::nullopt;
    if (f.has_ego_pose) motion[idx] = map_inv.Compose(f.ego_pose);
    mask |= 1u << idx;
    map->input_stamps_ns.push_back(f.stamp_ns);
    ++rep.cameras_used;
  }
  rep.decode_ms = MsSince(t0);
  if (rep.cameras_used == 0) {
    rep.total_ms = MsSince(t_start);
    return false;
  }
  images.resize(rig_.size());
  motion.resize(rig_.size());

  t0 = Clock::now();
  const GroundLookup& lookup = LookupFor(mask);
  last_lookup_ = &lookup;
  std::vector<double> gains;
  if (opt_.bev.exposure_alignment)
    gains = EstimateExposureGains(lookup, images, opt_.bev.exposure_tolerance,
                                  opt_.bev.max_exposure_gain)
                .gain;
  std::vector<cv::Mat> masks;
  if (opt_.bev.object_mask && !set.tracked_objects.empty()) {
    ObjectMaskOptions mask_options;
    mask_options.margin_m = opt_.bev.object_mask_margin_m;
    mask_options.reach_m = opt_.bev.object_mask_reach_m;
    masks =
        ObjectMasks(lookup, set.tracked_objects, set.ego_pose, mask_options, &rep.objects_masked);
  }
  // The body's rotation on its suspension: found against the remembered ground,
  // or from the ego pose (CameraSet::body_tilt).
  std::vector<Eigen::Matrix3d> warps;
  cv::Mat remembered, known;
  if (opt_.bev.body_registration && opt_.streaming.enabled && opt_.streaming.bev_fusion &&
      bev_memory_.Recall(grid_, set.ego_pose, set.stamp_ns, &remembered, &known)) {
    const BodyEstimate body = EstimateBodyRotation(lookup, images, remembered, known, {});
    if (body.found) warps = BodyWarps(lookup.rig(), body.pitch_rad, body.roll_rad);
    rep.body_pitch_rad = body.pitch_rad;
    rep.body_roll_rad = body.roll_rad;
  }
  // The tilt from the ego pose, unless the registration is in charge (then a
  // frame it cannot register stays at rest, and its reports say only what it found).
  const bool tilt_from_pose = !opt_.bev.body_registration && opt_.bev.pose_tilt_window_s > 0.0;
  const BodyTiltAngles tilt = set.body_tilt.value_or(BodyTiltAngles{});
  if (tilt_from_pose &&
      std::max(std::abs(tilt.pitch_rad), std::abs(tilt.roll_rad)) > kNegligibleTiltRad) {
    warps = BodyWarps(lookup.rig(), tilt.pitch_rad, tilt.roll_rad);
    rep.body_pitch_rad = tilt.pitch_rad;
    rep.body_roll_rad = tilt.roll_rad;
  }
  last_bev_ = SampleBev(lookup, images, motion, gains, masks, warps);
  if (opt_.streaming.enabled && opt_.streaming.bev_fusion)
    last_bev_ = bev_memory_.Fuse(last_bev_, lookup, set.ego_pose, set.stamp_ns);
  rep.observed_fraction = last_bev_.observed_fraction;
  rep.bev_ms = MsSince(t0);

  t0 = Clock::now();
  RoadCutChooser remembered_cuts;
  if (opt_.streaming.enabled && opt_.streaming.piece_cuts)
    remembered_cuts = [&](std::vector<RoadCut> found) {
      return cut_memory_.Update(found, set.ego_pose);
    };
  const std::vector<RawElement> raw =
      ExtractElements(last_bev_, grid_, opt_.extraction, remembered_cuts);
  rep.extract_ms = MsSince(t0);

  t0 = Clock::now();
  std::vector<VectorElement> elements;
  elements.reserve(raw.size());
  // Where the body's tilt could not be read from the ego pose (no history yet,
  // a single frame), the body may be tilted by anything its suspension allows:
  // the rig's pose prior then counts whole, beside what the calibration
  // factors scale (fitted on rigs whose tilt is known: at rest, or undone).
  UncertaintyOptions uncertainty = opt_.uncertainty;
  if (tilt_from_pose && !set.body_tilt) uncertainty.scale_pose_prior = false;
  for (const RawElement& r : raw) {
    if (r.quality < opt_.extraction.min_quality) continue;
    elements.push_back(Vectorize(r, opt_.num_vertices, lookup, last_bev_, uncertainty));
    // The score also says how much of the element was seen (quality: how well).
    elements.back().element.score =
        EvidenceScore(r, opt_.score, opt_.uncertainty.crossing_grown_free_m);
  }
  rep.vectorize_ms = MsSince(t0);

  t0 = Clock::now();
  std::vector<VectorElement> fused = memory_.Fuse(std::move(elements), set.ego_pose);
  map->elements.reserve(fused.size());
  for (auto& e : fused) map->elements.push_back(std::move(e.element));
  rep.fuse_ms = MsSince(t0);
  rep.total_ms = MsSince(t_start);
  return true;
}

std::unique_ptr<MapperInterface> CreateMapper(const MapperOptions& options) {
  if (options.backend == "geometric") return std::make_unique<GeometricMapper>(options);
  throw std::invalid_argument("unknown mapper backend '" + options.backend + "'");
}

}  // namespace mapunc::mapping
