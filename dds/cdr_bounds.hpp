// The IDL bounds checked on the CDR bytes, before the generated decoder runs.
// Fast CDR 1.0's decoder resizes a sequence to whatever length the bytes
// claim before it reads a single element: a 650-byte map claiming 3 billion
// class names made it allocate 50 GB (found by fuzz/cdr_decode.cpp), so any
// participant could have crashed or starved a service with one sample. The
// check walks the plain CDR layout of each type (idl/*.idl, field by field)
// and refuses a sequence or string beyond its bound or beyond the bytes.
#pragma once

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstddef>
#include <cstdint>

#include "dds/msg_types.hpp"

namespace mapunc::dds {

/// True when `bytes` (encapsulation header included) can be `T` in plain CDR
/// with every sequence and string within its IDL bound and the bytes.
/// Walked for the seven top-level (topic) types; a nested type (decoded on
/// its own only by tests) passes unchecked.
template <class T>
bool CdrWithinBounds(const uint8_t*, size_t) {
  return true;
}
template <>
bool CdrWithinBounds<msg::CameraRig>(const uint8_t* bytes, size_t size);
template <>
bool CdrWithinBounds<msg::CameraImage>(const uint8_t* bytes, size_t size);
template <>
bool CdrWithinBounds<msg::EgoState>(const uint8_t* bytes, size_t size);
template <>
bool CdrWithinBounds<msg::TrackedObjects>(const uint8_t* bytes, size_t size);
template <>
bool CdrWithinBounds<msg::ProbVectorMap>(const uint8_t* bytes, size_t size);
template <>
bool CdrWithinBounds<msg::PredictedTrajectories>(const uint8_t* bytes, size_t size);
template <>
bool CdrWithinBounds<msg::ServiceHealth>(const uint8_t* bytes, size_t size);

/// The generated TopicDataType of T, refusing (as undecodable) bytes that
/// break a bound before its decoder sees them. Readers register this one.
template <class T>
class CheckedPubSubType : public PubSubTypeOf<T>::type {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    if (payload == nullptr || !CdrWithinBounds<T>(payload->data, payload->length)) return false;
    return PubSubTypeOf<T>::type::deserialize(payload, data);
  }
};

}  // namespace mapunc::dds
