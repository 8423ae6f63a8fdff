#include "team_beliefs.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace castaway::detail {

namespace {

//! Total-variation distance between two beliefs on one grid (the outside mass included), each
//! normalised (a filter's belief is kept unnormalised between its predictions).
double total_variation(const Belief& a, const Belief& b) {
  const auto& ma = a.cell_mass();
  const auto& mb = b.cell_mass();
  if (ma.size() != mb.size()) return 1.0;
  const double ta = a.total_mass(), tb = b.total_mass();
  const double ka = ta > 0.0 ? 1.0 / ta : 1.0, kb = tb > 0.0 ? 1.0 / tb : 1.0;
  double sum = std::abs(ka * a.outside_mass() - kb * b.outside_mass());
  for (std::size_t c = 0; c < ma.size(); ++c) sum += std::abs(ka * ma[c] - kb * mb[c]);
  return 0.5 * sum;
}

void insert_in_order(std::vector<Scan>& scans, const Scan& scan) {
  const auto at = std::upper_bound(scans.begin(), scans.end(), scan,
                                   [](const Scan& a, const Scan& b) { return a.searcher < b.searcher; });
  scans.insert(at, scan);
}

}  // namespace

TeamBeliefs::TeamBeliefs(const Belief& prior, const std::shared_ptr<const MotionModel>& motion,
                         const std::vector<std::shared_ptr<const DetectionTable>>& sensors,
                         const Communication& links, const FilterOptions& filter)
    : links_(links), rng_(links.seed) {
  links_.validate();
  const std::size_t n = sensors.size();
  own_.reserve(n);
  for (std::size_t s = 0; s < n; ++s)
    own_.push_back(Own{SearchFilter(prior, motion, sensors, filter),
                       0,
                       {},
                       SearchFilter(prior, motion, sensors, filter),
                       std::vector<Message>(n)});
  record_.max_divergence.assign(n, 0.0);
  record_.final_divergence.assign(n, 0.0);
}

const Belief& TeamBeliefs::belief(std::size_t s) const {
  const Own& o = own_.at(s);
  return links_.latency > 0 && steps_ > 0 ? o.current.belief() : o.settled.belief();
}

std::vector<double> TeamBeliefs::known_plan(std::size_t s, std::size_t t, int step) const {
  const Message& m = own_.at(s).last_received.at(t);
  if (m.sent_step == 0 || m.plan.empty()) return {};
  // Received at sent_step: its first command is for step sent_step + 1.
  const std::size_t past = static_cast<std::size_t>(std::max(0, step - m.sent_step));
  if (past >= m.plan.size()) return {m.plan.back()};
  return {m.plan.begin() + static_cast<std::ptrdiff_t>(past), m.plan.end()};
}

std::span<const Scan> TeamBeliefs::Own::known_of(int step) const {
  const auto it = known.find(step);
  return it != known.end() ? std::span<const Scan>(it->second) : std::span<const Scan>{};
}

void TeamBeliefs::step(int k, double dt, std::span<const Scan> scans, std::span<const Pose> poses,
                       std::span<const std::vector<double>> plans, const Belief& team, const ForEach& each) {
  const std::size_t n = own_.size();
  ++steps_;
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  // Send: each scan to every other searcher, in a fixed order (the losses are reproducible).
  for (const Scan& scan : scans) {
    const auto from = static_cast<std::size_t>(scan.searcher);
    for (std::size_t to = 0; to < n; ++to) {
      if (to == from) continue;
      ++record_.sent;
      const double draw = uniform(rng_);  // drawn for every message, so that range does not shift the stream
      if (std::hypot(poses[from].x - poses[to].x, poses[from].y - poses[to].y) > links_.range) {
        ++record_.out_of_range;
        continue;
      }
      if (draw < links_.loss) {
        ++record_.dropped;
        continue;
      }
      in_flight_[k + links_.latency].emplace_back(to, Message{scan, k, plans[from]});
    }
  }
  for (const Scan& scan : scans)
    insert_in_order(own_[static_cast<std::size_t>(scan.searcher)].known[k], scan);
  // Deliver what is due: each scan joins the step it was made at.
  if (auto due = in_flight_.find(k); due != in_flight_.end()) {
    for (auto& [to, message] : due->second) {
      ++record_.delivered;
      Own& o = own_[to];
      insert_in_order(o.known[message.sent_step], message.scan);
      Message& last = o.last_received[static_cast<std::size_t>(message.scan.searcher)];
      if (message.sent_step >= last.sent_step) last = std::move(message);
    }
    in_flight_.erase(due);
  }
  // Every scan made up to step k − latency has arrived (or never will): those steps are settled.
  const int settle_to = k - links_.latency;
  each(n, [&](std::size_t s) {
    Own& o = own_[s];
    while (o.settled_step < settle_to) {
      ++o.settled_step;
      o.settled.predict(dt);
      (void)o.settled.observe(o.known_of(o.settled_step));
      o.known.erase(o.settled_step);
    }
    if (links_.latency > 0) {
      // The recent steps, from the settled belief, with what is known of them so far: the filter's
      // own operations in its own order, so that equal knowledge gives equal beliefs to the bit.
      o.current.resume_from(o.settled);
      for (int step = o.settled_step + 1; step <= k; ++step) {
        o.current.predict(dt);
        (void)o.current.observe(o.known_of(step));
      }
    }
    const double d = total_variation(belief(s), team);
    record_.max_divergence[s] = std::max(record_.max_divergence[s], d);
    record_.final_divergence[s] = d;
  });
}

}  // namespace castaway::detail
