// Agents of a generated scene and their simulated motion: the ego, moving
// vehicles that follow lanes (car following, stops and yielding at junctions,
// turns, lane changes, speed changes), parked vehicles, and pedestrians
// walking on sidewalks and over crossings. The motion is simulated at a fixed
// step and is the ground truth the annotations are sampled from.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "common/geometry.hpp"
#include "synth/road_world.hpp"

namespace mapunc::synth {

enum class AgentKind { kCar, kTruck, kBus, kPedestrian };

struct AgentTrack {
  int id = 0;  // 0 = ego; stable within a scene
  AgentKind kind = AgentKind::kCar;
  std::string category;  // nuScenes category name, e.g. "vehicle.car"
  double length_m = 4.5, width_m = 1.8, height_m = 1.5;
  std::array<unsigned char, 3> bgr{200, 200, 200};
  bool parked = false;
  int first_step = 0;        // exists for steps [first_step, first_step + poses.size())
  std::vector<Pose2> poses;  // footprint centre and heading per step
  std::vector<double> speed_mps;

  bool ExistsAt(double t, double dt) const;
  /// Pose at time t (linear between steps; heading along the shorter arc).
  Pose2 PoseAt(double t, double dt) const;
  double SpeedAt(double t, double dt) const;
  /// Global-frame velocity at time t (central difference of the track).
  Eigen::Vector2d VelocityAt(double t, double dt) const;
};

struct Traffic {
  double dt_s = 0.05;
  double duration_s = 0.0;
  AgentTrack ego;
  std::vector<AgentTrack> agents;  // everyone but the ego
};

struct TrafficOptions {
  double duration_s = 20.0;
  double ego_start_s = 45.0;       // along the ego's first lane
  double density = 1.0;            // scales the number of agents
  double truck_share = 0.08;       // of moving vehicles
  double bus_share = 0.04;         // of moving vehicles
  double parked_fill = 0.55;       // share of parking slots taken (times min(1, density))
  double parked_van_share = 0.15;  // of parked vehicles
};

Traffic SimulateTraffic(const World& world, Rng& rng, const TrafficOptions& options);

}  // namespace mapunc::synth
