#pragma once
// Internal to castaway::core: the beliefs of a decentralised search. Each searcher fuses its own
// scans and those the links bring it, each once, at the step it was made (mission.hpp,
// Communication).

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <span>
#include <vector>

#include "castaway/core/filter.hpp"
#include "castaway/core/mission.hpp"

namespace castaway::detail {

//! A message on a link: one searcher's scan and the plan it then held.
struct Message {
  Scan scan;
  int sent_step = 0;         //!< k of the scan
  std::vector<double> plan;  //!< its commands from step sent_step + 1 on
};

class TeamBeliefs {
 public:
  TeamBeliefs(const Belief& prior, const std::shared_ptr<const MotionModel>& motion,
              const std::vector<std::shared_ptr<const DetectionTable>>& sensors, const Communication& links,
              const FilterOptions& filter = {});

  //! After the scans of step k (all of the team's, in searcher order; `poses` where each searcher
  //! is now, `plans` what each holds from step k + 1 on): sends the messages, delivers those due,
  //! and brings every searcher's belief to step k. `team` is the full belief after step k, against
  //! which the divergences are measured.
  //! `each` runs f(s) for every searcher s, in any order or at once (each searcher's belief is its
  //! own).
  using ForEach = std::function<void(std::size_t, const std::function<void(std::size_t)>&)>;
  void step(int k, double dt, std::span<const Scan> scans, std::span<const Pose> poses,
            std::span<const std::vector<double>> plans, const Belief& team, const ForEach& each);

  //! Searcher s's belief after the last step.
  [[nodiscard]] const Belief& belief(std::size_t s) const;
  //! Searcher t's plan as searcher s last received it, from step `step` + 1 on (empty when none
  //! arrived).
  [[nodiscard]] std::vector<double> known_plan(std::size_t s, std::size_t t, int step) const;
  [[nodiscard]] const CommunicationRecord& record() const { return record_; }

 private:
  struct Own {
    SearchFilter settled;  //!< every scan made up to step settled_step fused
    int settled_step = 0;
    std::map<int, std::vector<Scan>> known;  //!< scans known of the steps after settled_step
    SearchFilter current;                    //!< settled brought to the last step (latency > 0)
    std::vector<Message> last_received;      //!< per other searcher (sent_step 0: none)
    //! The scans known of `step` (none when none is).
    [[nodiscard]] std::span<const Scan> known_of(int step) const;
  };
  Communication links_;
  std::vector<Own> own_;
  std::map<int, std::vector<std::pair<std::size_t, Message>>> in_flight_;  //!< by arrival step
  std::mt19937_64 rng_;
  CommunicationRecord record_;
  int steps_ = 0;
};

}  // namespace castaway::detail
