// Who publishes what right now: a DiscoveryObserver that keeps the live
// writers of a domain and the names of their participants (for `mapunc topic list`).
#pragma once

#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "dds/participant.hpp"

namespace mapunc::dds {

class TopicDirectory : public DiscoveryObserver {
 public:
  struct Publisher {
    std::string participant_name;  // "" while the participant is not yet known
    std::string writer_guid;
  };
  struct Topic {
    std::string name;
    std::string type_name;
    std::vector<Publisher> publishers;
  };

  void OnParticipant(const std::string& participant_guid, const std::string& name,
                     bool alive) override;
  void OnWriter(const DiscoveredWriter& writer, bool alive) override;

  /// Topics with at least one live writer, by name.
  std::vector<Topic> Topics() const;
  /// Live writers of one topic.
  std::vector<Publisher> PublishersOf(const std::string& topic) const;

 private:
  mutable std::mutex mu_;
  std::map<std::string, std::string> participant_names_;  // guid prefix -> name
  std::map<std::string, DiscoveredWriter> writers_;       // writer guid -> writer
};

}  // namespace mapunc::dds
