// The generated IDL types and compile-time facts about them: which TopicDataType
// (PubSubType) serializes each one, and whether it carries a MessageHeader.
#pragma once

#include <cstdint>
#include <type_traits>
#include <utility>

#include "mapunc_camera.h"
#include "mapunc_cameraPubSubTypes.h"
#include "mapunc_common.h"
#include "mapunc_commonPubSubTypes.h"
#include "mapunc_health.h"
#include "mapunc_healthPubSubTypes.h"
#include "mapunc_map.h"
#include "mapunc_mapPubSubTypes.h"
#include "mapunc_prediction.h"
#include "mapunc_predictionPubSubTypes.h"
#include "mapunc_state.h"
#include "mapunc_statePubSubTypes.h"

namespace mapunc::dds {

/// PubSubTypeOf<T>::type is the generated TopicDataType of IDL struct T.
template <class T>
struct PubSubTypeOf;

#define MAPUNC_DDS_PUBSUB(T)                   \
  template <>                                  \
  struct PubSubTypeOf<::mapunc::msg::T> {      \
    using type = ::mapunc::msg::T##PubSubType; \
  };
MAPUNC_DDS_PUBSUB(MessageHeader)
MAPUNC_DDS_PUBSUB(Vector3)
MAPUNC_DDS_PUBSUB(Quaternion)
MAPUNC_DDS_PUBSUB(Pose)
MAPUNC_DDS_PUBSUB(CameraCalibration)
MAPUNC_DDS_PUBSUB(CameraRig)
MAPUNC_DDS_PUBSUB(CameraImage)
MAPUNC_DDS_PUBSUB(EgoState)
MAPUNC_DDS_PUBSUB(TrackedObject)
MAPUNC_DDS_PUBSUB(TrackedObjects)
MAPUNC_DDS_PUBSUB(MapVertex)
MAPUNC_DDS_PUBSUB(MapElement)
MAPUNC_DDS_PUBSUB(ProbVectorMap)
MAPUNC_DDS_PUBSUB(TrajectoryPoint)
MAPUNC_DDS_PUBSUB(TrajectoryMode)
MAPUNC_DDS_PUBSUB(AgentPrediction)
MAPUNC_DDS_PUBSUB(PredictedTrajectories)
MAPUNC_DDS_PUBSUB(RejectionCount)
MAPUNC_DDS_PUBSUB(InputRate)
MAPUNC_DDS_PUBSUB(ServiceHealth)
#undef MAPUNC_DDS_PUBSUB

/// True for message types with a `MessageHeader header` member.
template <class T, class = void>
struct HasHeader : std::false_type {};
template <class T>
struct HasHeader<T, std::void_t<decltype(std::declval<T&>().header().publish_time_ns(int64_t{}))>>
    : std::true_type {};

}  // namespace mapunc::dds
