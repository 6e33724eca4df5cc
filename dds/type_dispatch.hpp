// From a registered type's name to its generated C++ type: one list, used by
// everything that handles topics generically (the recorder, `mapunc bag
// play`, the Foxglove viewer).
#pragma once

#include <string>

#include "dds/msg_types.hpp"
#include "dds/participant.hpp"

namespace mapunc::dds {

template <class T>
struct TypeTag {
  using type = T;
};

/// Returns f(TypeTag<T>{}) for the topic type named `type_name` (as in the
/// topic registry); throws DdsError naming it for a type that is not a topic type.
template <class F>
decltype(auto) WithTopicType(const std::string& type_name, F&& f) {
  const std::string& t = type_name;
  if (t == "mapunc::msg::CameraImage") return f(TypeTag<msg::CameraImage>{});
  if (t == "mapunc::msg::CameraRig") return f(TypeTag<msg::CameraRig>{});
  if (t == "mapunc::msg::EgoState") return f(TypeTag<msg::EgoState>{});
  if (t == "mapunc::msg::TrackedObjects") return f(TypeTag<msg::TrackedObjects>{});
  if (t == "mapunc::msg::ProbVectorMap") return f(TypeTag<msg::ProbVectorMap>{});
  if (t == "mapunc::msg::PredictedTrajectories") return f(TypeTag<msg::PredictedTrajectories>{});
  if (t == "mapunc::msg::ServiceHealth") return f(TypeTag<msg::ServiceHealth>{});
  throw DdsError("type '" + t + "' is not a topic type");
}

}  // namespace mapunc::dds
