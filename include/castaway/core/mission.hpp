#pragma once
//! A whole search: plan, move, predict, scan, record — the data flow of the design guide.

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "castaway/core/area.hpp"
#include "castaway/core/filter.hpp"
#include "castaway/core/planner.hpp"
#include "castaway/core/searcher.hpp"

namespace castaway {

struct MissionProgress {
  int step = 0;
  int total_steps = 0;
  double cumulative_pod = 0.0;
  double elapsed_seconds = 0.0;
};

struct MissionOptions {
  //! Limits of validate(). 10^7 s is 115 days, longer than anyone survives adrift; an hour between
  //! scans is the longest period over which one drift step (Eq. (18)) still makes sense.
  static constexpr double kMaxDuration = 1e7;  //!< [s]
  static constexpr double kMaxDt = 3600.0;     //!< [s]
  //! Most scans, round(duration / dt): a log of 10^7 steps takes about 1 GB.
  static constexpr int kMaxScans = 10'000'000;
  //! Most snapshot times: each keeps a copy of the belief.
  static constexpr std::size_t kMaxSnapshots = 1000;

  double duration = 300.0;                               //!< search time [s]
  double dt = 1.0;                                       //!< scan period [s]
  std::vector<double> snapshot_times;                    //!< times at which to keep a copy of the belief [s]
  std::function<void(const MissionProgress&)> progress;  //!< called after every step if set
  //! When set and raised (e.g. by a signal handler), the mission stops before its next scan and
  //! planners return their best plan so far; the result is marked `interrupted`.
  const std::atomic<bool>* stop = nullptr;
  //! Threads a decentralised search may use for its searchers' filters and plans, which are
  //! independent of one another (0: one per core, at most one per searcher). The results are the
  //! same for any count. A centralised search plans on one thread.
  int threads = 0;
  static constexpr int kMaxThreads = 256;
  //! How often the filters predict (prediction blocks): the mission's filter, a decentralised
  //! team's beliefs and filter_tracks() all use these.
  FilterOptions filter;
  //! Throws std::invalid_argument naming the field unless duration and dt are within their limits
  //! and give between 1 and kMaxScans scans.
  void validate() const;
  //! The number of scans the mission flies, round(duration / dt), computed in double and checked
  //! to lie in [1, kMaxScans] before it is converted (throws as validate() does).
  [[nodiscard]] int scans() const;
};

//! The scan whose result holds at `time` [s]: the last at or before it, k = floor(time / dt) (to
//! 1e-9 of a scan, so that 0.3 s is the third scan of 0.1 s). Report and snapshot times are counted
//! this way everywhere: P by time t, the belief at time t.
[[nodiscard]] long long scan_at_or_before(double time, double dt);

struct BeliefSnapshot {
  double time = 0.0;  //!< [s]
  int step = 0;
  Belief belief;  //!< posterior after the scan at `time`
};

//! What one searcher flew.
struct Track {
  std::string searcher;            //!< the searcher's name
  std::vector<Pose> poses;         //!< K + 1 poses, the start first
  std::vector<double> turn_rates;  //!< K commands [rad/s] (0 while it does not fly)
  //! K flags: whether it flew step k and scanned at its end (false before its launch and after
  //! its endurance).
  std::vector<bool> scanned;
  //! K shares of each step's p_k [probability]: p_k split over the searchers that scanned in
  //! proportion to the mass each would have detected alone (SearchFilter::observe). They sum to
  //! p_k over the team, and to P_K over the mission.
  std::vector<double> detected;
  //! Σ detected: this searcher's share of the team's P_K.
  [[nodiscard]] double detected_total() const;
};

//! What a searcher of a decentralised search knows of the others' plans when it plans.
enum class PlanKnowledge {
  //! It plans for the whole team on its own belief (the others from where they are, warm-started
  //! from its own last team plan) and flies its own part: with perfect links every searcher holds
  //! the team's belief and makes the centralised plan.
  joint,
  last_received,  //!< the plan in the last message received from each (held past its end)
  none,           //!< nothing: it keeps apart from their positions, assuming them straight on
};

[[nodiscard]] std::string to_string(PlanKnowledge knowledge);

//! The links of a decentralised search. Each searcher runs its own filter on its own scans and
//! those it receives, and plans on that belief; no node is central. After every scan each
//! searcher sends each other one message: its scan (time, pose: what the receiver needs to apply
//! its likelihood) and its plan. A message is lost when the receiver is farther than `range`
//! when it is sent, or at random with probability `loss` (seeded); it arrives `latency` scans
//! after it was sent, and is fused at the time the scan was made (the receiver re-filters the
//! last `latency` steps). Positions are known apart from this link (`positions_known`, as from
//! ADS-B transponders), so that the separation is kept.
struct Communication {
  static constexpr int kMaxLatency = 1000;  //!< [scans]: each searcher keeps this many steps' scans
  double range = std::numeric_limits<double>::infinity();  //!< [m]
  double loss = 0.0;                                       //!< probability a message is lost
  int latency = 0;                                         //!< [scans]
  std::uint64_t seed = 1;                                  //!< of the losses
  PlanKnowledge plans = PlanKnowledge::joint;
  //! Whether each searcher knows where the others are (as from transponders, outside this link)
  //! and keeps apart from them. False: it plans as if alone (no communication of any kind; the
  //! separation is then not kept, and MissionResult::least_separation says how close they came).
  bool positions_known = true;
  //! Throws std::invalid_argument naming the field: range > 0, loss in [0, 1], latency in
  //! [0, kMaxLatency].
  void validate() const;
};

//! What the links of a decentralised search did, and what they cost the searchers' beliefs.
struct CommunicationRecord {
  long long sent = 0;          //!< messages sent (one per scan and receiver)
  long long delivered = 0;     //!< arrived within the mission
  long long out_of_range = 0;  //!< lost: the receiver was beyond range
  long long dropped = 0;       //!< lost at random
  //! Per searcher: the largest total-variation distance, over the mission, between its belief
  //! and the team's belief from every scan (0: it knew all the team knew).
  std::vector<double> max_divergence;
  //! Per searcher: the same distance after the last scan.
  std::vector<double> final_divergence;
};

struct MissionResult {
  std::vector<StepRecord> steps;  //!< one per scan of the team, k = 1..K
  std::vector<Track> tracks;      //!< one per searcher, in the team's order
  std::vector<BeliefSnapshot> snapshots;
  MeanTimeToDetection mttd;
  int plans = 0;
  int evaluations = 0;
  double planning_seconds = 0.0;
  double filter_seconds = 0.0;
  double wall_seconds = 0.0;
  bool interrupted = false;  //!< stopped on request before the planned duration
  //! Of a decentralised search only.
  std::optional<CommunicationRecord> communication;
  //! The least distance between two flying searchers at any scan [m] (infinite for a team of one).
  double least_separation = std::numeric_limits<double>::infinity();
  //! K + 1 origins {x_min, y_min} of the belief's grid, the start first [m]: the grid moves when
  //! it follows the target's mean drift.
  std::vector<std::array<double, 2>> grid_origins;
  //! SearchProblem::prior_on_land: the share of the prior removed as lying on land.
  double prior_on_land = 0.0;
  //! Commands flown other than the planner's because the planner's broke the safe-orbit rule of
  //! the no-fly zones (NoFlyGuard::keep_clear), over the team and the mission.
  long long no_fly_corrections = 0;
  //! Of those, the steps where no command was admitted (a start too near a zone): the one that
  //! broke the rule least was flown.
  long long no_fly_trapped = 0;
  //! The share of the final belief's mass in each layer of a layered motion model (LeewayDrift:
  //! right branch, left branch, stranded), of the probability still undetected; empty with one layer.
  std::vector<double> final_layer_shares;
  //! Whether the grid moved during the mission.
  [[nodiscard]] bool grid_moved() const {
    return !grid_origins.empty() && grid_origins.back() != grid_origins.front();
  }
  //! The track of one searcher (throws std::out_of_range for another index).
  [[nodiscard]] const Track& track(std::size_t searcher = 0) const { return tracks.at(searcher); }
  [[nodiscard]] double cumulative_pod_at(double time) const;  //!< P at the scan at or before time
  //! Whether P by `time` [s] is known: every scan up to `time` was flown (an interrupted mission
  //! stops short; its next scan, one period after its last, would have come after `time`).
  [[nodiscard]] bool reached(double time) const {
    if (!interrupted) return true;
    return !steps.empty() && steps.back().time + steps.front().time > time + 1e-9 * (1.0 + time);
  }
};

//! A whole search problem: what is known of the target (the prior and how it moves), the team
//! that looks for it, and the mission's timing. Flown by run_mission, evaluated by
//! evaluate_mission.
struct SearchProblem {
  //! Limit of validate(): a week, the longest a datum is worth searching from [s].
  static constexpr double kMaxPriorAge = 7.0 * 86400.0;

  Belief prior;
  std::shared_ptr<const MotionModel> motion;
  std::vector<Searcher> searchers;  //!< the team, at least one
  MissionOptions options;
  //! Least distance between two flying searchers at every scan [m]; 0 disables the constraint.
  //! Planners keep to it where they can (a team of one has nothing to keep apart from).
  double separation = kDefaultSeparation;
  static constexpr double kDefaultSeparation = 150.0;  //!< [m]
  static constexpr double kMaxSeparation = 1e5;        //!< [m], 100 km
  //! Set: a decentralised search over these links (each searcher plans on its own belief);
  //! empty: one shared belief, on which the planner plans for the whole team.
  std::optional<Communication> communication{};
  //! How long before the first scan's period the prior holds [s] (the datum's time before the
  //! search starts): the belief is predicted over it, in steps of options.dt on the mission clock
  //! from −prior_age to 0, before the first scan; the Monte Carlo truth drifts over it too.
  double prior_age = 0.0;
  //! The land of a coast (null: none). Aircraft may overfly it; the prior's mass on it is removed
  //! where the problem is composed (remove_land), and drifting mass strands at it (motion models).
  std::shared_ptr<const Area> land{};
  //! Zones no searcher may enter where they apply at its altitude: every planner keeps to the
  //! safe-orbit rule (NoFlyGuard), and run_mission corrects any command flown that breaks it.
  std::vector<NoFlyZone> no_fly{};
  //! The share of the prior's mass that lay on land and was removed before the search (remove_land's
  //! result, kept by whoever composed the problem, reported as MissionResult::prior_on_land).
  double prior_on_land = 0.0;
  //! When the distress began, as a window after the datum's time [s]: the object sat at the datum
  //! (the prior) until it began to drift at a time uniform in [−prior_age, −prior_age +
  //! distress_window] on the mission clock, the window ending by the search's start. 0: it drifted
  //! from the datum's time. aged_prior lets the prior's mass enter the drifting belief at a uniform
  //! rate over the window; the Monte Carlo truth draws each object's start in it. LeewayDrift
  //! counts its errors from the window's start (LeewayDriftParameters::drift_start).
  double distress_window = 0.0;
  //! Throws std::invalid_argument naming the field: valid options and searchers with distinct
  //! names, each launched before the mission ends, a motion model, a prior with cells and an age
  //! in [0, kMaxPriorAge], a distress window in [0, prior_age], a separation in [0, kMaxSeparation]
  //! that the searchers flying from the start already keep, valid no-fly zones and no searcher
  //! starting inside one that applies at its altitude (naming Searcher.start, the searcher and the
  //! zone), and prior_on_land in [0, 1).
  void validate() const;
};

//! The least distance between two of `poses` whose `flying` flag is set [m]; infinite for fewer
//! than two.
[[nodiscard]] double least_separation(std::span<const Pose> poses, const std::vector<bool>& flying);

//! The steps {start time, length} [s] the prior is predicted in over its age, on the mission
//! clock: from −prior_age in steps of dt, the last one shorter when the age is not a multiple of dt.
[[nodiscard]] std::vector<std::array<double, 2>> prior_age_steps(double prior_age, double dt);

//! The prior predicted over problem.prior_age (prior_age_steps): the belief the first scan's
//! period starts from. With a distress window W, the undrifted prior U and a drifting belief B
//! (empty at first, on the prior's grid): each step that starts within the window first moves the
//! share (part of the step within the window) / W of the prior from U into B, as objects that have
//! not yet moved (Belief::add_new_mass with MotionModel::new_object_shares), then predicts B over
//! the step; the steps after the window predict B alone. Mass that enters during a step is
//! predicted over the whole step: its mean runs ahead by up to dt / 2 of drift. Window 0: the
//! prior predicted over every step, as without a window.
[[nodiscard]] Belief aged_prior(const SearchProblem& problem);

//! Flies `problem` with `planner`: plan → advance → predict → observe → record → snapshot. A
//! centralised problem (no `communication`) is flown by a Mission, one step after another.
[[nodiscard]] MissionResult run_mission(const SearchProblem& problem, Planner& planner);

//! A centralised search (one shared belief) flown one step at a time by its caller: the stages of
//! run_mission, each a call, for research loops and learning environments. A step is advance
//! (the searchers fly their commands), predict (the belief over the step, Eq. (1)) and observe
//! (the scans at its end, none detecting, Eq. (2)–(9)); advance and predict in either order,
//! observe last. plan() may come before any step. A loop that plans whenever needs_plan() says
//! so, with a planner reset() first, gives run_mission's result to the last bit.
class Mission {
 public:
  //! Throws std::invalid_argument as problem.validate() does, and for a decentralised problem
  //! (one with `communication`: run_mission flies those).
  explicit Mission(SearchProblem problem);
  ~Mission();
  Mission(Mission&&) noexcept;
  Mission& operator=(Mission&&) noexcept;

  [[nodiscard]] const SearchProblem& problem() const;
  [[nodiscard]] int step() const;         //!< scans observed so far, k
  [[nodiscard]] int total_steps() const;  //!< K = problem().options.scans()
  [[nodiscard]] bool done() const { return step() >= total_steps(); }
  //! Of the belief [s]: k · dt between steps, (k + 1) · dt once the next step is predicted.
  [[nodiscard]] double time() const;
  //! The filter: its belief (unnormalised, SearchFilter::belief) and detection bookkeeping.
  [[nodiscard]] const SearchFilter& filter() const;
  //! Where each searcher is now, in the team's order.
  [[nodiscard]] std::span<const Pose> poses() const;
  //! Whether searcher `s` flies the next step (Searcher::flies; throws std::out_of_range).
  [[nodiscard]] bool flies(std::size_t s) const;
  //! Whether run_mission would ask `planner` for a plan before the next step: none yet, the
  //! last one flown to its end, or its replan_period() reached.
  [[nodiscard]] bool needs_plan(const Planner& planner) const;
  //! Asks `planner` for the team's plan from the current belief and poses, as run_mission does
  //! (the previous plan's remainder as warm starts, the filter's prediction over the next step,
  //! the problem's separation, no-fly zones and stop flag); the next steps fly it. Throws
  //! std::logic_error within a step (after advance or predict) or for a plan of the wrong shape.
  Plan plan(Planner& planner);
  //! Flies the next command of the current plan (held past its end); throws std::logic_error
  //! without one.
  void advance();
  //! Flies `turn_rates` [rad/s], one per searcher, in place of the plan (which they replace):
  //! each clamped to the vehicle's limit and corrected by the no-fly rule as run_mission does;
  //! a searcher that does not fly this step stays. Throws std::invalid_argument for another count
  //! or a turn rate that is not finite, and std::logic_error when the step already flew or the
  //! mission is over.
  void advance(std::span<const double> turn_rates);
  //! The filter's prediction over the step (SearchFilter::predict). Throws std::logic_error when
  //! the step was already predicted or the mission is over.
  void predict();
  //! The scans of the searchers that flew the step, from where they now are, none detecting: the
  //! step's record, its shares per searcher and any snapshot are kept. Throws std::logic_error
  //! unless the step was advanced and predicted.
  const StepRecord& observe();
  //! Information from outside the team's scans, between steps (the search console's operator
  //! inputs): SearchFilter::mix_in and SearchFilter::weigh on the mission's belief, whose grid
  //! (filter().belief().grid(), which moves with a drifting target) the cells must be on. Throw
  //! std::logic_error within a step (after advance or predict) and as the filter's do.
  void mix_in(std::span<const double> cells, double outside, double weight);
  double weigh(std::span<const double> likelihood, double outside_likelihood);
  //! needs_plan() says yes until the next plan(): the team is planned again before the next step.
  void request_plan();
  //! A searcher joins the team between steps. Its launch time is at the next step's start at the
  //! earliest (an earlier one is moved there); its track holds its start for the steps before.
  //! The current plan is dropped (needs_plan(); reset() the planner: the team changed). Throws
  //! std::invalid_argument as SearchProblem::validate() does for the team with it (a name taken,
  //! a start inside a no-fly zone) and std::logic_error within a step, changing nothing.
  void add_searcher(Searcher searcher);
  //! Searcher `s` stops searching from the next step on (its endurance ends now: it neither moves
  //! nor scans again, and planners know it); its track stays. Throws std::out_of_range for an
  //! unknown searcher and std::logic_error within a step.
  void end_search(std::size_t s);
  //! What was flown so far (tracks, steps, snapshots, timings); mttd is that of the steps so far.
  [[nodiscard]] const MissionResult& result() const;
  //! The result, the mission's record handed over (mttd and wall time set; `interrupted` when it
  //! ends before its last step). The mission is then spent: any further call but problem() throws
  //! std::logic_error.
  [[nodiscard]] MissionResult finish();

 private:
  struct State;
  std::unique_ptr<State> state_;
  State& live(const char* call);
  [[nodiscard]] const State& live(const char* call) const;
};

//! The filter's record of `problem`'s team flying `tracks` (one per searcher of problem.searchers,
//! in order, each of K + 1 poses and K scanned flags, K = problem.options.scans()), without
//! planning: from aged_prior, each step k predicts over dt, then observes the scans at k · dt of the
//! searchers whose flag k is set, from their pose k, as run_mission does. Re-filtering
//! run_mission's own tracks gives its steps to the last bit; other tracks (an autopilot's route,
//! a track flown by hand) say what they would have found. Throws std::invalid_argument for a
//! wrong number of tracks, poses or flags (and as problem.validate() does).
[[nodiscard]] std::vector<StepRecord> filter_tracks(const SearchProblem& problem,
                                                    std::span<const Track> tracks);

}  // namespace castaway
