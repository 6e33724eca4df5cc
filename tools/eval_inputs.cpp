#include "tools/eval_inputs.hpp"

#include <filesystem>
#include <stdexcept>

#include "dds/adapters.hpp"
#include "dds/topic_registry.hpp"

namespace mapunc::tools::eval_inputs {

std::string ResolveBagPath(const std::string& path) {
  namespace fs = std::filesystem;
  if (!fs::exists(path)) throw std::runtime_error("recording '" + path + "' does not exist");
  if (!fs::is_directory(path)) return path;
  std::vector<fs::path> db3, files;
  for (const auto& entry : fs::directory_iterator(path)) {
    if (!entry.is_regular_file()) continue;
    const std::string name = entry.path().filename().string();
    if (name.size() > 4 && name.compare(name.size() - 4, 4, ".db3") == 0)
      db3.push_back(entry.path());
    else if (name != "metadata.yaml" && name.find("-wal") == std::string::npos &&
             name.find("-shm") == std::string::npos)
      files.push_back(entry.path());
  }
  if (db3.size() == 1) return db3[0].string();
  if (db3.empty() && files.size() == 1) return files[0].string();
  throw std::runtime_error("recording directory '" + path +
                           "' must hold exactly one .db3 file (or one file)");
}

std::string ResolveVersion(const std::string& dataroot, const std::string& version) {
  return version.empty() ? drive::FindTableVersion(dataroot) : version;
}

std::vector<RecordedMap> ReadRecordedMaps(const BagReader& bag, dds::ReadCounts* counts) {
  std::vector<RecordedMap> out;
  counts->undecodable += dds::ForEachSample<msg::ProbVectorMap>(
      bag, dds::kMapTopic, [&](const msg::ProbVectorMap& m, const BagMessage&) {
        RecordedMap r;
        const dds::Status st = dds::FromMsg(m, &r.map, &r.valid);
        if (!st.ok()) {
          if (counts->rejected++ == 0) counts->first_error = st.error();
          return;
        }
        ++counts->converted;
        out.push_back(std::move(r));
      });
  return out;
}

const drive::SceneInfo* SceneAt(const drive::NuScenesDrive& drive, int64_t stamp_ns) {
  for (const auto& s : drive.scenes())
    if (stamp_ns >= s.start_ns() && stamp_ns <= s.end_ns()) return &s;
  return nullptr;
}

bool ExpansionCache::Has(const std::string& location) const {
  return cache_.count(location) > 0 ||
         std::filesystem::is_regular_file(drive_.MapExpansionPath(location));
}

const drive::MapExpansion& ExpansionCache::Get(const std::string& location) {
  auto it = cache_.find(location);
  if (it == cache_.end())
    it = cache_
             .emplace(location, std::make_unique<drive::MapExpansion>(
                                    drive::MapExpansion::Load(drive_.MapExpansionPath(location))))
             .first;
  return *it->second;
}

}  // namespace mapunc::tools::eval_inputs
