// The core VectorMap as the mapunc/map message (ProbVectorMap), shared by the
// service and `mapunc map` so both write identical bytes.
#pragma once

#include <string>

#include "common/map_types.hpp"
#include "dds/msg_types.hpp"

namespace mapunc::mapper_service {

inline msg::ProbVectorMap MapToMessage(const VectorMap& map, bool valid,
                                       const std::string& producer) {
  msg::ProbVectorMap m;
  m.header().stamp_ns(map.stamp_ns);
  m.header().frame_id("ego");
  m.header().producer(producer);
  std::vector<int64_t> stamps = map.input_stamps_ns;
  if (stamps.size() > 16) stamps.resize(16);
  m.header().input_stamps_ns(stamps);
  m.ego_pose().position_m().x(map.ego_pose.x);
  m.ego_pose().position_m().y(map.ego_pose.y);
  m.ego_pose().position_m().z(0.0);
  const Eigen::Quaterniond q = QuatFromYaw(map.ego_pose.yaw);
  m.ego_pose().orientation().w(q.w());
  m.ego_pose().orientation().x(q.x());
  m.ego_pose().orientation().y(q.y());
  m.ego_pose().orientation().z(q.z());
  m.range_x_m(static_cast<float>(map.range_x_m));
  m.range_y_m(static_cast<float>(map.range_y_m));
  for (int c = 0; c < kNumMapClasses; ++c) m.class_names().emplace_back(kMapClassNames[c]);
  for (const MapElement& e : map.elements) {
    if (m.elements().size() >= 256) break;
    msg::MapElement me;
    me.element_id(e.id);
    std::vector<float> probs(e.class_probs.begin(), e.class_probs.end());
    me.class_probabilities(probs);
    me.score(static_cast<float>(e.score));
    me.closed(e.closed);
    for (const MapVertex& v : e.vertices) {
      if (me.vertices().size() >= 100) break;
      msg::MapVertex mv;
      mv.x_m(static_cast<float>(v.x));
      mv.y_m(static_cast<float>(v.y));
      mv.b_x_m(static_cast<float>(v.b_x));
      mv.b_y_m(static_cast<float>(v.b_y));
      me.vertices().push_back(mv);
    }
    m.elements().push_back(std::move(me));
  }
  m.valid(valid);
  return m;
}

}  // namespace mapunc::mapper_service
