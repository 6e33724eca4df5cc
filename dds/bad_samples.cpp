#include "dds/bad_samples.hpp"

#include <limits>
#include <ostream>
#include <stdexcept>

#include "dds/adapters.hpp"
#include "dds/topic_registry.hpp"

namespace mapunc::dds {
namespace {

using T = BadTarget;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int64_t kYear2200Ns = 7'258'118'400'000'000'000LL;
constexpr int64_t kBeforeEpochNs = -1'000'000'000LL;
constexpr int64_t kStampBackNs = 300'000'000LL;  // late, not a restart (< 1 s)

const char* TargetName(BadTarget t) {
  switch (t) {
    case T::kCameraImage:
      return "camera image";
    case T::kCameraRig:
      return "camera rig";
    case T::kEgoState:
      return "ego state";
    case T::kTrackedObjects:
      return "tracks";
    case T::kMap:
      break;
  }
  return "map";
}

[[noreturn]] void WrongType(const BadCase& c, BadTarget t) {
  throw std::invalid_argument(std::string("case '") + c.name + "' is for a " +
                              TargetName(c.target) + ", not a " + TargetName(t));
}

void Check(const BadCase& c, BadTarget t) {
  if (c.target != t) WrongType(c, t);
}

bool Is(const BadCase& c, const char* name) { return std::string(c.name) == name; }

// The stamp cases shared by every type with a header; true if `c` was one.
bool SpoilStamp(const BadCase& c, int64_t last_stamp_ns, msg::MessageHeader* h) {
  if (Is(c, "stamp_future")) {
    h->stamp_ns(kYear2200Ns);
  } else if (Is(c, "stamp_past")) {
    h->stamp_ns(kBeforeEpochNs);
  } else if (Is(c, "stamp_repeat")) {
    h->stamp_ns(last_stamp_ns);
  } else if (Is(c, "stamp_back")) {
    h->stamp_ns(last_stamp_ns - kStampBackNs);
  } else if (Is(c, "wrong_frame")) {
    h->frame_id(h->frame_id() == std::string("global") ? "ego" : "global");
  } else {
    return false;
  }
  return true;
}

}  // namespace

const std::vector<BadCase>& AllBadCases() {
  static const std::vector<BadCase> kCases = {
      // Camera images (mapper).
      {"not_jpeg", T::kCameraImage, "not_jpeg", "20000 bytes that are not a JPEG"},
      {"empty", T::kCameraImage, "not_jpeg", "an empty payload"},
      {"bomb", T::kCameraImage, "jpeg_size",
       "a JPEG whose header claims 30000x30000 (decompression bomb)"},
      {"wrong_size", T::kCameraImage, "jpeg_size",
       "a JPEG whose header says half the calibrated size"},
      {"truncated", T::kCameraImage, "corrupt_jpeg", "a JPEG cut after half its bytes"},
      {"corrupt_middle", T::kCameraImage, "corrupt_jpeg",
       "a JPEG with scrambled scan data, markers intact"},
      {"bgr8_size", T::kCameraImage, "jpeg_size", "a bgr8 frame of a third of the calibrated size"},
      {"bad_encoding", T::kCameraImage, "bad_encoding", "encoding \"png\""},
      {"wrong_camera", T::kCameraImage, "wrong_camera", "camera_id of another channel"},
      {"stamp_future", T::kCameraImage, "stamp_implausible", "stamped in the year 2200"},
      {"stamp_past", T::kCameraImage, "stamp_implausible", "stamped before 1970"},
      {"stamp_repeat", T::kCameraImage, "stamp_order", "the last frame's stamp again"},
      {"stamp_back", T::kCameraImage, "stamp_order", "stamped 300 ms before the last frame"},
      // Camera rig (mapper).
      {"nan", T::kCameraRig, "non_finite", "a focal length that is NaN"},
      {"impossible", T::kCameraRig, "bad_intrinsics", "a focal length of 0.001 px"},
      {"principal_point", T::kCameraRig, "bad_intrinsics", "a principal point outside the image"},
      {"halved", T::kCameraRig, "rig_changed", "every focal length halved"},
      {"duplicate", T::kCameraRig, "duplicate_id", "one camera listed twice"},
      {"too_many", T::kCameraRig, "over_bound", "13 cameras (the bound is 12)"},
      {"wrong_frame", T::kCameraRig, "wrong_frame", "frame_id \"global\""},
      // Ego state (mapper and predictor).
      {"nan", T::kEgoState, "non_finite", "position x NaN"},
      {"inf", T::kEgoState, "non_finite", "velocity x infinite"},
      {"huge", T::kEgoState, "implausible", "position x 1e300 (finite)"},
      {"bad_quaternion", T::kEgoState, "out_of_range", "an orientation of norm 2"},
      {"wrong_frame", T::kEgoState, "wrong_frame", "frame_id \"ego\""},
      {"stamp_future", T::kEgoState, "stamp_implausible", "stamped in the year 2200"},
      {"stamp_past", T::kEgoState, "stamp_implausible", "stamped before 1970"},
      {"stamp_repeat", T::kEgoState, "stamp_order", "the last state's stamp again"},
      {"stamp_back", T::kEgoState, "stamp_order", "stamped 300 ms before the last state"},
      // Tracks (predictor).
      {"nan", T::kTrackedObjects, "non_finite", "an object at x NaN"},
      {"inf", T::kTrackedObjects, "non_finite", "an object moving at infinite speed"},
      {"huge", T::kTrackedObjects, "implausible", "an object at x = 1e300 (finite)"},
      {"unknown_class", T::kTrackedObjects, "unknown_enum", "object_class 7"},
      {"negative_size", T::kTrackedObjects, "out_of_range", "an object -1 m long"},
      {"bad_probability", T::kTrackedObjects, "out_of_range", "existence probability 1.5"},
      {"too_many", T::kTrackedObjects, "over_bound", "1025 objects (the bound is 1024)"},
      {"wrong_frame", T::kTrackedObjects, "wrong_frame", "frame_id \"ego\""},
      {"stamp_future", T::kTrackedObjects, "stamp_implausible", "stamped in the year 2200"},
      {"stamp_past", T::kTrackedObjects, "stamp_implausible", "stamped before 1970"},
      {"stamp_repeat", T::kTrackedObjects, "stamp_order", "the last message's stamp again"},
      {"stamp_back", T::kTrackedObjects, "stamp_order", "stamped 300 ms before the last one"},
      // Maps (predictor).
      {"nan", T::kMap, "non_finite", "a vertex at x NaN"},
      {"negative_scale", T::kMap, "out_of_range", "a Laplace scale of -1 m"},
      {"unknown_class", T::kMap, "unknown_enum", "a class named \"lane\""},
      {"too_few_vertices", T::kMap, "bad_length", "an element of one vertex"},
      {"too_many_vertices", T::kMap, "over_bound", "an element of 101 vertices (bound 100)"},
      {"bad_probabilities", T::kMap, "out_of_range", "class probabilities summing to 0.5"},
      {"wrong_frame", T::kMap, "wrong_frame", "frame_id \"global\""},
      {"stamp_future", T::kMap, "stamp_implausible", "stamped in the year 2200"},
      {"stamp_past", T::kMap, "stamp_implausible", "stamped before 1970"},
  };
  return kCases;
}

BadTarget TargetOfTopic(const std::string& topic) {
  if (topic.rfind("mapunc/camera/", 0) == 0) return T::kCameraImage;
  if (topic == kCameraRigTopic) return T::kCameraRig;
  if (topic == kEgoStateTopic) return T::kEgoState;
  if (topic == kTracksTopic) return T::kTrackedObjects;
  if (topic == kMapTopic) return T::kMap;
  throw std::invalid_argument("no bad-input cases for topic '" + topic +
                              "' (camera images, camera_rig, ego_state, tracks, map)");
}

std::vector<BadCase> BadCasesForTopic(const std::string& topic) {
  const BadTarget t = TargetOfTopic(topic);
  std::vector<BadCase> out;
  for (const auto& c : AllBadCases())
    if (c.target == t) out.push_back(c);
  return out;
}

const BadCase& FindBadCase(const std::string& topic, const std::string& name) {
  const BadTarget t = TargetOfTopic(topic);
  std::string names;
  for (const auto& c : AllBadCases()) {
    if (c.target != t) continue;
    if (name == c.name) return c;
    names += (names.empty() ? "" : ", ") + std::string(c.name);
  }
  throw std::invalid_argument("no case '" + name + "' for " + topic + " (" + names + ")");
}

void Spoil(const BadCase& c, int64_t last_stamp_ns, msg::CameraImage* m) {
  Check(c, T::kCameraImage);
  if (SpoilStamp(c, last_stamp_ns, &m->header())) return;
  std::vector<uint8_t>& d = m->data();
  if (Is(c, "not_jpeg")) {
    m->encoding("jpeg");
    MakeBadJpeg(BadImageCase::kNotJpeg, d);
  } else if (Is(c, "empty")) {
    m->encoding("jpeg");
    d.clear();
  } else if (Is(c, "bomb")) {
    if (!MakeBadJpeg(BadImageCase::kHugeHeader, d))
      throw std::invalid_argument("bomb: the good sample is not a baseline JPEG");
  } else if (Is(c, "wrong_size")) {
    if (!ClaimJpegFrameSize(d, static_cast<int>(m->width_px() / 2),
                            static_cast<int>(m->height_px() / 2)))
      throw std::invalid_argument("wrong_size: the good sample is not a baseline JPEG");
  } else if (Is(c, "truncated")) {
    MakeBadJpeg(BadImageCase::kTruncated, d);
  } else if (Is(c, "corrupt_middle")) {
    if (!MakeBadJpeg(BadImageCase::kCorruptMiddle, d))
      throw std::invalid_argument("corrupt_middle: the good sample has no scan");
  } else if (Is(c, "bgr8_size")) {
    m->encoding("bgr8");
    // A third: neither the calibrated size nor a decode reduction of it.
    m->width_px(m->width_px() / 3);
    m->height_px(m->height_px() / 3);
    d.assign(static_cast<size_t>(m->width_px()) * m->height_px() * 3, 128);
  } else if (Is(c, "bad_encoding")) {
    m->encoding("png");
  } else if (Is(c, "wrong_camera")) {
    m->camera_id(std::string(m->camera_id().c_str()) == "CAM_BACK" ? "CAM_FRONT" : "CAM_BACK");
  } else {
    WrongType(c, T::kCameraImage);
  }
}

void Spoil(const BadCase& c, int64_t last_stamp_ns, msg::CameraRig* m) {
  Check(c, T::kCameraRig);
  if (SpoilStamp(c, last_stamp_ns, &m->header())) return;
  auto& cams = m->cameras();
  if (cams.empty()) throw std::invalid_argument("the good rig has no camera");
  if (Is(c, "nan")) {
    cams[0].fx_px(kNaN);
  } else if (Is(c, "impossible")) {
    cams[0].fx_px(1e-3);
  } else if (Is(c, "principal_point")) {
    cams[0].cx_px(-5.0 * cams[0].width_px());
  } else if (Is(c, "halved")) {
    for (auto& cam : cams) {
      cam.fx_px(cam.fx_px() / 2);
      cam.fy_px(cam.fy_px() / 2);
    }
  } else if (Is(c, "duplicate")) {
    if (cams.size() < 2) cams.push_back(cams[0]);
    cams[1].camera_id(cams[0].camera_id());
  } else if (Is(c, "too_many")) {
    while (cams.size() <= 12) {
      msg::CameraCalibration extra = cams[0];
      extra.camera_id("EXTRA_" + std::to_string(cams.size()));
      cams.push_back(extra);
    }
  } else {
    WrongType(c, T::kCameraRig);
  }
}

void Spoil(const BadCase& c, int64_t last_stamp_ns, msg::EgoState* m) {
  Check(c, T::kEgoState);
  if (SpoilStamp(c, last_stamp_ns, &m->header())) return;
  if (Is(c, "nan")) {
    m->pose_global().position_m().x(kNaN);
  } else if (Is(c, "inf")) {
    m->velocity_mps().x(kInf);
  } else if (Is(c, "huge")) {
    m->pose_global().position_m().x(1e300);
  } else if (Is(c, "bad_quaternion")) {
    m->pose_global().orientation().w(2.0);
    m->pose_global().orientation().x(0.0);
    m->pose_global().orientation().y(0.0);
    m->pose_global().orientation().z(0.0);
  } else {
    WrongType(c, T::kEgoState);
  }
}

void Spoil(const BadCase& c, int64_t last_stamp_ns, msg::TrackedObjects* m) {
  Check(c, T::kTrackedObjects);
  if (SpoilStamp(c, last_stamp_ns, &m->header())) return;
  auto& objs = m->objects();
  if (objs.empty()) objs.emplace_back();  // zero-filled: a valid object to spoil
  msg::TrackedObject& o = objs[0];
  if (Is(c, "nan")) {
    o.position_m().x(kNaN);
  } else if (Is(c, "inf")) {
    o.velocity_mps().x(kInf);
  } else if (Is(c, "huge")) {
    o.position_m().x(1e300);
  } else if (Is(c, "unknown_class")) {
    o.object_class(static_cast<msg::ObjectClass>(7));
  } else if (Is(c, "negative_size")) {
    o.size_m().x(-1.0);
  } else if (Is(c, "bad_probability")) {
    o.existence_probability(1.5f);
  } else if (Is(c, "too_many")) {
    const msg::TrackedObject first = o;
    while (objs.size() <= 1024) {
      objs.push_back(first);
      objs.back().track_id(static_cast<uint32_t>(100000 + objs.size()));
      objs.back().position_m().y(first.position_m().y() + 0.01 * objs.size());
    }
  } else {
    WrongType(c, T::kTrackedObjects);
  }
}

void Spoil(const BadCase& c, int64_t last_stamp_ns, msg::ProbVectorMap* m) {
  Check(c, T::kMap);
  if (Is(c, "stamp_repeat") || Is(c, "stamp_back")) WrongType(c, T::kMap);
  if (SpoilStamp(c, last_stamp_ns, &m->header())) return;
  auto& els = m->elements();
  if (els.empty() || els[0].vertices().empty())
    throw std::invalid_argument("the good map has no element with vertices");
  msg::MapElement& e = els[0];
  if (Is(c, "nan")) {
    e.vertices()[0].x_m(std::numeric_limits<float>::quiet_NaN());
  } else if (Is(c, "negative_scale")) {
    e.vertices()[0].b_x_m(-1.0f);
  } else if (Is(c, "unknown_class")) {
    if (m->class_names().empty()) throw std::invalid_argument("the good map has no class names");
    m->class_names()[0] = "lane";
  } else if (Is(c, "too_few_vertices")) {
    e.vertices().resize(1);
  } else if (Is(c, "too_many_vertices")) {
    while (e.vertices().size() <= 100) e.vertices().push_back(e.vertices().back());
  } else if (Is(c, "bad_probabilities")) {
    for (auto& p : e.class_probabilities()) p *= 0.5f;
  } else {
    WrongType(c, T::kMap);
  }
}

std::ostream& operator<<(std::ostream& os, const BadCase& c) {
  return os << TargetName(c.target) << " case " << c.name;
}

void MakeBadTracks(BadTracksCase c, msg::TrackedObjects* tracks) {
  auto& objs = tracks->objects();
  if (objs.empty()) objs.emplace_back();
  switch (c) {
    case BadTracksCase::kNanPosition:
      for (auto& o : objs) o.position_m().x(kNaN);
      break;
    case BadTracksCase::kInfVelocity:
      for (auto& o : objs) o.velocity_mps().x(kInf);
      break;
    case BadTracksCase::kHugePosition:
      for (auto& o : objs) o.position_m().x(1e300);
      break;
    case BadTracksCase::kTooManyAgents: {
      const msg::TrackedObject first = objs.front();
      while (objs.size() < kMaxObjects) {
        objs.push_back(first);
        objs.back().track_id(static_cast<uint32_t>(100000 + objs.size()));
        objs.back().position_m().y(first.position_m().y() + 0.01 * objs.size());
      }
      break;
    }
  }
}

}  // namespace mapunc::dds
