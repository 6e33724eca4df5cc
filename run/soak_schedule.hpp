// A fault plan as the soak carries it out: the time-ordered actions (kill,
// start, SIGSTOP, SIGCONT, new bridge faults), each marking the begin or the
// end of its fault, so the soak records when each fault really began and ended.
#pragma once

#include <string>
#include <vector>

#include "bridge/fault_control.hpp"
#include "run/soak_plan.hpp"

namespace mapunc::run {

struct SoakAction {
  enum Type { kKill, kStart, kStop, kContinue, kBridgeFaults } type{};
  double t_s{};                   // since the soak began
  int fault{};                    // index into the plan
  std::string service{};          // kKill, kStart, kStop, kContinue
  bridge::BridgeFaults faults{};  // kBridgeFaults: what the bridge plays from now on
  bool begins{}, ends{};          // the fault's at_s / ends_s is this action's time
};

/// What the bridge plays during fault `f` (none for kinds it has no part in).
bridge::BridgeFaults BridgeFaultsOf(const PlannedFault& f);

/// Every action of the plan, by time (a fault's own actions in order).
std::vector<SoakAction> ScheduleOf(const FaultPlan& plan);

}  // namespace mapunc::run
