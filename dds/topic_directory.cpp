#include "dds/topic_directory.hpp"

namespace mapunc::dds {

void TopicDirectory::OnParticipant(const std::string& participant_guid, const std::string& name,
                                   bool alive) {
  std::lock_guard<std::mutex> lock(mu_);
  if (alive) {
    participant_names_[participant_guid] = name;
    return;
  }
  participant_names_.erase(participant_guid);
  for (auto it = writers_.begin(); it != writers_.end();)
    it = it->second.participant_guid == participant_guid ? writers_.erase(it) : std::next(it);
}

void TopicDirectory::OnWriter(const DiscoveredWriter& writer, bool alive) {
  std::lock_guard<std::mutex> lock(mu_);
  if (alive)
    writers_[writer.guid] = writer;
  else
    writers_.erase(writer.guid);
}

std::vector<TopicDirectory::Topic> TopicDirectory::Topics() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::map<std::string, Topic> by_name;
  for (const auto& [guid, w] : writers_) {
    Topic& t = by_name[w.topic];
    t.name = w.topic;
    t.type_name = w.type_name;
    auto name = participant_names_.find(w.participant_guid);
    t.publishers.push_back({name == participant_names_.end() ? "" : name->second, guid});
  }
  std::vector<Topic> out;
  for (auto& [n, t] : by_name) out.push_back(std::move(t));
  return out;
}

std::vector<TopicDirectory::Publisher> TopicDirectory::PublishersOf(
    const std::string& topic) const {
  for (auto& t : Topics())
    if (t.name == topic) return t.publishers;
  return {};
}

}  // namespace mapunc::dds
