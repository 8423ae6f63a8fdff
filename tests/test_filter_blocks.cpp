// Issue 14: the filter's unnormalised belief with its noted mass, the fused convolution, and the
// prediction blocks (SearchFilter::scans_per_prediction).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <numbers>
#include <numeric>
#include <string>

#include "castaway/core/filter.hpp"
#include "castaway/core/mission.hpp"
#include "castaway/core/predict.hpp"
#include "castaway/core/prior.hpp"
#include "castaway/scenario/resources.hpp"
#include "castaway/scenario/scenario.hpp"

using namespace castaway;

namespace {

double summed(const Belief& b) {
  const auto& m = b.cell_mass();
  return std::accumulate(m.begin(), m.end(), 0.0);
}

WindDrift paper_drift() {
  WindDrift d;
  d.direction_sd = 10.0 * std::numbers::pi / 180.0;
  return d;
}

//! The raft of examples/raft-2h-greedy.yaml: 3.7 % of a 15 m/s westerly, σθ = 15°.
WindDrift raft_drift() {
  WindDrift d;
  d.direction_mean = 0.0;
  d.direction_sd = 15.0 * std::numbers::pi / 180.0;
  d.speed_shape_a = 10.0;
  d.speed_shape_b = 10.0;
  d.max_wind_speed = 30.0;
  d.leeway = 0.037;
  return d;
}

Belief belief_on(int n, double cell) {
  const Grid g = Grid::centered(0.0, 0.0, cell * n, cell * n, cell);
  const double s = 0.15 * cell * n;
  return make_prior_belief(g, GaussianPrior{{0.0, 0.0}, {s * s, 0.0, s * s}});
}

}  // namespace

TEST(BeliefMass, NotedMassIsForgottenWhenTheMassesMayChange) {
  Belief b = belief_on(40, 25.0);
  const double sum = summed(b);
  EXPECT_NEAR(b.grid_mass(), sum, 1e-15);
  b.note_grid_mass(0.5);
  EXPECT_EQ(std::as_const(b).cell_mass().size(), 1600u);
  EXPECT_EQ(b.grid_mass(), 0.5);  // noted, not summed
  b.cell_mass()[0] += 0.0;        // may write: the noted sum is forgotten
  EXPECT_NEAR(b.grid_mass(), sum, 1e-15);
  b.scale(0.25);  // sums as it scales
  EXPECT_NEAR(b.grid_mass(), 0.25 * sum, 1e-15);
  EXPECT_NEAR(summed(b), 0.25 * sum, 1e-15);
}

TEST(Convolver, ScaleIsFusedAndTheSumNoted) {
  const Belief start = belief_on(64, 25.0);
  const DisplacementKernel k =
      wind_drift_kernel(paper_drift(), 1.0, 25.0, kKernelTruncation, paper_drift().mean_velocity());
  for (const ConvolutionMethod method : {ConvolutionMethod::direct, ConvolutionMethod::fft}) {
    Belief plain = start, scaled = start;
    scaled.set_outside_mass(0.125);
    plain.set_outside_mass(0.125);
    Convolver c;
    c.apply(plain, k, method);
    c.apply(scaled, k, method, 0.5);
    EXPECT_NEAR(plain.grid_mass(), summed(plain), 1e-14);
    EXPECT_NEAR(scaled.grid_mass(), summed(scaled), 1e-14);
    // Mass is conserved, what left the grid counted outside, all of it scaled.
    EXPECT_NEAR(plain.total_mass(), summed(start) + 0.125, 1e-14);
    EXPECT_NEAR(scaled.total_mass(), 0.5 * (summed(start) + 0.125), 1e-14);
    for (std::size_t i = 0; i < plain.cell_mass().size(); ++i)
      ASSERT_NEAR(scaled.cell_mass()[i], 0.5 * plain.cell_mass()[i], 1e-16) << to_string(method);
  }
  // The row-by-row direct sum and the FFT agree.
  Belief direct = start, fft = start;
  Convolver c;
  c.apply(direct, k, ConvolutionMethod::direct);
  c.apply(fft, k, ConvolutionMethod::fft);
  for (std::size_t i = 0; i < direct.cell_mass().size(); ++i)
    ASSERT_NEAR(direct.cell_mass()[i], fft.cell_mass()[i], 1e-15);
}

TEST(SearchFilter, UnnormalisedBeliefCarriesTheUndetectedMass) {
  const auto motion = std::make_shared<KernelMotion>(paper_drift());
  SearchFilter f(belief_on(128, 25.0), motion, std::make_shared<DetectionTable>(RadarSensor{}));
  double product = 1.0;  // Π q since the last prediction
  for (int k = 1; k <= 20; ++k) {
    f.predict(1.0);
    // A prediction that moves mass normalises in its pass.
    ASSERT_NEAR(f.belief().total_mass(), 1.0, 1e-13) << k;
    product = 1.0;
    const Grid& g = f.belief().grid();
    const StepRecord r = f.observe_no_detection(g.x_min + 1600.0 + 20.0 * k, g.y_min + 1600.0, k);
    product *= r.no_detection;
    // The noted mass is the cells' sum, the total the mass not detected since.
    ASSERT_NEAR(f.belief().grid_mass(), summed(f.belief()), 1e-14);
    ASSERT_NEAR(f.belief().total_mass(), product, 1e-13);
    ASSERT_NEAR(r.outside_mass, f.belief().outside_mass() / f.belief().total_mass(), 1e-16);
    const Belief n = f.normalized_belief();
    ASSERT_NEAR(n.total_mass(), 1.0, 1e-14);
  }
  EXPECT_EQ(f.scans_per_prediction(), 1);
}

TEST(PredictionBlocks, RuleAndItsBounds) {
  const FilterOptions options;
  // The paper's drift, 26 m/s on 25 m cells with the grid following it: a cell a scan, n = 1.
  const KernelMotion paper(paper_drift());
  const Grid fine = Grid::centered(0.0, 0.0, 2500.0, 2500.0, 25.0);
  EXPECT_EQ(SearchFilter::scans_per_prediction(paper.transition(fine, 0.0, 1.0), 25.0, options), 1);
  // The raft, 0.55 m/s on 100 m cells: tens of scans a prediction, the largest n the rule allows.
  const KernelMotion raft(raft_drift());
  const Grid coarse = Grid::centered(0.0, 0.0, 20000.0, 20000.0, 100.0);
  const Transition one = raft.transition(coarse, 0.0, 1.0);
  const int n = SearchFilter::scans_per_prediction(one, 100.0, options);
  EXPECT_GT(n, 20);
  EXPECT_LT(n, 60);
  const auto mean = one.kernel->mean();
  const auto cov = one.kernel->covariance();
  const double drift = std::hypot(one.frame_shift[0] / 100.0 + mean[0], one.frame_shift[1] / 100.0 + mean[1]);
  const double widest = 0.5 * (cov[0] + cov[2]) + std::hypot(0.5 * (cov[0] - cov[2]), cov[1]);
  const auto moved = [&](int s) { return s * drift + std::sqrt(s * widest); };
  EXPECT_LE(moved(n), options.prediction_drift);
  EXPECT_GT(moved(n + 1), options.prediction_drift);
  // 0 predicts every scan; the cap holds.
  EXPECT_EQ(SearchFilter::scans_per_prediction(one, 100.0, FilterOptions{0.0, 3600}), 1);
  EXPECT_EQ(SearchFilter::scans_per_prediction(one, 100.0, FilterOptions{0.25, 7}), 7);
  EXPECT_THROW(FilterOptions({-0.1, 10}).validate(), std::invalid_argument);
  EXPECT_THROW(FilterOptions({0.25, 0}).validate(), std::invalid_argument);
}

TEST(PredictionBlocks, NStepKernelHasTheStepsExactMoments) {
  const KernelMotion raft(raft_drift(), ConvolutionMethod::automatic, false);  // a fixed grid
  const Grid g = Grid::centered(0.0, 0.0, 10000.0, 10000.0, 100.0);
  const int n = 30;
  const auto over = raft.transition_over(g, 0.0, 1.0, n);
  ASSERT_TRUE(over.has_value());
  const auto m = raft_drift().mean_velocity();
  const auto c = raft_drift().velocity_covariance();
  const auto mean = over->kernel->mean();
  const auto cov = over->kernel->covariance();
  EXPECT_NEAR(mean[0], n * m[0] / 100.0, 1e-9);
  EXPECT_NEAR(mean[1], n * m[1] / 100.0, 1e-9);
  // The covariance of the n steps' sum, or the least a kernel about that mean can have: the
  // tent's spread once, where composing n one-step kernels would add it n times.
  const double mx = n * m[0] / 100.0;
  const double floor_x = 1.01 * (mx - std::floor(mx)) * (1.0 - (mx - std::floor(mx)));
  EXPECT_NEAR(cov[0], std::max(n * c[0] / 1e4, floor_x), 1e-6);
  EXPECT_NEAR(cov[2], n * c[2] / 1e4, 0.5 * n * c[2] / 1e4);
  // Composed step by step, each step's sub-cell move spreads the mass again: across the drift
  // (no sub-cell move to excuse it) hundreds of times the true spread.
  const DisplacementKernel composed = repeated(raft.kernel(1.0, 100.0), n, kKernelTruncation);
  EXPECT_LT(cov[0], composed.covariance()[0]);
  EXPECT_GT(composed.covariance()[2], 100.0 * cov[2]);
  // A drift with diffusion: the Gaussian kernel of n dt itself.
  const KernelMotion gauss({0.3, 0.1}, {0.5, 0.0, 0.2});
  const auto g_over = gauss.transition_over(g, 0.0, 1.0, n);
  ASSERT_TRUE(g_over.has_value());
  EXPECT_EQ(g_over->kernel->weights(), gauss.kernel(n * 1.0, 100.0).weights());
  EXPECT_DOUBLE_EQ(g_over->frame_shift[0], n * 0.3);
  EXPECT_THROW((void)gauss.transition_over(g, 0.0, 1.0, 0), std::invalid_argument);
}

namespace {

//! The scenario's mission re-filtered along its tracks by a filter with `options`.
std::vector<StepRecord> refilter(const SearchProblem& problem, const MissionResult& flown,
                                 FilterOptions options, int* block) {
  std::vector<std::shared_ptr<const DetectionTable>> sensors;
  for (const auto& s : problem.searchers) sensors.push_back(s.detection);
  SearchFilter f(aged_prior(problem), problem.motion, sensors, options);
  std::vector<StepRecord> steps;
  const double dt = problem.options.dt;
  for (std::size_t k = 1; k <= flown.steps.size(); ++k) {
    std::vector<Scan> scans;
    for (std::size_t s = 0; s < flown.tracks.size(); ++s)
      if (flown.tracks[s].scanned[k - 1])
        scans.push_back(Scan{static_cast<double>(k) * dt, static_cast<int>(s), flown.tracks[s].poses[k]});
    f.predict(dt);
    steps.push_back(f.observe(scans));
  }
  *block = f.scans_per_prediction();
  return steps;
}

}  // namespace

TEST(PredictionBlocks, SlowDriftPodMatchesTheEveryScanFilter) {
  const Scenario s = load_scenario_file(std::string(CASTAWAY_SOURCE_DIR) + "/examples/raft-2h-greedy.yaml");
  const PreparedScenario p = prepare(s);
  const MissionResult flown = run_mission(p.problem, *p.planner);
  int block = 0, every = 0;
  const auto blocks = refilter(p.problem, flown, FilterOptions{}, &block);
  const auto each = refilter(p.problem, flown, FilterOptions{0.0, 1}, &every);
  EXPECT_GT(block, 20);
  EXPECT_EQ(every, 1);
  ASSERT_EQ(blocks.size(), flown.steps.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < blocks.size(); ++k) {
    // The mission's own filter is the block filter.
    ASSERT_EQ(blocks[k].cumulative_pod, flown.steps[k].cumulative_pod) << k;
    worst = std::max(worst, std::abs(blocks[k].cumulative_pod - each[k].cumulative_pod));
  }
  // P_k of the n-step filter within 0.5 % (absolute) of the every-scan filter's, over two hours.
  EXPECT_LT(worst, 5e-3) << "P_end " << blocks.back().cumulative_pod << " vs " << each.back().cumulative_pod;
  RecordProperty("worst_pod_difference", std::to_string(worst));
  std::printf("raft-2h: n = %d, P_end %.9f (blocks) %.9f (every scan), worst |ΔP_k| %.3g\n", block,
              blocks.back().cumulative_pod, each.back().cumulative_pod, worst);
}

TEST(PredictionBlocks, PaperDriftPredictsEveryScan) {
  const Scenario s =
      load_scenario_file(std::string(CASTAWAY_SOURCE_DIR) + "/examples/paper-drift-greedy.yaml");
  const PreparedScenario p = prepare(s);
  std::vector<std::shared_ptr<const DetectionTable>> sensors{p.problem.searchers.front().detection};
  SearchFilter f(aged_prior(p.problem), p.problem.motion, sensors);
  f.predict(p.problem.options.dt);
  EXPECT_EQ(f.scans_per_prediction(), 1);
}

TEST(PredictionBlocks, ScenarioKeysReachTheMissionsFilters) {
  const std::string path = std::string(CASTAWAY_SOURCE_DIR) + "/examples/raft-2h-greedy.yaml";
  const PreparedScenario p = prepare(load_scenario_file(path));
  const MissionResult flown = run_mission(p.problem, *p.planner);
  // The same file with blocks of at most 7 scans, and with prediction every scan.
  std::ifstream in(path);
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const auto with_mission_keys = [&](const std::string& keys) {
    const std::size_t at = text.find("\nmission:\n");
    EXPECT_NE(at, std::string::npos);
    std::string edited = text;
    edited.insert(at + 10, keys);
    return prepare(parse_scenario(edited, "raft.yaml"));
  };
  const PreparedScenario seven = with_mission_keys("  max_scans_per_prediction: 7\n");
  const PreparedScenario every = with_mission_keys("  prediction_drift: 0\n");
  EXPECT_EQ(seven.problem.options.filter.max_scans_per_prediction, 7);
  EXPECT_EQ(every.problem.options.filter.prediction_drift, 0.0);
  int n7 = 0, n1 = 0;
  const auto by_seven = refilter(p.problem, flown, FilterOptions{0.25, 7}, &n7);
  const auto by_every = refilter(p.problem, flown, FilterOptions{0.0, 3600}, &n1);
  EXPECT_EQ(n7, 7);
  EXPECT_EQ(n1, 1);
  // filter_tracks and the mission's own filter take the options of the scenario.
  const auto seven_tracks = filter_tracks(seven.problem, flown.tracks);
  const auto every_tracks = filter_tracks(every.problem, flown.tracks);
  ASSERT_EQ(seven_tracks.size(), by_seven.size());
  for (std::size_t k = 0; k < by_seven.size(); ++k) {
    ASSERT_EQ(seven_tracks[k].cumulative_pod, by_seven[k].cumulative_pod) << k;
    ASSERT_EQ(every_tracks[k].cumulative_pod, by_every[k].cumulative_pod) << k;
  }
  EXPECT_NE(by_seven.back().cumulative_pod, by_every.back().cumulative_pod);
  // The mission's own filter takes them: the search flies differently once it predicts every scan.
  EXPECT_NE(run_mission(every.problem, *every.planner).steps.back().cumulative_pod,
            flown.steps.back().cumulative_pod);
}

TEST(PredictionBlocks, TheWorkEstimateCountsOnePredictionABlock) {
  Scenario s = load_scenario_file(std::string(CASTAWAY_SOURCE_DIR) + "/examples/raft-2h-greedy.yaml");
  const WorkEstimate blocks = estimate_work(s);
  s.filter.prediction_drift = 0.0;
  const WorkEstimate every = estimate_work(s);
  // The two-hour raft predicts once every 44 scans: the estimate's filter share falls by as much,
  // the windows' share (the scans and the greedy planner's candidates) stays.
  std::printf("raft-2h estimate: %.3f s with blocks, %.3f s predicting every scan\n", blocks.mission_seconds,
              every.mission_seconds);
  EXPECT_LT(blocks.mission_seconds, 0.5 * every.mission_seconds);
  EXPECT_GT(blocks.mission_seconds, 0.0);
}
