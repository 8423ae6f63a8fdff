// Uses an installed castaway (every layer): the paper's embedded scenario parsed from its YAML
// text, flown, and summarised as JSON. Exit status 0 when P_300 is the paper's greedy
// reproduction (0.925), 1 otherwise or on an error.
#include "castaway/scenario/scenario.hpp"

#include <cmath>
#include <exception>
#include <iostream>

#include "castaway/report/report.hpp"

int main() {
  try {
    const castaway::Scenario scenario = castaway::parse_scenario(castaway::paper_scenario_text(), "consumer");
    const castaway::MissionResult result = castaway::run_scenario(scenario);
    const double p = castaway::summary_json(scenario, result)["result"]["final_cumulative_pod"].get<double>();
    std::cout << scenario.name << ": P_300 = " << p << "\n";
    return std::abs(p - 0.925) < 0.005 ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "consumer: " << e.what() << "\n";
    return 1;
  }
}
