// Uses an installed castaway::core alone: the paper's static search built in code and flown
// greedily for 300 s. Exit status 0 when P_300 is the paper's reproduction (0.925), 1 otherwise.
#include <cmath>
#include <iostream>
#include <memory>

#include "castaway/core/mission.hpp"
#include "castaway/core/motion.hpp"
#include "castaway/core/planner.hpp"
#include "castaway/core/prior.hpp"
#include "castaway/core/searcher.hpp"
#include "castaway/core/sensor.hpp"

int main() {
  using namespace castaway;
  SearchProblem problem;
  problem.prior = make_prior_belief(Grid{}, GaussianPrior{});
  problem.motion = std::make_shared<StationaryTarget>();
  problem.searchers.push_back(make_searcher(VehicleParameters{},
                                            std::make_shared<const DetectionTable>(RadarSensor{}),
                                            Pose{-900.0, -900.0, 0.0}, "aircraft"));
  GreedyPlanner greedy;
  const MissionResult result = run_mission(problem, greedy);
  const double p = result.cumulative_pod_at(300.0);
  std::cout << "P_300 = " << p << "\n";
  return std::abs(p - 0.925) < 0.005 ? 0 : 1;
}
