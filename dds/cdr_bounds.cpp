#include "dds/cdr_bounds.hpp"

#include <cstring>

namespace mapunc::dds {
namespace {

// Plain CDR (XCDR1) as Fast CDR 1.0 writes it: primitives aligned to their
// size from the end of the 4-byte encapsulation header; strings and
// sequences a uint32 length first (strings count their terminating NUL).
class Walker {
 public:
  Walker(const uint8_t* bytes, size_t size) {
    if (bytes == nullptr || size < 4 || bytes[0] != 0 || bytes[1] > 1) return;
    p_ = bytes + 4;
    n_ = size - 4;
    little_ = bytes[1] == 1;
    ok_ = true;
  }
  bool ok() const { return ok_; }

  bool Skip(size_t width, size_t count = 1) {
    if (!Align(width) || count > (n_ - pos_) / width) return Fail();
    pos_ += width * count;
    return true;
  }
  bool Length(uint32_t* v) {
    if (!Align(4) || n_ - pos_ < 4) return Fail();
    uint8_t b[4];
    std::memcpy(b, p_ + pos_, 4);
    *v = little_ ? (b[0] | b[1] << 8 | b[2] << 16 | static_cast<uint32_t>(b[3]) << 24)
                 : (b[3] | b[2] << 8 | b[1] << 16 | static_cast<uint32_t>(b[0]) << 24);
    pos_ += 4;
    return true;
  }
  bool String(size_t bound) {
    uint32_t len = 0;
    if (!Length(&len)) return false;
    if (len > bound + 1 || len > n_ - pos_) return Fail();
    pos_ += len;
    return true;
  }
  /// A sequence of primitives of `width` bytes.
  bool Primitives(size_t width, size_t bound) {
    uint32_t len = 0;
    if (!Length(&len) || len > bound) return Fail();
    return len == 0 || Skip(width, len);
  }
  template <class F>
  bool Sequence(size_t bound, F element) {
    uint32_t len = 0;
    if (!Length(&len) || len > bound || len > n_ - pos_) return Fail();  // >= 1 byte each
    for (uint32_t i = 0; i < len; ++i)
      if (!element(*this)) return Fail();
    return true;
  }

 private:
  bool Align(size_t a) {
    const size_t pad = (a - pos_ % a) % a;
    if (!ok_ || pad > n_ - pos_) return false;
    pos_ += pad;
    return true;
  }
  bool Fail() { return ok_ = false; }

  const uint8_t* p_ = nullptr;
  size_t n_ = 0, pos_ = 0;
  bool little_ = true, ok_ = false;
};

constexpr size_t kId = 32;

bool Header(Walker& w) {
  return w.Skip(8, 2) && w.Skip(4) && w.String(kId) && w.String(kId) && w.Primitives(8, 16);
}
bool Vector3(Walker& w) { return w.Skip(8, 3); }
bool Pose(Walker& w) { return w.Skip(8, 7); }
bool Calibration(Walker& w) { return w.String(kId) && w.Skip(4, 2) && w.Skip(8, 4) && Pose(w); }
bool Object(Walker& w) {
  return w.Skip(4, 2) && Vector3(w) && w.Skip(8) && Vector3(w) && Vector3(w) && w.Skip(4);
}
bool Element(Walker& w) {
  return w.Skip(4) && w.Primitives(4, 8) && w.Skip(4) && w.Skip(1) && w.Sequence(100, [](Walker& v) {
           return v.Skip(4, 4);
         });
}
bool Mode(Walker& w) {
  return w.Skip(4) && w.Sequence(80, [](Walker& v) { return v.Skip(4, 4); });
}
bool Agent(Walker& w) { return w.Skip(4, 2) && w.Sequence(10, Mode); }
bool Input(Walker& w) {
  return w.String(64) && w.Skip(4) && w.Skip(8, 4) &&
         w.Sequence(16, [](Walker& v) { return v.String(kId) && v.Skip(8); });
}

}  // namespace

template <>
bool CdrWithinBounds<msg::CameraRig>(const uint8_t* b, size_t n) {
  Walker w(b, n);
  return w.ok() && Header(w) && w.Sequence(12, Calibration);
}
template <>
bool CdrWithinBounds<msg::CameraImage>(const uint8_t* b, size_t n) {
  Walker w(b, n);
  return w.ok() && Header(w) && w.String(kId) && w.String(16) && w.Skip(4, 2) &&
         w.Primitives(1, 4320000);
}
template <>
bool CdrWithinBounds<msg::EgoState>(const uint8_t* b, size_t n) {
  Walker w(b, n);
  return w.ok() && Header(w) && Pose(w) && Vector3(w) && w.Skip(8) && Vector3(w);
}
template <>
bool CdrWithinBounds<msg::TrackedObjects>(const uint8_t* b, size_t n) {
  Walker w(b, n);
  return w.ok() && Header(w) && w.Sequence(1024, Object);
}
template <>
bool CdrWithinBounds<msg::ProbVectorMap>(const uint8_t* b, size_t n) {
  Walker w(b, n);
  return w.ok() && Header(w) && Pose(w) && w.Skip(4, 2) &&
         w.Sequence(8, [](Walker& v) { return v.String(kId); }) && w.Sequence(256, Element) &&
         w.Skip(1);
}
template <>
bool CdrWithinBounds<msg::PredictedTrajectories>(const uint8_t* b, size_t n) {
  Walker w(b, n);
  return w.ok() && Header(w) && w.Skip(8) && w.Skip(1, 2) && w.Sequence(1024, Agent);
}
template <>
bool CdrWithinBounds<msg::ServiceHealth>(const uint8_t* b, size_t n) {
  Walker w(b, n);
  return w.ok() && Header(w) && w.String(kId) && w.Skip(4) && w.Sequence(16, Input) &&
         w.Skip(8, 2) && w.Skip(4, 2) && w.String(256);
}

}  // namespace mapunc::dds
