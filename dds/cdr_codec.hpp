// Plain CDR bytes of an IDL sample, exactly as Fast DDS puts them on the wire
// and rosbag2 stores them: a 4-byte encapsulation header (00 01 00 00 = CDR
// little endian) followed by the XCDR1 body. Uses the generated PubSubType, so
// the bytes are those every DDS vendor reading the @final type expects.
#pragma once

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <vector>

#include "dds/cdr_bounds.hpp"
#include "dds/msg_types.hpp"

namespace mapunc::dds {

/// Serialized sample with encapsulation header; empty only if serialization
/// failed (it cannot for a sample within its IDL bounds).
template <class T>
std::vector<uint8_t> SerializeCdr(const T& sample) {
  typename PubSubTypeOf<T>::type type;
  void* data = const_cast<T*>(&sample);  // the generated API is not const-correct
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(data)());
  if (!type.serialize(data, &payload)) return {};
  return std::vector<uint8_t>(payload.data, payload.data + payload.length);
}

/// Parses bytes made by SerializeCdr (or read off the wire / from a bag) into
/// `out`. False for truncated or malformed input; never throws.
template <class T>
[[nodiscard]] bool DeserializeCdr(const uint8_t* bytes, size_t size, T& out) {
  if (bytes == nullptr || size < 4 || size > UINT32_MAX) return false;
  // Only plain CDR (big or little endian) is a valid encoding of a @final type.
  if (bytes[0] != 0x00 || bytes[1] > 0x01) return false;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(size));
  std::copy(bytes, bytes + size, payload.data);
  payload.length = static_cast<uint32_t>(size);
  CheckedPubSubType<T> type;  // the IDL bounds first (dds/cdr_bounds.hpp)
  try {
    return type.deserialize(&payload, &out);
  } catch (...) {  // Fast CDR throws on bad lengths/values; the caller counts and skips
    return false;
  }
}

template <class T>
[[nodiscard]] bool DeserializeCdr(const std::vector<uint8_t>& bytes, T& out) {
  return DeserializeCdr(bytes.data(), bytes.size(), out);
}

/// Largest serialized size of T (IDL bounds reached), with encapsulation.
template <class T>
uint32_t MaxCdrSize() {
  typename PubSubTypeOf<T>::type type;
  return type.m_typeSize;
}

}  // namespace mapunc::dds
