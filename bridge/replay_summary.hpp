// What a replay did: messages per topic, skipped items by reason, lockstep
// answers and timeouts, recorded vs wall time. Printed at the end and written
// as JSON with --summary-json (keys: realtime_factor, skipped,
// messages.<topic>, plus rates and details).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace mapunc::bridge {

class ReplaySummary {
 public:
  void CountMessage(const std::string& topic) { ++messages_[topic]; }
  /// A skipped item (image, map, ...) with a reason key ("image_corrupt", ...).
  void CountSkip(const std::string& reason) {
    ++skipped_;
    ++skipped_by_reason_[reason];
  }
  void CountLockstepAnswer() { ++lockstep_answers_; }
  void CountLockstepTimeout() { ++lockstep_timeouts_; }
  void AddScene(const std::string& name, double duration_s) {
    scenes_.push_back(name);
    sim_s_ += duration_s;
  }
  void SetWallSeconds(double s) { wall_s_ = s; }
  void SetRequestedRate(double r) { requested_rate_ = r; }

  uint64_t Messages(const std::string& topic) const;
  uint64_t skipped() const { return skipped_; }
  uint64_t lockstep_timeouts() const { return lockstep_timeouts_; }
  uint64_t lockstep_answers() const { return lockstep_answers_; }
  double sim_seconds() const { return sim_s_; }
  double wall_seconds() const { return wall_s_; }
  /// Recorded seconds replayed per wall second.
  double RealtimeFactor() const { return wall_s_ > 0 ? sim_s_ / wall_s_ : 0.0; }
  const std::map<std::string, uint64_t>& messages() const { return messages_; }

  std::string ToJson() const;
  std::string ToText() const;
  /// Writes ToJson() to a file; false (with `error`) on failure.
  [[nodiscard]] bool WriteJson(const std::string& path, std::string* error) const;

 private:
  std::map<std::string, uint64_t> messages_;
  std::map<std::string, uint64_t> skipped_by_reason_;
  uint64_t skipped_ = 0;
  uint64_t lockstep_answers_ = 0, lockstep_timeouts_ = 0;
  std::vector<std::string> scenes_;
  double sim_s_ = 0.0, wall_s_ = 0.0, requested_rate_ = 1.0;
};

}  // namespace mapunc::bridge
