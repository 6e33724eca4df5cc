// Decides what a stream's stamps mean when they stop moving forward by one
// step: a small step back is a late message (dropped), a large step back is
// the source starting again (a restarted or looped replay: start afresh), and
// a large step ahead is implausible (dropped) unless the stream keeps to the
// new time for `confirm` messages, then it is the source's new timeline.
#pragma once

#include <cstdint>
#include <optional>

namespace mapunc::prediction {

struct StampGuardOptions {
  int64_t max_back_ns{};   // further back than this: the stream started again
  int64_t max_ahead_ns{};  // further ahead than this: implausible
  int confirm{};           // messages on a new timeline before it is believed
};

enum class StampVerdict {
  kAccept,    // in order
  kRestart,   // a new timeline: forget what came before, then use it
  kLate,      // slightly out of order: drop
  kFarAhead,  // implausibly far ahead: drop (counted)
};

class StampGuard {
 public:
  explicit StampGuard(const StampGuardOptions& options) : options_(options) {}

  StampVerdict Check(int64_t stamp_ns) {
    if (!last_) return Accept(stamp_ns);
    const int64_t d = stamp_ns - *last_;
    if (d < -options_.max_back_ns) return Restart(stamp_ns);
    if (d <= 0) return StampVerdict::kLate;
    if (d <= options_.max_ahead_ns) return Accept(stamp_ns);
    // Far ahead: a glitch, or a new timeline if it persists.
    if (candidate_ && stamp_ns >= *candidate_ && stamp_ns - *candidate_ <= options_.max_ahead_ns)
      ++candidate_count_;
    else
      candidate_count_ = 1;
    candidate_ = stamp_ns;
    if (candidate_count_ >= options_.confirm) return Restart(stamp_ns);
    return StampVerdict::kFarAhead;
  }
  void Reset() { *this = StampGuard(options_); }

 private:
  StampVerdict Accept(int64_t stamp_ns) {
    last_ = stamp_ns;
    candidate_.reset();
    candidate_count_ = 0;
    return StampVerdict::kAccept;
  }
  StampVerdict Restart(int64_t stamp_ns) {
    Accept(stamp_ns);
    return StampVerdict::kRestart;
  }

  StampGuardOptions options_;
  std::optional<int64_t> last_;
  std::optional<int64_t> candidate_;
  int candidate_count_ = 0;
};

}  // namespace mapunc::prediction
