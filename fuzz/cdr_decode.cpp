// The CDR decoders of every top-level IDL type (what a reader does with bytes
// off the wire or out of a bag). Byte 0 picks the type, the rest is the
// payload. A decoded sample must serialize again, and its bytes decode to a
// sample that serializes to the same bytes (bytes, not ==: a NaN field is
// itself on the wire but not equal to itself).
#include <cstddef>
#include <cstdint>

#include "dds/cdr_codec.hpp"
#include "fuzz/fuzz_check.hpp"

namespace {

template <class T>
void RoundTrip(const uint8_t* data, size_t size) {
  T sample;
  if (!mapunc::dds::DeserializeCdr(data, size, sample)) return;
  const std::vector<uint8_t> again = mapunc::dds::SerializeCdr(sample);
  MAPUNC_FUZZ_CHECK(!again.empty(), "a decoded sample serializes");
  T back;
  MAPUNC_FUZZ_CHECK(mapunc::dds::DeserializeCdr(again, back), "its bytes decode");
  MAPUNC_FUZZ_CHECK(mapunc::dds::SerializeCdr(back) == again, "to the same sample");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  namespace msg = mapunc::msg;
  const uint8_t* p = data + 1;
  const size_t n = size - 1;
  switch (data[0] % 7) {
    case 0: RoundTrip<msg::CameraRig>(p, n); break;
    case 1: RoundTrip<msg::CameraImage>(p, n); break;
    case 2: RoundTrip<msg::EgoState>(p, n); break;
    case 3: RoundTrip<msg::TrackedObjects>(p, n); break;
    case 4: RoundTrip<msg::ProbVectorMap>(p, n); break;
    case 5: RoundTrip<msg::PredictedTrajectories>(p, n); break;
    default: RoundTrip<msg::ServiceHealth>(p, n); break;
  }
  return 0;
}
