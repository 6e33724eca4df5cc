// The adapters IDL -> core (dds/adapters.hpp) on decoded samples. Byte 0
// picks the type. What FromMsg accepts, ToMsg must publish again: a service
// that takes a value in must be able to put what it made of it out.
#include <cstddef>
#include <cstdint>

#include "dds/adapters.hpp"
#include "dds/cdr_codec.hpp"
#include "dds/rejection_reason.hpp"
#include "fuzz/fuzz_check.hpp"

namespace {

namespace dds = mapunc::dds;
namespace msg = mapunc::msg;

template <class M, class Core>
void Check(const uint8_t* data, size_t size) {
  M in;
  if (!dds::DeserializeCdr(data, size, in)) return;
  Core core;
  const dds::Status st = dds::FromMsg(in, &core);
  if (!st.ok()) {
    MAPUNC_FUZZ_CHECK(!st.error().empty(), "a refusal names its field");
    (void)dds::RejectionReason(st.error());
    return;
  }
  M out;
  MAPUNC_FUZZ_CHECK(dds::ToMsg(core, &out).ok(), "what FromMsg accepts, ToMsg publishes");
}

void CheckMap(const uint8_t* data, size_t size) {
  msg::ProbVectorMap in;
  if (!dds::DeserializeCdr(data, size, in)) return;
  mapunc::VectorMap core;
  bool valid = false;
  if (!dds::FromMsg(in, &core, &valid).ok()) return;
  msg::ProbVectorMap out;
  const dds::Status st = dds::ToMsg(core, valid, &out);
  if (!st.ok()) std::fprintf(stderr, "%s\n", st.error().c_str());
  MAPUNC_FUZZ_CHECK(st.ok(), "an accepted map publishes again");
}

void CheckPredictions(const uint8_t* data, size_t size) {
  msg::PredictedTrajectories in;
  if (!dds::DeserializeCdr(data, size, in)) return;
  mapunc::PredictionSet core;
  if (!dds::FromMsg(in, &core).ok()) return;
  msg::PredictedTrajectories out;
  const dds::Status st = dds::ToMsg(core, in.map_uncertainty_used(), &out);
  if (!st.ok()) std::fprintf(stderr, "%s\n", st.error().c_str());
  MAPUNC_FUZZ_CHECK(st.ok(), "accepted predictions publish again");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const uint8_t* p = data + 1;
  const size_t n = size - 1;
  switch (data[0] % 5) {
    case 0: {
      msg::CameraRig in;
      if (!dds::DeserializeCdr(p, n, in)) break;
      std::vector<mapunc::CameraCalibration> rig;
      if (!dds::FromMsg(in, &rig).ok()) break;
      msg::CameraRig out;
      MAPUNC_FUZZ_CHECK(dds::ToMsg(rig, in.header().stamp_ns(), &out).ok(),
                        "an accepted rig publishes again");
      break;
    }
    case 1: Check<msg::EgoState, mapunc::EgoState>(p, n); break;
    case 2: Check<msg::TrackedObjects, mapunc::TrackedObjects>(p, n); break;
    case 3: CheckMap(p, n); break;
    default: CheckPredictions(p, n); break;
  }
  return 0;
}
