// Malformed samples for each input topic of the services, made from a good
// one: what `mapunc topic pub-bad` sends, what the services' bad-input tests
// and a soak's fault injector use. Each case names the reason key a service
// counts it under (dds/rejection_reason.hpp), so a test can check the count.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "common/bad_samples.hpp"
#include "dds/msg_types.hpp"

namespace mapunc::dds {

/// What a case applies to: the type of its topic.
enum class BadTarget { kCameraImage, kCameraRig, kEgoState, kTrackedObjects, kMap };

struct BadCase {
  const char* name;  // --case value, e.g. "nan"
  BadTarget target;
  const char* reason;  // key it is counted under in health
  const char* what;    // one line for --help
};

/// "camera image case bomb" (test names and logs).
std::ostream& operator<<(std::ostream& os, const BadCase& c);

/// Every case, in --help order.
const std::vector<BadCase>& AllBadCases();
/// The cases for the topic `topic` (registered name); empty if it has none.
std::vector<BadCase> BadCasesForTopic(const std::string& topic);
/// The case called `name` on `topic`; throws std::invalid_argument listing the valid ones.
const BadCase& FindBadCase(const std::string& topic, const std::string& name);
BadTarget TargetOfTopic(const std::string& topic);  // throws std::invalid_argument

// Spoil a good sample in place per `c` (whose target must be the type's).
// `last_stamp_ns` is the stamp of the last good sample of the stream: the
// stamp cases are bad only against it ("stamp_repeat" sends it again,
// "stamp_back" 300 ms before it). Camera cases that rework the JPEG expect a
// good JPEG in `data`. Throws std::invalid_argument for a case of another type.
void Spoil(const BadCase& c, int64_t last_stamp_ns, msg::CameraImage* m);
void Spoil(const BadCase& c, int64_t last_stamp_ns, msg::CameraRig* m);
void Spoil(const BadCase& c, int64_t last_stamp_ns, msg::EgoState* m);
void Spoil(const BadCase& c, int64_t last_stamp_ns, msg::TrackedObjects* m);
void Spoil(const BadCase& c, int64_t last_stamp_ns, msg::ProbVectorMap* m);

/// A soak's corrupt-tracks case (common/bad_samples.hpp) on every object of a
/// tracks message that passed the contract, in place (an empty list gets one
/// zero-filled object). too_many_agents fills it to the IDL bound (1024): the
/// most the wire carries, one more than the predictions can hold with the ego.
void MakeBadTracks(BadTracksCase c, msg::TrackedObjects* tracks);

}  // namespace mapunc::dds
