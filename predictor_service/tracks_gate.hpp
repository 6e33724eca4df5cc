// When a tracks message is predicted: one prediction per tracks message, each
// held until a map arrives after it, so every prediction uses a map that has
// just come in and camera-to-prediction latency is the mapper's alone, not the
// mapper's plus up to a tracks period. Maps come at 10 Hz on average but
// irregularly (12 Hz camera sweeps decimated to 10 Hz leave an occasional
// 167 ms gap), so a second tracks message may arrive before the next map:
// both wait and both are released by it. A message is released without a map
// after `map_wait` (mapper stopped or slow: the predictor goes on with the map
// it has, and the engine falls back once that map is too old), and never more
// than `max_held` are held. No DDS, no clock of its own: the node passes
// monotonic times in, so tests can too.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <utility>
#include <vector>

namespace mapunc::predictor_service {

template <class Tracks>
class TracksGate {
 public:
  TracksGate(int64_t map_wait_ns, size_t max_held)
      : map_wait_ns_(map_wait_ns), max_held_(max_held) {}

  /// Holds `t`; returns the oldest held message if more than max_held are waiting.
  std::optional<Tracks> OnTracks(Tracks t, int64_t now_ns) {
    held_.push_back({std::move(t), now_ns + map_wait_ns_});
    if (held_.size() <= max_held_) return std::nullopt;
    Tracks oldest = std::move(held_.front().tracks);
    held_.pop_front();
    return oldest;
  }
  /// The held messages to predict now, oldest first: all of them when a map
  /// came, else those whose wait is over.
  std::vector<Tracks> Release(bool new_map, int64_t now_ns) {
    std::vector<Tracks> out;
    while (!held_.empty() && (new_map || now_ns >= held_.front().deadline_ns)) {
      out.push_back(std::move(held_.front().tracks));
      held_.pop_front();
    }
    return out;
  }
  /// Everything held, unconditionally (at shutdown).
  std::vector<Tracks> Flush() { return Release(true, 0); }
  /// When the oldest held message is due without a map (nullopt: nothing held).
  std::optional<int64_t> Deadline() const {
    return held_.empty() ? std::nullopt : std::optional<int64_t>(held_.front().deadline_ns);
  }

 private:
  struct Held {
    Tracks tracks;
    int64_t deadline_ns;
  };
  int64_t map_wait_ns_;
  size_t max_held_;
  std::deque<Held> held_;
};

}  // namespace mapunc::predictor_service
