// Decides what a stream's stamps mean when they stop moving forward by one
// step: a small step back is a late message (dropped); a large step back is
// the source starting again (a restarted or looped replay: start afresh); a
// large step ahead is a new timeline (the next scene of a recorded drive,
// hours later) and is taken at once, but the previous timeline is kept for
// `confirm` messages: a stream that returns to it within them had a glitch
// (two messages stamped an hour ahead), and the previous state is restored.
#pragma once

#include <cstdint>
#include <optional>

namespace mapunc::prediction {

struct StampGuardOptions {
  int64_t max_back_ns{};   // further back than this: the stream started again
  int64_t max_ahead_ns{};  // further ahead than this: a jump to a new timeline
  int confirm{};           // messages after a jump during which a return undoes it
};

enum class StampVerdict {
  kAccept,   // in order
  kRestart,  // far back: a new timeline; forget what came before, then use it
  kJump,     // far ahead: a new timeline; keep what came before, then use it
  kReturn,   // back on the timeline before a recent jump: restore it, then use it
  kLate,     // a repeat, or slightly out of order: drop
};

class StampGuard {
 public:
  explicit StampGuard(const StampGuardOptions& options) : options_(options) {}

  StampVerdict Check(int64_t stamp_ns) {
    if (!last_) return Take(stamp_ns, StampVerdict::kAccept);
    const int64_t d = stamp_ns - *last_;
    if (d > options_.max_ahead_ns) {
      previous_ = last_;
      since_jump_ = 0;
      return Take(stamp_ns, StampVerdict::kJump);
    }
    if (d < -options_.max_back_ns) {
      if (previous_ && stamp_ns > *previous_ && stamp_ns - *previous_ <= options_.max_ahead_ns) {
        previous_.reset();
        return Take(stamp_ns, StampVerdict::kReturn);
      }
      previous_.reset();
      return Take(stamp_ns, StampVerdict::kRestart);
    }
    if (d <= 0) return StampVerdict::kLate;
    if (previous_ && ++since_jump_ >= options_.confirm) previous_.reset();  // the jump holds
    return Take(stamp_ns, StampVerdict::kAccept);
  }

 private:
  StampVerdict Take(int64_t stamp_ns, StampVerdict v) {
    last_ = stamp_ns;
    return v;
  }

  StampGuardOptions options_;
  std::optional<int64_t> last_;
  std::optional<int64_t> previous_;  // the last stamp before a recent jump
  int since_jump_ = 0;
};

}  // namespace mapunc::prediction
