#include "dds/adapters.hpp"

#include <algorithm>
#include <cmath>
#include <set>

namespace mapunc::dds {
namespace {

// Field paths are built only when a check fails (the happy path of a 256-element
// map at 10 Hz must not format thousands of strings).
#define MAPUNC_REQUIRE(cond, field_expr, what)               \
  do {                                                       \
    if (!(cond)) return Status::Error((field_expr), (what)); \
  } while (0)
#define MAPUNC_RETURN_IF_ERROR(expr) \
  do {                               \
    Status s_ = (expr);              \
    if (!s_.ok()) return s_;         \
  } while (0)

std::string At(const std::string& base, size_t i) { return base + "[" + std::to_string(i) + "]"; }
std::string Sub(const std::string& base, const char* field) {
  return base.empty() ? field : base + "." + field;
}

bool Finite(double v) { return std::isfinite(v); }

Status CheckFinite(double v, const std::string& field) {
  MAPUNC_REQUIRE(!std::isnan(v), field, "is NaN");
  MAPUNC_REQUIRE(Finite(v), field, "is infinite");
  return Status::Ok();
}

Status CheckRange(double v, double lo, double hi, const std::string& field) {
  MAPUNC_RETURN_IF_ERROR(CheckFinite(v, field));
  MAPUNC_REQUIRE(
      v >= lo && v <= hi, field,
      std::to_string(v) + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return Status::Ok();
}

Status CheckCount(size_t n, size_t bound, const std::string& field) {
  MAPUNC_REQUIRE(n <= bound, field,
                 std::to_string(n) + " entries exceed the bound of " + std::to_string(bound));
  return Status::Ok();
}

Status CheckLength(const std::string& s, size_t bound, const std::string& field) {
  MAPUNC_REQUIRE(s.size() <= bound, field,
                 "'" + s + "' is longer than " + std::to_string(bound) + " characters");
  return Status::Ok();
}

Status CheckFrame(const msg::MessageHeader& h, const char* want) {
  MAPUNC_REQUIRE(std::string(h.frame_id().c_str()) == want, "header.frame_id",
                 "'" + std::string(h.frame_id().c_str()) + "' where '" + want + "' is expected");
  return Status::Ok();
}

Status CheckHeader(const msg::MessageHeader& h, const char* frame) {
  MAPUNC_RETURN_IF_ERROR(CheckFrame(h, frame));
  MAPUNC_REQUIRE(h.stamp_ns() >= 0 && h.stamp_ns() <= kMaxStampNs, "header.stamp_ns",
                 std::to_string(h.stamp_ns()) + " is before 1970 or after 2100");
  MAPUNC_RETURN_IF_ERROR(
      CheckCount(h.input_stamps_ns().size(), kMaxInputStamps, "header.input_stamps_ns"));
  return Status::Ok();
}

Status FillHeader(int64_t stamp_ns, const std::vector<int64_t>& inputs, const std::string& producer,
                  const char* frame, msg::MessageHeader* h) {
  MAPUNC_RETURN_IF_ERROR(CheckCount(inputs.size(), kMaxInputStamps, "input_stamps_ns"));
  MAPUNC_RETURN_IF_ERROR(CheckLength(producer, kMaxIdLength, "producer"));
  h->stamp_ns(stamp_ns);
  h->frame_id(frame);
  h->producer(producer);
  h->input_stamps_ns(inputs);
  return Status::Ok();
}

// --- Poses --------------------------------------------------------------------

// Finite and of a size the contracts can mean (kMaxMagnitude): a track at
// x = 1e300 is finite, and its predictions would not be.
Status CheckPlausible(double v, const std::string& field) {
  MAPUNC_RETURN_IF_ERROR(CheckFinite(v, field));
  MAPUNC_REQUIRE(std::abs(v) <= kMaxMagnitude, field,
                 "is implausibly large (" + std::to_string(v) + ")");
  return Status::Ok();
}

Status CheckVector(const msg::Vector3& v, const std::string& field) {
  MAPUNC_RETURN_IF_ERROR(CheckPlausible(v.x(), Sub(field, "x")));
  MAPUNC_RETURN_IF_ERROR(CheckPlausible(v.y(), Sub(field, "y")));
  MAPUNC_RETURN_IF_ERROR(CheckPlausible(v.z(), Sub(field, "z")));
  return Status::Ok();
}

Status PoseFromMsg(const msg::Pose& p, const std::string& field, Pose3* out) {
  MAPUNC_RETURN_IF_ERROR(CheckVector(p.position_m(), Sub(field, "position_m")));
  const auto& q = p.orientation();
  const std::string qf = Sub(field, "orientation");
  MAPUNC_RETURN_IF_ERROR(CheckFinite(q.w(), Sub(qf, "w")));
  MAPUNC_RETURN_IF_ERROR(CheckFinite(q.x(), Sub(qf, "x")));
  MAPUNC_RETURN_IF_ERROR(CheckFinite(q.y(), Sub(qf, "y")));
  MAPUNC_RETURN_IF_ERROR(CheckFinite(q.z(), Sub(qf, "z")));
  const double norm = std::sqrt(q.w() * q.w() + q.x() * q.x() + q.y() * q.y() + q.z() * q.z());
  MAPUNC_REQUIRE(std::abs(norm - 1.0) < 1e-3, qf,
                 "is not a unit quaternion (norm " + std::to_string(norm) + ")");
  out->translation = {p.position_m().x(), p.position_m().y(), p.position_m().z()};
  out->rotation = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized();
  return Status::Ok();
}

Status PoseToMsg(const Pose3& p, const std::string& field, msg::Pose* out) {
  for (int i = 0; i < 3; ++i)
    MAPUNC_RETURN_IF_ERROR(CheckFinite(p.translation[i], At(Sub(field, "translation"), i)));
  const Eigen::Quaterniond& q = p.rotation;
  MAPUNC_REQUIRE(Finite(q.w()) && Finite(q.x()) && Finite(q.y()) && Finite(q.z()),
                 Sub(field, "rotation"), "is not finite");
  MAPUNC_REQUIRE(q.norm() > 1e-9, Sub(field, "rotation"), "is a zero quaternion");
  const Eigen::Quaterniond n = q.normalized();
  out->position_m().x(p.translation.x());
  out->position_m().y(p.translation.y());
  out->position_m().z(p.translation.z());
  out->orientation().w(n.w());
  out->orientation().x(n.x());
  out->orientation().y(n.y());
  out->orientation().z(n.z());
  return Status::Ok();
}

Pose3 FromPose2(const Pose2& p) {
  Pose3 out;
  out.translation = {p.x, p.y, 0.0};
  out.rotation = QuatFromYaw(p.yaw);
  return out;
}

// --- Laplace points (map vertices, trajectory points) ----------------------------

// Plausible (not only finite) on the way in, as on the way out: a map vertex
// at 1.6e19 m was taken in and then made every prediction unpublishable
// (found by fuzz/adapters.cpp).
template <class P>
Status CheckLaplacePoint(const P& p, const std::string& field) {
  MAPUNC_RETURN_IF_ERROR(CheckPlausible(p.x_m(), Sub(field, "x_m")));
  MAPUNC_RETURN_IF_ERROR(CheckPlausible(p.y_m(), Sub(field, "y_m")));
  MAPUNC_RETURN_IF_ERROR(CheckPlausible(p.b_x_m(), Sub(field, "b_x_m")));
  MAPUNC_RETURN_IF_ERROR(CheckPlausible(p.b_y_m(), Sub(field, "b_y_m")));
  MAPUNC_REQUIRE(p.b_x_m() >= 0.0f, Sub(field, "b_x_m"), "is a negative Laplace scale");
  MAPUNC_REQUIRE(p.b_y_m() >= 0.0f, Sub(field, "b_y_m"), "is a negative Laplace scale");
  return Status::Ok();
}

Status CheckLaplaceCore(double x, double y, double bx, double by, const std::string& field) {
  MAPUNC_RETURN_IF_ERROR(CheckPlausible(x, Sub(field, "x")));
  MAPUNC_RETURN_IF_ERROR(CheckPlausible(y, Sub(field, "y")));
  MAPUNC_RETURN_IF_ERROR(CheckPlausible(bx, Sub(field, "b_x")));
  MAPUNC_RETURN_IF_ERROR(CheckPlausible(by, Sub(field, "b_y")));
  MAPUNC_REQUIRE(bx >= 0.0, Sub(field, "b_x"), "is a negative Laplace scale");
  MAPUNC_REQUIRE(by >= 0.0, Sub(field, "b_y"), "is a negative Laplace scale");
  return Status::Ok();
}

Status CheckProbabilitySum(double sum, const std::string& field) {
  MAPUNC_REQUIRE(std::abs(sum - 1.0) <= kProbabilitySumTolerance, field,
                 "probabilities sum to " + std::to_string(sum) + ", not 1");
  return Status::Ok();
}

int MapClassIndex(const std::string& name) {
  for (int c = 0; c < kNumMapClasses; ++c)
    if (name == kMapClassNames[c]) return c;
  return -1;
}

}  // namespace

// --- Map ---------------------------------------------------------------------------

Status ToMsg(const VectorMap& map, bool valid, msg::ProbVectorMap* out) {
  *out = msg::ProbVectorMap();
  MAPUNC_RETURN_IF_ERROR(
      FillHeader(map.stamp_ns, map.input_stamps_ns, map.producer, kEgoFrame, &out->header()));
  MAPUNC_RETURN_IF_ERROR(CheckFinite(map.ego_pose.x, "ego_pose.x"));
  MAPUNC_RETURN_IF_ERROR(CheckFinite(map.ego_pose.y, "ego_pose.y"));
  MAPUNC_RETURN_IF_ERROR(CheckFinite(map.ego_pose.yaw, "ego_pose.yaw"));
  MAPUNC_RETURN_IF_ERROR(PoseToMsg(FromPose2(map.ego_pose), "ego_pose", &out->ego_pose()));
  MAPUNC_RETURN_IF_ERROR(CheckRange(map.range_x_m, 1e-3, 1e4, "range_x_m"));
  MAPUNC_RETURN_IF_ERROR(CheckRange(map.range_y_m, 1e-3, 1e4, "range_y_m"));
  out->range_x_m(static_cast<float>(map.range_x_m));
  out->range_y_m(static_cast<float>(map.range_y_m));
  for (int c = 0; c < kNumMapClasses; ++c) out->class_names().push_back(kMapClassNames[c]);
  MAPUNC_RETURN_IF_ERROR(CheckCount(map.elements.size(), kMaxMapElements, "elements"));
  out->elements().reserve(map.elements.size());
  for (size_t i = 0; i < map.elements.size(); ++i) {
    const MapElement& e = map.elements[i];
    msg::MapElement m;
    m.element_id(e.id);
    double sum = 0.0;
    for (int c = 0; c < kNumMapClasses; ++c) {
      MAPUNC_RETURN_IF_ERROR(
          CheckRange(e.class_probs[c], 0.0, 1.0, At(At("elements", i) + ".class_probs", c)));
      sum += e.class_probs[c];
      m.class_probabilities().push_back(static_cast<float>(e.class_probs[c]));
    }
    MAPUNC_RETURN_IF_ERROR(CheckProbabilitySum(sum, At("elements", i) + ".class_probs"));
    MAPUNC_RETURN_IF_ERROR(CheckRange(e.score, 0.0, 1.0, At("elements", i) + ".score"));
    m.score(static_cast<float>(e.score));
    m.closed(e.closed);
    MAPUNC_RETURN_IF_ERROR(
        CheckCount(e.vertices.size(), kMaxElementVertices, At("elements", i) + ".vertices"));
    m.vertices().reserve(e.vertices.size());
    for (size_t v = 0; v < e.vertices.size(); ++v) {
      const MapVertex& p = e.vertices[v];
      MAPUNC_RETURN_IF_ERROR(
          CheckLaplaceCore(p.x, p.y, p.b_x, p.b_y, At(At("elements", i) + ".vertices", v)));
      msg::MapVertex q;
      q.x_m(static_cast<float>(p.x));
      q.y_m(static_cast<float>(p.y));
      q.b_x_m(static_cast<float>(p.b_x));
      q.b_y_m(static_cast<float>(p.b_y));
      m.vertices().push_back(q);
    }
    out->elements().push_back(std::move(m));
  }
  out->valid(valid);
  return Status::Ok();
}

Status FromMsg(const msg::ProbVectorMap& in, VectorMap* out, bool* valid) {
  MAPUNC_RETURN_IF_ERROR(CheckHeader(in.header(), kEgoFrame));
  VectorMap map;
  map.stamp_ns = in.header().stamp_ns();
  map.input_stamps_ns = in.header().input_stamps_ns();
  map.producer = in.header().producer().c_str();
  Pose3 ego;
  MAPUNC_RETURN_IF_ERROR(PoseFromMsg(in.ego_pose(), "ego_pose", &ego));
  map.ego_pose = ego.Planar();
  MAPUNC_RETURN_IF_ERROR(CheckRange(in.range_x_m(), 1e-3, 1e4, "range_x_m"));
  MAPUNC_RETURN_IF_ERROR(CheckRange(in.range_y_m(), 1e-3, 1e4, "range_y_m"));
  map.range_x_m = in.range_x_m();
  map.range_y_m = in.range_y_m();

  MAPUNC_RETURN_IF_ERROR(CheckCount(in.class_names().size(), kMaxMapClasses, "class_names"));
  std::vector<int> class_index;
  std::set<int> seen;
  for (size_t c = 0; c < in.class_names().size(); ++c) {
    const std::string name = in.class_names()[c].c_str();
    const int idx = MapClassIndex(name);
    MAPUNC_REQUIRE(idx >= 0, At("class_names", c), "unknown map class '" + name + "'");
    MAPUNC_REQUIRE(seen.insert(idx).second, At("class_names", c), "'" + name + "' is listed twice");
    class_index.push_back(idx);
  }

  MAPUNC_RETURN_IF_ERROR(CheckCount(in.elements().size(), kMaxMapElements, "elements"));
  map.elements.reserve(in.elements().size());
  for (size_t i = 0; i < in.elements().size(); ++i) {
    const msg::MapElement& m = in.elements()[i];
    MapElement e;
    e.id = m.element_id();
    MAPUNC_REQUIRE(m.class_probabilities().size() == class_index.size(),
                   At("elements", i) + ".class_probabilities",
                   std::to_string(m.class_probabilities().size()) + " values for " +
                       std::to_string(class_index.size()) + " class_names");
    double sum = 0.0;
    for (size_t c = 0; c < class_index.size(); ++c) {
      const float p = m.class_probabilities()[c];
      MAPUNC_RETURN_IF_ERROR(
          CheckRange(p, 0.0, 1.0, At(At("elements", i) + ".class_probabilities", c)));
      e.class_probs[class_index[c]] = p;
      sum += p;
    }
    MAPUNC_RETURN_IF_ERROR(CheckProbabilitySum(sum, At("elements", i) + ".class_probabilities"));
    MAPUNC_RETURN_IF_ERROR(CheckRange(m.score(), 0.0, 1.0, At("elements", i) + ".score"));
    e.score = m.score();
    e.closed = m.closed();
    MAPUNC_RETURN_IF_ERROR(
        CheckCount(m.vertices().size(), kMaxElementVertices, At("elements", i) + ".vertices"));
    MAPUNC_REQUIRE(m.vertices().size() >= 2, At("elements", i) + ".vertices",
                   "an element needs at least 2 vertices");
    e.vertices.reserve(m.vertices().size());
    for (size_t v = 0; v < m.vertices().size(); ++v) {
      const msg::MapVertex& q = m.vertices()[v];
      MAPUNC_RETURN_IF_ERROR(CheckLaplacePoint(q, At(At("elements", i) + ".vertices", v)));
      e.vertices.push_back({q.x_m(), q.y_m(), q.b_x_m(), q.b_y_m()});
    }
    map.elements.push_back(std::move(e));
  }
  *out = std::move(map);
  if (valid != nullptr) *valid = in.valid();
  return Status::Ok();
}

// --- Cameras -------------------------------------------------------------------------

namespace {

Status CheckIntrinsics(int w, int h, double fx, double fy, double cx, double cy,
                       const std::string& base) {
  MAPUNC_REQUIRE(w > 0 && w <= 100000, Sub(base, "width_px"),
                 std::to_string(w) + " is not a width");
  MAPUNC_REQUIRE(h > 0 && h <= 100000, Sub(base, "height_px"),
                 std::to_string(h) + " is not a height");
  MAPUNC_RETURN_IF_ERROR(CheckFinite(fx, Sub(base, "fx_px")));
  MAPUNC_RETURN_IF_ERROR(CheckFinite(fy, Sub(base, "fy_px")));
  MAPUNC_REQUIRE(fx > 0.0, Sub(base, "fx_px"), "must be positive");
  MAPUNC_REQUIRE(fy > 0.0, Sub(base, "fy_px"), "must be positive");
  MAPUNC_RETURN_IF_ERROR(CheckFinite(cx, Sub(base, "cx_px")));
  MAPUNC_RETURN_IF_ERROR(CheckFinite(cy, Sub(base, "cy_px")));
  const double side = std::max(w, h);
  for (const auto& [f, name] : {std::pair<double, const char*>{fx, "fx_px"}, {fy, "fy_px"}})
    MAPUNC_REQUIRE(f >= side / kMaxFocalRatio && f <= side * kMaxFocalRatio, Sub(base, name),
                   std::to_string(f) + " is no focal length for a " + std::to_string(w) + "x" +
                       std::to_string(h) + " image");
  MAPUNC_REQUIRE(cx >= 0.0 && cx <= w, Sub(base, "cx_px"),
                 std::to_string(cx) + " lies outside the image width " + std::to_string(w));
  MAPUNC_REQUIRE(cy >= 0.0 && cy <= h, Sub(base, "cy_px"),
                 std::to_string(cy) + " lies outside the image height " + std::to_string(h));
  return Status::Ok();
}

Status CalibrationFromMsg(const msg::CameraCalibration& in, const std::string& base,
                          CameraCalibration* out) {
  CameraCalibration c;
  c.channel = in.camera_id().c_str();
  MAPUNC_REQUIRE(!c.channel.empty(), Sub(base, "camera_id"), "is empty");
  MAPUNC_REQUIRE(in.width_px() <= 100000 && in.height_px() <= 100000, Sub(base, "width_px"),
                 "image size out of range");
  c.width = static_cast<int>(in.width_px());
  c.height = static_cast<int>(in.height_px());
  c.fx = in.fx_px();
  c.fy = in.fy_px();
  c.cx = in.cx_px();
  c.cy = in.cy_px();
  MAPUNC_RETURN_IF_ERROR(CheckIntrinsics(c.width, c.height, c.fx, c.fy, c.cx, c.cy, base));
  MAPUNC_RETURN_IF_ERROR(
      PoseFromMsg(in.sensor_to_ego(), Sub(base, "sensor_to_ego"), &c.sensor_to_ego));
  *out = std::move(c);
  return Status::Ok();
}

Status CalibrationToMsg(const CameraCalibration& c, const std::string& base,
                        msg::CameraCalibration* out) {
  MAPUNC_REQUIRE(!c.channel.empty(), Sub(base, "channel"), "is empty");
  MAPUNC_RETURN_IF_ERROR(CheckLength(c.channel, kMaxIdLength, Sub(base, "channel")));
  MAPUNC_RETURN_IF_ERROR(CheckIntrinsics(c.width, c.height, c.fx, c.fy, c.cx, c.cy, base));
  *out = msg::CameraCalibration();
  out->camera_id(c.channel);
  out->width_px(static_cast<uint32_t>(c.width));
  out->height_px(static_cast<uint32_t>(c.height));
  out->fx_px(c.fx);
  out->fy_px(c.fy);
  out->cx_px(c.cx);
  out->cy_px(c.cy);
  return PoseToMsg(c.sensor_to_ego, Sub(base, "sensor_to_ego"), &out->sensor_to_ego());
}

}  // namespace

Status ToMsg(const CameraCalibration& cam, msg::CameraCalibration* out) {
  return CalibrationToMsg(cam, "", out);
}

Status FromMsg(const msg::CameraCalibration& in, CameraCalibration* out) {
  return CalibrationFromMsg(in, "", out);
}

Status ToMsg(const std::vector<CameraCalibration>& rig, int64_t stamp_ns, msg::CameraRig* out) {
  *out = msg::CameraRig();
  MAPUNC_RETURN_IF_ERROR(FillHeader(stamp_ns, {}, "", kEgoFrame, &out->header()));
  MAPUNC_RETURN_IF_ERROR(CheckCount(rig.size(), kMaxCameras, "cameras"));
  std::set<std::string> ids;
  for (size_t i = 0; i < rig.size(); ++i) {
    MAPUNC_REQUIRE(ids.insert(rig[i].channel).second, At("cameras", i) + ".channel",
                   "'" + rig[i].channel + "' appears twice");
    msg::CameraCalibration c;
    MAPUNC_RETURN_IF_ERROR(CalibrationToMsg(rig[i], At("cameras", i), &c));
    out->cameras().push_back(std::move(c));
  }
  return Status::Ok();
}

Status FromMsg(const msg::CameraRig& in, std::vector<CameraCalibration>* out) {
  MAPUNC_RETURN_IF_ERROR(CheckHeader(in.header(), kEgoFrame));
  MAPUNC_RETURN_IF_ERROR(CheckCount(in.cameras().size(), kMaxCameras, "cameras"));
  std::vector<CameraCalibration> rig;
  std::set<std::string> ids;
  for (size_t i = 0; i < in.cameras().size(); ++i) {
    CameraCalibration c;
    MAPUNC_RETURN_IF_ERROR(CalibrationFromMsg(in.cameras()[i], At("cameras", i), &c));
    MAPUNC_REQUIRE(ids.insert(c.channel).second, At("cameras", i) + ".camera_id",
                   "'" + c.channel + "' appears twice");
    rig.push_back(std::move(c));
  }
  *out = std::move(rig);
  return Status::Ok();
}

// --- Ego state and tracks ----------------------------------------------------------------

msg::ObjectClass ToMsg(AgentClass c) {
  switch (c) {
    case AgentClass::kVehicle:
      return msg::OBJECT_VEHICLE;
    case AgentClass::kPedestrian:
      return msg::OBJECT_PEDESTRIAN;
    case AgentClass::kCyclist:
      return msg::OBJECT_CYCLIST;
    case AgentClass::kOther:
      break;
  }
  return msg::OBJECT_OTHER;
}

AgentClass FromMsg(msg::ObjectClass c) {
  switch (c) {
    case msg::OBJECT_VEHICLE:
      return AgentClass::kVehicle;
    case msg::OBJECT_PEDESTRIAN:
      return AgentClass::kPedestrian;
    case msg::OBJECT_CYCLIST:
      return AgentClass::kCyclist;
    default:
      return AgentClass::kOther;
  }
}

namespace {
Status CheckObjectClass(msg::ObjectClass c, const std::string& field) {
  MAPUNC_REQUIRE(static_cast<uint32_t>(c) <= static_cast<uint32_t>(msg::OBJECT_OTHER), field,
                 "unknown object class " + std::to_string(static_cast<uint32_t>(c)));
  return Status::Ok();
}
}  // namespace

Status ToMsg(const EgoState& ego, msg::EgoState* out) {
  *out = msg::EgoState();
  MAPUNC_RETURN_IF_ERROR(FillHeader(ego.stamp_ns, {}, "", kGlobalFrame, &out->header()));
  MAPUNC_RETURN_IF_ERROR(PoseToMsg(ego.pose, "pose", &out->pose_global()));
  MAPUNC_RETURN_IF_ERROR(CheckFinite(ego.vx_mps, "vx_mps"));
  MAPUNC_RETURN_IF_ERROR(CheckFinite(ego.vy_mps, "vy_mps"));
  MAPUNC_RETURN_IF_ERROR(CheckFinite(ego.yaw_rate_rps, "yaw_rate_rps"));
  MAPUNC_RETURN_IF_ERROR(CheckFinite(ego.ax_mps2, "ax_mps2"));
  MAPUNC_RETURN_IF_ERROR(CheckFinite(ego.ay_mps2, "ay_mps2"));
  out->velocity_mps().x(ego.vx_mps);
  out->velocity_mps().y(ego.vy_mps);
  out->yaw_rate_rps(ego.yaw_rate_rps);
  out->acceleration_mps2().x(ego.ax_mps2);
  out->acceleration_mps2().y(ego.ay_mps2);
  return Status::Ok();
}

Status FromMsg(const msg::EgoState& in, EgoState* out) {
  MAPUNC_RETURN_IF_ERROR(CheckHeader(in.header(), kGlobalFrame));
  EgoState e;
  e.stamp_ns = in.header().stamp_ns();
  MAPUNC_RETURN_IF_ERROR(PoseFromMsg(in.pose_global(), "pose_global", &e.pose));
  MAPUNC_RETURN_IF_ERROR(CheckVector(in.velocity_mps(), "velocity_mps"));
  MAPUNC_RETURN_IF_ERROR(CheckFinite(in.yaw_rate_rps(), "yaw_rate_rps"));
  MAPUNC_RETURN_IF_ERROR(CheckVector(in.acceleration_mps2(), "acceleration_mps2"));
  e.vx_mps = in.velocity_mps().x();
  e.vy_mps = in.velocity_mps().y();
  e.yaw_rate_rps = in.yaw_rate_rps();
  e.ax_mps2 = in.acceleration_mps2().x();
  e.ay_mps2 = in.acceleration_mps2().y();
  *out = e;
  return Status::Ok();
}

Status ToMsg(const TrackedObjects& tracks, msg::TrackedObjects* out) {
  *out = msg::TrackedObjects();
  MAPUNC_RETURN_IF_ERROR(FillHeader(tracks.stamp_ns, {}, "", kGlobalFrame, &out->header()));
  MAPUNC_RETURN_IF_ERROR(CheckCount(tracks.agents.size(), kMaxObjects, "agents"));
  out->objects().reserve(tracks.agents.size());
  for (size_t i = 0; i < tracks.agents.size(); ++i) {
    const AgentState& a = tracks.agents[i];
    const std::string base = At("agents", i);
    const std::pair<double, const char*> fields[] = {{a.x_m, "x_m"},       {a.y_m, "y_m"},
                                                     {a.z_m, "z_m"},       {a.yaw_rad, "yaw_rad"},
                                                     {a.vx_mps, "vx_mps"}, {a.vy_mps, "vy_mps"}};
    for (const auto& [v, name] : fields) MAPUNC_RETURN_IF_ERROR(CheckPlausible(v, Sub(base, name)));
    MAPUNC_RETURN_IF_ERROR(CheckRange(a.length_m, 0.0, 1e3, Sub(base, "length_m")));
    MAPUNC_RETURN_IF_ERROR(CheckRange(a.width_m, 0.0, 1e3, Sub(base, "width_m")));
    MAPUNC_RETURN_IF_ERROR(CheckRange(a.height_m, 0.0, 1e3, Sub(base, "height_m")));
    MAPUNC_RETURN_IF_ERROR(CheckRange(a.existence_prob, 0.0, 1.0, Sub(base, "existence_prob")));
    msg::TrackedObject o;
    o.track_id(a.id);
    o.object_class(ToMsg(a.cls));
    o.position_m().x(a.x_m);
    o.position_m().y(a.y_m);
    o.position_m().z(a.z_m);
    o.yaw_rad(a.yaw_rad);
    o.velocity_mps().x(a.vx_mps);
    o.velocity_mps().y(a.vy_mps);
    o.size_m().x(a.length_m);
    o.size_m().y(a.width_m);
    o.size_m().z(a.height_m);
    o.existence_probability(static_cast<float>(a.existence_prob));
    out->objects().push_back(o);
  }
  return Status::Ok();
}

Status FromMsg(const msg::TrackedObjects& in, TrackedObjects* out) {
  MAPUNC_RETURN_IF_ERROR(CheckHeader(in.header(), kGlobalFrame));
  MAPUNC_RETURN_IF_ERROR(CheckCount(in.objects().size(), kMaxObjects, "objects"));
  TrackedObjects t;
  t.stamp_ns = in.header().stamp_ns();
  t.agents.reserve(in.objects().size());
  for (size_t i = 0; i < in.objects().size(); ++i) {
    const msg::TrackedObject& o = in.objects()[i];
    const std::string base = At("objects", i);
    MAPUNC_RETURN_IF_ERROR(CheckObjectClass(o.object_class(), Sub(base, "object_class")));
    MAPUNC_RETURN_IF_ERROR(CheckVector(o.position_m(), Sub(base, "position_m")));
    MAPUNC_RETURN_IF_ERROR(CheckPlausible(o.yaw_rad(), Sub(base, "yaw_rad")));  // as ToMsg
    MAPUNC_RETURN_IF_ERROR(CheckVector(o.velocity_mps(), Sub(base, "velocity_mps")));
    MAPUNC_RETURN_IF_ERROR(CheckRange(o.size_m().x(), 0.0, 1e3, Sub(base, "size_m.x")));
    MAPUNC_RETURN_IF_ERROR(CheckRange(o.size_m().y(), 0.0, 1e3, Sub(base, "size_m.y")));
    MAPUNC_RETURN_IF_ERROR(CheckRange(o.size_m().z(), 0.0, 1e3, Sub(base, "size_m.z")));
    MAPUNC_RETURN_IF_ERROR(
        CheckRange(o.existence_probability(), 0.0, 1.0, Sub(base, "existence_probability")));
    AgentState a;
    a.id = o.track_id();
    a.cls = FromMsg(o.object_class());
    a.x_m = o.position_m().x();
    a.y_m = o.position_m().y();
    a.z_m = o.position_m().z();
    a.yaw_rad = o.yaw_rad();
    a.vx_mps = o.velocity_mps().x();
    a.vy_mps = o.velocity_mps().y();
    a.length_m = o.size_m().x();
    a.width_m = o.size_m().y();
    a.height_m = o.size_m().z();
    a.existence_prob = o.existence_probability();
    t.agents.push_back(a);
  }
  *out = std::move(t);
  return Status::Ok();
}

// --- Predictions ----------------------------------------------------------------------------

namespace {
// The trajectory step, the same bound both ways: a step FromMsg takes in,
// ToMsg must be able to put out (fuzzing found 1 ns accepted and refused).
constexpr int64_t kMinStepNs = 1'000'000;       // 1 ms
constexpr int64_t kMaxStepNs = 10'000'000'000;  // 10 s
}  // namespace

Status ToMsg(const PredictionSet& set, bool map_uncertainty_used, msg::PredictedTrajectories* out) {
  *out = msg::PredictedTrajectories();
  MAPUNC_RETURN_IF_ERROR(FillHeader(set.stamp_ns, {set.map_stamp_ns, set.tracks_stamp_ns}, "",
                                    kGlobalFrame, &out->header()));
  MAPUNC_RETURN_IF_ERROR(CheckRange(set.step_s, kMinStepNs * 1e-9, kMaxStepNs * 1e-9, "step_s"));
  out->step_ns(static_cast<int64_t>(std::llround(set.step_s * 1e9)));
  out->map_used(set.map_stamp_ns != 0);
  out->map_uncertainty_used(map_uncertainty_used && set.map_stamp_ns != 0);
  MAPUNC_RETURN_IF_ERROR(CheckCount(set.agents.size(), kMaxAgents, "agents"));
  out->agents().reserve(set.agents.size());
  for (size_t i = 0; i < set.agents.size(); ++i) {
    const AgentPrediction& a = set.agents[i];
    const std::string base = At("agents", i);
    MAPUNC_RETURN_IF_ERROR(CheckCount(a.modes.size(), kMaxModes, Sub(base, "modes")));
    msg::AgentPrediction m;
    m.track_id(a.agent_id);
    m.object_class(ToMsg(a.cls));
    double sum = 0.0;
    for (size_t k = 0; k < a.modes.size(); ++k) {
      const TrajectoryMode& mode = a.modes[k];
      const std::string mb = At(Sub(base, "modes"), k);
      MAPUNC_RETURN_IF_ERROR(CheckRange(mode.probability, 0.0, 1.0, Sub(mb, "probability")));
      sum += mode.probability;
      MAPUNC_RETURN_IF_ERROR(CheckCount(mode.steps.size(), kMaxTrajectoryPoints, Sub(mb, "steps")));
      msg::TrajectoryMode out_mode;
      out_mode.probability(static_cast<float>(mode.probability));
      out_mode.points().reserve(mode.steps.size());
      for (size_t s = 0; s < mode.steps.size(); ++s) {
        const TrajectoryStep& st = mode.steps[s];
        MAPUNC_RETURN_IF_ERROR(
            CheckLaplaceCore(st.x, st.y, st.b_x, st.b_y, At(Sub(mb, "steps"), s)));
        msg::TrajectoryPoint p;
        p.x_m(static_cast<float>(st.x));
        p.y_m(static_cast<float>(st.y));
        p.b_x_m(static_cast<float>(st.b_x));
        p.b_y_m(static_cast<float>(st.b_y));
        out_mode.points().push_back(p);
      }
      m.modes().push_back(std::move(out_mode));
    }
    if (!a.modes.empty()) MAPUNC_RETURN_IF_ERROR(CheckProbabilitySum(sum, Sub(base, "modes")));
    out->agents().push_back(std::move(m));
  }
  return Status::Ok();
}

Status FromMsg(const msg::PredictedTrajectories& in, PredictionSet* out) {
  MAPUNC_RETURN_IF_ERROR(CheckHeader(in.header(), kGlobalFrame));
  const auto& inputs = in.header().input_stamps_ns();
  MAPUNC_REQUIRE(inputs.size() == 2, "header.input_stamps_ns",
                 std::to_string(inputs.size()) + " stamps where [map, tracks] is expected");
  MAPUNC_REQUIRE(in.step_ns() >= kMinStepNs && in.step_ns() <= kMaxStepNs, "step_ns",
                 std::to_string(in.step_ns()) + " ns is outside [1 ms, 10 s]");
  MAPUNC_REQUIRE(in.map_used() == (inputs[0] != 0), "map_used",
                 "disagrees with the map stamp in header.input_stamps_ns");
  MAPUNC_RETURN_IF_ERROR(CheckCount(in.agents().size(), kMaxAgents, "agents"));
  PredictionSet set;
  set.stamp_ns = in.header().stamp_ns();
  set.map_stamp_ns = inputs[0];
  set.tracks_stamp_ns = inputs[1];
  set.step_s = static_cast<double>(in.step_ns()) * 1e-9;
  set.agents.reserve(in.agents().size());
  for (size_t i = 0; i < in.agents().size(); ++i) {
    const msg::AgentPrediction& m = in.agents()[i];
    const std::string base = At("agents", i);
    MAPUNC_RETURN_IF_ERROR(CheckObjectClass(m.object_class(), Sub(base, "object_class")));
    MAPUNC_RETURN_IF_ERROR(CheckCount(m.modes().size(), kMaxModes, Sub(base, "modes")));
    AgentPrediction a;
    a.agent_id = m.track_id();
    a.cls = FromMsg(m.object_class());
    double sum = 0.0;
    for (size_t k = 0; k < m.modes().size(); ++k) {
      const msg::TrajectoryMode& mode = m.modes()[k];
      const std::string mb = At(Sub(base, "modes"), k);
      MAPUNC_RETURN_IF_ERROR(CheckRange(mode.probability(), 0.0, 1.0, Sub(mb, "probability")));
      sum += mode.probability();
      MAPUNC_RETURN_IF_ERROR(
          CheckCount(mode.points().size(), kMaxTrajectoryPoints, Sub(mb, "points")));
      TrajectoryMode out_mode;
      out_mode.probability = mode.probability();
      out_mode.steps.reserve(mode.points().size());
      for (size_t s = 0; s < mode.points().size(); ++s) {
        const msg::TrajectoryPoint& p = mode.points()[s];
        MAPUNC_RETURN_IF_ERROR(CheckLaplacePoint(p, At(Sub(mb, "points"), s)));
        out_mode.steps.push_back({p.x_m(), p.y_m(), p.b_x_m(), p.b_y_m()});
      }
      a.modes.push_back(std::move(out_mode));
    }
    if (!m.modes().empty()) MAPUNC_RETURN_IF_ERROR(CheckProbabilitySum(sum, Sub(base, "modes")));
    set.agents.push_back(std::move(a));
  }
  *out = std::move(set);
  return Status::Ok();
}

}  // namespace mapunc::dds
