#include "prediction/mode_selection.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

namespace mapunc::prediction {
namespace {

// Goals are merged into sites per cell this wide (below).
constexpr double kSiteCellM = 0.5;
// Goals less likely than exp(-this) times the best are left out: no mode is placed for them.
constexpr double kNegligibleLogMass = 7.0;
// Coverage gains closer than this share of all the mass are tied (AddByCoverage).
constexpr double kTiedMass = 1e-3;

// Goals merged per cell of kSiteCellM: lane branches share their first stretch and lanes
// and arcs overlap near the agent, so many goals lie on top of one another. A site holds
// their summed mass at the place of its best goal (the centre a mode there would use).
struct Site {
  Eigen::Vector2d at;
  double mass = 0.0;
  int best = -1;          // best goal of the cell
  int best_on_road = -1;  // best goal of the cell on the road (a mode's centre), or -1
  int64_t cell_x = 0;     // sites come in order of this column, then of the cell's row
};

// Everything one selection needs, kept per thread so that its buffers are reused from one
// agent to the next (a few hundred goals each).
struct Scratch {
  std::vector<std::pair<int64_t, int>> keyed;  // (cell, goal)
  std::vector<int64_t> column;                 // per goal: its cell's column
  std::vector<Site> sites;
  std::vector<int> site_of;                // per goal: its site, or -1
  std::vector<std::pair<int, int>> pairs;  // sites within the radius of each other, once
  // The sites within the radius of site a: near[first[a] .. first[a + 1]).
  std::vector<int> first, fill, near;
  std::vector<char> covered;
  std::vector<char> is_mode;  // per site: a mode sits on it
  std::vector<double> gain;   // per site: the mass not yet covered within its radius
};

// Orders cells by column (x) first.
int64_t CellKey(int64_t cx, int64_t cy) { return (cx << 32) ^ (cy & 0xffffffff); }

void MergeIntoSites(const std::vector<ModeCandidate>& goals, double top, Scratch* s) {
  s->keyed.clear();
  s->column.resize(goals.size());
  for (size_t i = 0; i < goals.size(); ++i) {
    if (goals[i].score <= top - kNegligibleLogMass) continue;
    s->column[i] = static_cast<int64_t>(std::floor(goals[i].end.x() / kSiteCellM));
    s->keyed.push_back(
        {CellKey(s->column[i], static_cast<int64_t>(std::floor(goals[i].end.y() / kSiteCellM))),
         static_cast<int>(i)});
  }
  std::sort(s->keyed.begin(), s->keyed.end());
  s->sites.clear();
  s->site_of.assign(goals.size(), -1);
  for (size_t k = 0; k < s->keyed.size(); ++k) {
    const int i = s->keyed[k].second;
    if (k == 0 || s->keyed[k].first != s->keyed[k - 1].first) {
      s->sites.emplace_back();
      s->sites.back().cell_x = s->column[i];
    }
    Site& site = s->sites.back();
    s->site_of[i] = static_cast<int>(s->sites.size()) - 1;
    site.mass += std::exp(goals[i].score - top);
    if (site.best < 0 || goals[i].score > goals[site.best].score) site.best = i;
    if (!goals[i].off_road &&
        (site.best_on_road < 0 || goals[i].score > goals[site.best_on_road].score))
      site.best_on_road = i;
  }
  for (Site& site : s->sites)
    site.at = goals[site.best_on_road >= 0 ? site.best_on_road : site.best].end;
}

// The sites within radius r of each (itself included). Sites come sorted by cell column,
// so a sweep over the next few columns looks at each pair once.
void FindNeighbours(double r, Scratch* s) {
  const std::vector<Site>& sites = s->sites;
  const size_t n = sites.size();
  const double r2 = r * r * (1.0 + 1e-3);  // inclusive
  // Columns farther apart than this hold sites farther apart than r in x.
  const int64_t columns = static_cast<int64_t>(std::ceil(r / kSiteCellM));
  s->pairs.clear();
  s->first.assign(n + 1, 0);
  for (size_t a = 0; a < n; ++a) {
    const Eigen::Vector2d pa = sites[a].at;
    for (size_t b = a + 1; b < n && sites[b].cell_x - sites[a].cell_x <= columns; ++b) {
      if ((sites[b].at - pa).squaredNorm() > r2) continue;
      s->pairs.push_back({static_cast<int>(a), static_cast<int>(b)});
      ++s->first[a + 1];
      ++s->first[b + 1];
    }
  }
  for (size_t a = 0; a < n; ++a) s->first[a + 1] += s->first[a] + 1;  // + itself
  s->near.resize(s->first[n]);
  s->fill.assign(s->first.begin(), s->first.end() - 1);
  for (size_t a = 0; a < n; ++a) s->near[s->fill[a]++] = static_cast<int>(a);
  for (const auto& [a, b] : s->pairs) {
    s->near[s->fill[a]++] = b;
    s->near[s->fill[b]++] = a;
  }
}

void FillByScore(const std::vector<ModeCandidate>& goals, int num_modes, double r,
                 std::vector<int>* chosen) {
  const double r2 = r * r * (1.0 + 1e-3);
  std::vector<char> used(goals.size(), 0), suppressed(goals.size(), 0);
  for (size_t i = 0; i < goals.size(); ++i) suppressed[i] = goals[i].off_road;
  for (int c : *chosen) {
    used[c] = 1;
    for (size_t i = 0; i < goals.size(); ++i)
      if ((goals[i].end - goals[c].end).squaredNorm() < r2) suppressed[i] = 1;
  }
  for (int pass = 0; pass < 2; ++pass) {
    while (static_cast<int>(chosen->size()) < num_modes) {
      int best = -1;
      for (size_t i = 0; i < goals.size(); ++i) {
        if (used[i] || (pass == 0 && suppressed[i])) continue;
        if (best < 0 || goals[i].score > goals[best].score) best = static_cast<int>(i);
      }
      if (best < 0) break;
      used[best] = 1;
      chosen->push_back(best);
      if (pass == 0)
        for (size_t i = 0; i < goals.size(); ++i)
          if ((goals[i].end - goals[best].end).squaredNorm() < r2) suppressed[i] = 1;
    }
  }
}

// Modes after those chosen: each the goal whose disc adds the most mass no chosen disc
// holds. `covered_mass` gets what each mode (those already chosen included) adds.
// A goal stands for the stretch of path around it, one goal spacing long, so a disc of
// radius r holds a goal's mass when the goal lies within r less half a spacing of its
// centre (exact along a straight path). Counting every goal within r would count the two
// end goals' outer halves, which the disc does not hold: discs of 2 m would tile a path
// 5 m apart and leave a metre between them that none holds.
void AddByCoverage(const std::vector<ModeCandidate>& goals, int num_modes, double r,
                   double half_spacing, std::vector<int>* chosen,
                   std::vector<double>* covered_mass) {
  thread_local Scratch s;
  double top = -1e300;
  for (const auto& g : goals) top = std::max(top, g.score);
  MergeIntoSites(goals, top, &s);
  FindNeighbours(std::max(0.0, r - half_spacing), &s);
  const size_t n = s.sites.size();
  s.covered.assign(n, 0);
  s.gain.assign(n, 0.0);
  double total = 0.0;
  for (size_t a = 0; a < n; ++a) {
    total += s.sites[a].mass;
    for (int k = s.first[a]; k < s.first[a + 1]; ++k) s.gain[a] += s.sites[s.near[k]].mass;
  }
  // Site a becomes a mode: the sites in its disc are covered, and every disc that held one
  // of them now holds that much less uncovered mass (the lists are symmetric). *centre
  // gets the centre of the mass it covers.
  auto take = [&](int a, Eigen::Vector2d* centre) {
    double added = 0.0;
    Eigen::Vector2d moment = Eigen::Vector2d::Zero();
    for (int k = s.first[a]; k < s.first[a + 1]; ++k) {
      const int nb = s.near[k];
      if (s.covered[nb]) continue;
      s.covered[nb] = 1;
      const double m = s.sites[nb].mass;
      added += m;
      moment += m * s.sites[nb].at;
      for (int j = s.first[nb]; j < s.first[nb + 1]; ++j) s.gain[s.near[j]] -= m;
    }
    *centre = added > 0.0 ? Eigen::Vector2d(moment / added) : s.sites[a].at;
    return added;
  };
  // Coverage says which stretch a mode holds; within it the mode sits on the site nearest
  // the centre of that stretch's mass, at most half a spacing from the disc's centre, so
  // that everything the disc holds (within r less half a spacing) stays within r of the
  // mode. Two places that cover alike (a kinematic goal and a lane goal centimetres apart,
  // tied) then give the mode where the mass is, not the first in the sites' order.
  // (A site that already holds a mode is not taken again.)
  s.is_mode.assign(n, 0);
  auto centred = [&](int a, const Eigen::Vector2d& centre) {
    const double reach2 = half_spacing * half_spacing * (1.0 + 1e-6);
    int at = a;
    double best2 = (s.sites[a].at - centre).squaredNorm();
    for (int k = s.first[a]; k < s.first[a + 1]; ++k) {
      const int nb = s.near[k];
      if (s.sites[nb].best_on_road < 0 || s.is_mode[nb] ||
          (s.sites[nb].at - s.sites[a].at).squaredNorm() > reach2)
        continue;
      const double d2 = (s.sites[nb].at - centre).squaredNorm();
      if (d2 < best2) best2 = d2, at = nb;
    }
    return at;
  };
  Eigen::Vector2d centre;
  for (int c : *chosen) {
    covered_mass->push_back(s.site_of[c] >= 0 ? take(s.site_of[c], &centre) : 0.0);
    if (s.site_of[c] >= 0) s.is_mode[s.site_of[c]] = 1;
  }
  while (static_cast<int>(chosen->size()) < num_modes) {
    double top_gain = -1.0;
    for (size_t a = 0; a < n; ++a)
      if (s.sites[a].best_on_road >= 0) top_gain = std::max(top_gain, s.gain[a]);
    // Gains within kTiedMass of the total of the best are one: the first such site in
    // the sites' fixed order is taken. Two mirror-image arcs hold equal mass, and
    // which one a far boundary's Laplace tail (1e-6 of the mass) or float rounding
    // favours would otherwise decide the mode.
    int best = -1;
    for (size_t a = 0; a < n && top_gain >= 0.0; ++a)
      if (s.sites[a].best_on_road >= 0 && s.gain[a] >= top_gain - kTiedMass * total) {
        best = static_cast<int>(a);
        break;
      }
    if (best < 0 || s.gain[best] <= 1e-6 * total) break;
    double added = take(best, &centre);
    const int at = centred(best, centre);
    // The mode holds its own site's disc as well: taken, that disc is never chosen again
    // (its mode would land on a site that already holds one).
    if (at != best) added += take(at, &centre);
    s.is_mode[at] = 1;
    covered_mass->push_back(added);
    chosen->push_back(s.sites[at].best_on_road);
  }
}

}  // namespace

SelectedModes SelectModes(const std::vector<ModeCandidate>& goals, int num_modes, double radius_m,
                          ModeSelection how, double goal_spacing_m) {
  SelectedModes out;
  if (how == ModeSelection::kCoverage && num_modes > 0 && !goals.empty()) {
    FillByScore(goals, 1, radius_m, &out.goals);
    AddByCoverage(goals, num_modes, radius_m, 0.5 * goal_spacing_m, &out.goals, &out.covered_mass);
  }
  if (static_cast<int>(out.goals.size()) < num_modes)
    FillByScore(goals, num_modes, radius_m, &out.goals);
  if (how == ModeSelection::kCoverage) out.covered_mass.resize(out.goals.size(), 0.0);
  return out;
}

}  // namespace mapunc::prediction
