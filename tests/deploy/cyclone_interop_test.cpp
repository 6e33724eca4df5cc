// Cross-vendor: an Eclipse Cyclone DDS reader (tests/deploy/cyclone/, its
// types compiled from idl/ by Cyclone's idlc) subscribes to mapunc/map and
// mapunc/predictions of the running services (bridge, mapper, predictor as
// processes on a generated drive), in both namings. What it decodes must be,
// sample for sample (by header.seq), what the Fast DDS reader of the same run
// (`mapunc record`) decoded; the map's vertices finite and inside the map's
// range, every prediction the configured modes x steps. A second Cyclone
// reader with the other naming must get nothing: the naming really changes
// the names on the wire. Rates are printed (docs/dds.md), not asserted.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "common/config_reader.hpp"
#include "tests/deploy/pipeline_fixture.hpp"

namespace mapunc::deploy {
namespace {

using namespace testing;

struct MapLine {  // one line "map ..." of cyclone_reader
  uint32_t seq = 0;
  int64_t stamp_ns = 0, recv_ns = 0;
  uint32_t elements = 0, vertices = 0;
  int finite = 0;
  double vertex_sum = 0, max_abs_x = 0, max_abs_y = 0, range_x = 0, range_y = 0;
  int valid = 0;
  uint32_t classes = 0;
};

struct PredictionLine {  // one line "predictions ..."
  uint32_t seq = 0;
  int64_t stamp_ns = 0, recv_ns = 0;
  uint32_t agents = 0, modes = 0, points = 0;
  int finite = 0;
  double point_sum = 0;
  uint32_t min_modes = 0, max_modes = 0, min_points = 0, max_points = 0;
  double worst_probability_sum_error = 0;
};

struct CycloneLog {
  std::vector<MapLine> maps;
  std::vector<PredictionLine> predictions;
};

CycloneLog ReadCycloneLog(const std::string& path) {
  CycloneLog log;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream is(line);
    std::string kind;
    is >> kind;
    if (kind == "map") {
      MapLine m;
      is >> m.seq >> m.stamp_ns >> m.recv_ns >> m.elements >> m.vertices >> m.finite >>
          m.vertex_sum >> m.max_abs_x >> m.max_abs_y >> m.range_x >> m.range_y >> m.valid >>
          m.classes;
      if (is) log.maps.push_back(m);
    } else if (kind == "predictions") {
      PredictionLine p;
      is >> p.seq >> p.stamp_ns >> p.recv_ns >> p.agents >> p.modes >> p.points >> p.finite >>
          p.point_sum >> p.min_modes >> p.max_modes >> p.min_points >> p.max_points >>
          p.worst_probability_sum_error;
      if (is) log.predictions.push_back(p);
    }
  }
  return log;
}

// The same figures from a Fast DDS sample, summed in the same order.
MapLine Summarize(const msg::ProbVectorMap& m) {
  MapLine s;
  s.stamp_ns = m.header().stamp_ns();
  s.elements = static_cast<uint32_t>(m.elements().size());
  for (const auto& e : m.elements())
    for (const auto& v : e.vertices()) {
      s.vertex_sum += static_cast<double>(v.x_m()) + static_cast<double>(v.y_m());
      ++s.vertices;
    }
  s.valid = m.valid() ? 1 : 0;
  s.classes = static_cast<uint32_t>(m.class_names().size());
  return s;
}

PredictionLine Summarize(const msg::PredictedTrajectories& p) {
  PredictionLine s;
  s.stamp_ns = p.header().stamp_ns();
  s.agents = static_cast<uint32_t>(p.agents().size());
  for (const auto& a : p.agents())
    for (const auto& mode : a.modes()) {
      for (const auto& q : mode.points()) {
        s.point_sum += static_cast<double>(q.x_m()) + static_cast<double>(q.y_m());
        ++s.points;
      }
      ++s.modes;
    }
  return s;
}

// The reader prints sums with 6 decimals.
bool SameSum(double a, double b) { return std::fabs(a - b) <= 2e-6 + 1e-12 * std::fabs(a); }

template <class Line>
double RateHz(const std::vector<Line>& v) {
  if (v.size() < 2 || v.back().recv_ns <= v.front().recv_ns) return 0;
  return static_cast<double>(v.size() - 1) * 1e9 /
         static_cast<double>(v.back().recv_ns - v.front().recv_ns);
}

// Sequence numbers missing between the first and the last one received.
template <class Line>
int64_t SeqGaps(const std::vector<Line>& v) {
  int64_t gaps = 0;
  for (size_t i = 1; i < v.size(); ++i)
    if (v[i].seq > v[i - 1].seq + 1) gaps += v[i].seq - v[i - 1].seq - 1;
  return gaps;
}

ExtraObserver CycloneReader(const std::string& name, int domain, const std::string& naming) {
  return {name,
          {kBin + "/cyclone_reader", std::to_string(domain), naming},
          {std::string("CYCLONEDDS_URI=file://") + MAPUNC_CYCLONE_CONFIG}};
}

void RunAndCompare(const std::string& naming, int domain) {
  GeneratedDrive d("cyclone_interop");
  ASSERT_TRUE(d.ok) << Slurp(d.root + "/synth.log");
  const std::string other = naming == "ros2" ? "native" : "ros2";
  PipelineSetup s;
  s.dir = d.root + "/" + naming;
  s.drive = d.drive;
  s.domain = domain;
  s.naming = naming;
  s.bridge_profiles = s.consumer_profiles = kSource + "/configs/dds/localhost.xml";
  s.observers = {CycloneReader("cyclone", domain, naming),
                 CycloneReader("cyclone_other_naming", domain, other)};
  const PipelineResult r = RunPipeline(s);
  PrintFigures(
      naming + " naming, Fast DDS observer (mapunc record), domain " + std::to_string(domain), r);
  // The whole pipeline works under this naming: every topic reaches the
  // observer and the predictor uses the mapper's maps. (Losses and the map
  // rate under load are the other pipeline tests' subject.)
  ASSERT_TRUE(r.failure.empty()) << r.failure;
  for (const auto& [name, f] : r.topics) EXPECT_GT(f.received, 0) << name;
  EXPECT_GT(r.predictions_with_map, 0u);

  ConfigReader predictor = ConfigReader::FromFile(kSource + "/configs/predictor.yaml");
  ConfigReader popts = predictor.Child("predictor");
  const uint32_t modes = static_cast<uint32_t>(popts.Int("num_modes", 1, 100));
  const uint32_t steps = static_cast<uint32_t>(popts.Int("future_steps", 1, 1000));

  // The Fast DDS side, by sequence number (one mapper, one predictor).
  BagReader bag(s.dir + "/observer.db3");
  std::map<uint32_t, MapLine> fast_maps;
  dds::ForEachSample<msg::ProbVectorMap>(bag, dds::kMapTopic,
                                         [&](const msg::ProbVectorMap& m, const BagMessage&) {
                                           fast_maps[m.header().seq()] = Summarize(m);
                                         });
  std::map<uint32_t, PredictionLine> fast_predictions;
  dds::ForEachSample<msg::PredictedTrajectories>(
      bag, dds::kPredictionsTopic, [&](const msg::PredictedTrajectories& p, const BagMessage&) {
        fast_predictions[p.header().seq()] = Summarize(p);
      });

  const CycloneLog cyc = ReadCycloneLog(s.dir + "/cyclone.log");
  const CycloneLog wrong = ReadCycloneLog(s.dir + "/cyclone_other_naming.log");
  std::printf(
      "\n%s naming, Cyclone DDS reader: map %zu samples at %.2f Hz (%lld seq gaps), predictions "
      "%zu at %.2f Hz (%lld seq gaps); Fast DDS observer: map %zu, predictions %zu; a Cyclone "
      "reader with %s naming: %zu maps, %zu predictions\n",
      naming.c_str(), cyc.maps.size(), RateHz(cyc.maps), static_cast<long long>(SeqGaps(cyc.maps)),
      cyc.predictions.size(), RateHz(cyc.predictions),
      static_cast<long long>(SeqGaps(cyc.predictions)), fast_maps.size(), fast_predictions.size(),
      other.c_str(), wrong.maps.size(), wrong.predictions.size());
  std::fflush(stdout);

  ASSERT_GE(cyc.maps.size(), 5u) << Slurp(s.dir + "/cyclone.log");
  ASSERT_GE(cyc.predictions.size(), 5u) << Slurp(s.dir + "/cyclone.log");
  // A steady stream: (almost) every sample the Fast DDS observer got, in order.
  EXPECT_GE(cyc.maps.size() + 2, fast_maps.size());
  EXPECT_GE(cyc.predictions.size() + 2, fast_predictions.size());
  EXPECT_LE(SeqGaps(cyc.maps), static_cast<int64_t>(cyc.maps.size() / 20));
  EXPECT_LE(SeqGaps(cyc.predictions), static_cast<int64_t>(cyc.predictions.size() / 20));

  size_t maps_with_vertices = 0;
  for (const MapLine& m : cyc.maps) {
    SCOPED_TRACE("map seq " + std::to_string(m.seq));
    auto it = fast_maps.find(m.seq);
    ASSERT_NE(it, fast_maps.end()) << "Cyclone got a map the Fast DDS reader did not";
    const MapLine& f = it->second;
    EXPECT_EQ(m.stamp_ns, f.stamp_ns);
    EXPECT_EQ(m.elements, f.elements);
    EXPECT_EQ(m.vertices, f.vertices);
    EXPECT_EQ(m.valid, f.valid);
    EXPECT_EQ(m.classes, f.classes);
    EXPECT_TRUE(SameSum(m.vertex_sum, f.vertex_sum)) << m.vertex_sum << " vs " << f.vertex_sum;
    EXPECT_EQ(m.finite, 1);
    EXPECT_EQ(m.classes, 4u);
    // Inside the map's extent, centred on the ego.
    EXPECT_LE(m.max_abs_x, m.range_x / 2 + 1.0);
    EXPECT_LE(m.max_abs_y, m.range_y / 2 + 1.0);
    maps_with_vertices += m.vertices > 0;
  }
  EXPECT_GT(maps_with_vertices, cyc.maps.size() / 2) << "maps with content, not empty ones";

  size_t predictions_with_agents = 0;
  for (const PredictionLine& p : cyc.predictions) {
    SCOPED_TRACE("predictions seq " + std::to_string(p.seq));
    auto it = fast_predictions.find(p.seq);
    ASSERT_NE(it, fast_predictions.end()) << "Cyclone got predictions the Fast DDS reader did not";
    const PredictionLine& f = it->second;
    EXPECT_EQ(p.stamp_ns, f.stamp_ns);
    EXPECT_EQ(p.agents, f.agents);
    EXPECT_EQ(p.modes, f.modes);
    EXPECT_EQ(p.points, f.points);
    EXPECT_TRUE(SameSum(p.point_sum, f.point_sum)) << p.point_sum << " vs " << f.point_sum;
    EXPECT_EQ(p.finite, 1);
    if (p.agents == 0) continue;
    ++predictions_with_agents;
    EXPECT_EQ(p.min_modes, modes);
    EXPECT_EQ(p.max_modes, modes);
    EXPECT_EQ(p.min_points, steps);
    EXPECT_EQ(p.max_points, steps);
    EXPECT_EQ(p.points, p.agents * modes * steps);
    EXPECT_LT(p.worst_probability_sum_error, 1e-3);
  }
  EXPECT_GT(predictions_with_agents, cyc.predictions.size() / 2);

  // The other naming's topics are other topics: nothing arrives there.
  EXPECT_EQ(wrong.maps.size(), 0u);
  EXPECT_EQ(wrong.predictions.size(), 0u);
}

// One test, the namings one after the other: two pipelines at once would
// starve each other's mapper on a small machine.
TEST(CycloneInterop, CycloneReaderDecodesMapAndPredictionsInBothNamings) {
  {
    SCOPED_TRACE("native naming");
    RunAndCompare("native", 140);
  }
  {
    SCOPED_TRACE("ros2 naming");
    RunAndCompare("ros2", 141);
  }
}

}  // namespace
}  // namespace mapunc::deploy
