#pragma once
//! The gradient of a rollout's utility with respect to its turn rates: the adjoint (reverse
//! accumulation) of the rollout of a stationary target, for gradient-based plan refinement.

#include <cstdint>
#include <span>
#include <vector>

#include "castaway/core/belief.hpp"
#include "castaway/core/objective.hpp"
#include "castaway/core/vehicle.hpp"

namespace castaway {

//! ∂J/∂x and ∂J/∂y of one pose of a rollout [1/m] (of J's units per metre).
struct PoseGradient {
  double x = 0.0;
  double y = 0.0;
};

//! d sinc(a)/da = (a cos a − sin a) / a², by its Taylor series near zero, where the difference
//! cancels.
[[nodiscard]] double sinc_derivative(double a);

//! The derivative of advance(pose, u, speed, dt) with respect to the heading before the step and
//! the turn rate (the position does not enter: ∂x'/∂x = ∂y'/∂y = 1, ∂θ'/∂θ = 1, ∂θ'/∂u = dt).
struct AdvanceJacobian {
  double dx_dheading = 0.0, dy_dheading = 0.0;  //!< [m/rad]
  double dx_dturn = 0.0, dy_dturn = 0.0;        //!< [m s/rad]
};
[[nodiscard]] AdvanceJacobian advance_jacobian(double heading, double turn_rate, double speed, double dt);

//! Rolls out candidate plans on a stationary target, as RolloutEngine does (the same scans, the
//! same outcome up to rounding), and returns the utility's gradient with respect to every turn
//! rate of every searcher. The forward pass records each scan's window (the cells, their
//! likelihood P, its derivative with respect to the sensor's position and the mass before the
//! scan); the reverse pass carries λ_k = ∂J/∂m_k, the sensitivity of the utility to the
//! undetected mass after scan k:
//!   λ_{k−1} = w_k P_k + (1 − P_k) λ_k,   ∂J/∂P_k = m_{k−1} (w_k − λ_k),
//! with w_k the weight of the scan's detections in the utility (J_P: 1; J_T: dt times the steps
//! left after it), all relative to the current undetected mass. The tabulated likelihood is
//! piecewise linear in r², so its derivative is the segment's slope × ∂r²/∂(x, y): exact for the
//! computed function between nodes (a window's edge, where it drops to zero, has no derivative).
class StaticRolloutGradient {
 public:
  //! `team` in the order its scans apply; `time` of `belief` [s]. Keeps references to `belief` and
  //! the searchers' tables: they must outlive it, and are only read (several may share them
  //! across threads).
  StaticRolloutGradient(const Belief& belief, std::vector<RolloutSearcher> team, double time, double dt);

  //! The outcome of flying `controls` (one sequence per searcher, all of one length); afterwards
  //! pose_gradient(s) holds ∂utility/∂(x, y) of each of searcher s's poses for `objective`.
  RolloutOutcome evaluate(std::span<const std::span<const double>> controls, Objective objective);
  //! ∂utility/∂(x_n, y_n) of searcher `s`'s pose after step n, from the last evaluate(); a caller
  //! may add the gradient of its own terms of the poses (a penalty) before turn_rate_gradient().
  [[nodiscard]] std::span<PoseGradient> pose_gradient(std::size_t s) { return pose_gradient_[s]; }
  //! ∂/∂u_n of the terms whose pose gradients pose_gradient(s) holds, for searcher `s` flying
  //! `turn_rates` (those of the last evaluate()), through the chain of advance(): steps it does
  //! not fly get 0.
  void turn_rate_gradient(std::size_t s, std::span<const double> turn_rates, std::span<double> gradient);

 private:
  //! Makes room for `count` recorded cells.
  void reserve_cells(std::size_t count);
  struct Scan {
    std::size_t searcher, step;
    std::size_t begin;               // its first cell
    std::size_t first_run, end_run;  // its runs of cells
    double weight;
  };
  const Belief& belief_;
  std::vector<RolloutSearcher> team_;
  double time_, dt_;
  double total_;
  std::vector<double> mass_;     // the undetected mass, the belief's outside the last windows
  std::vector<double> adjoint_;  // λ, zero outside the cells a reverse pass touched
  // Each scan's window cells as runs of consecutive grid cells, their fields one array each, in
  // single precision: the gradient needs far fewer digits than the utility (computed in double on
  // the way forward), and the reverse pass reads 16 bytes a cell.
  struct Run {
    std::uint32_t first;  // the grid index of its first cell
    int count;            // consecutive cells
  };
  std::vector<Run> runs_;
  std::vector<float> cell_detection_;           // P(D | cell)
  std::vector<float> cell_mass_;                // undetected mass before the scan
  std::vector<float> cell_dp_dx_, cell_dp_dy_;  // ∂P/∂(sensor x, y) [1/m]
  std::size_t cell_count_ = 0;                  // cells recorded by the last evaluate()
  std::vector<double> scratch_;                 // one run of cells: dx [m], slopes, removed mass
  std::vector<Scan> scans_;
  std::vector<Pose> poses_;
  std::vector<std::vector<PoseGradient>> pose_gradient_;
};

}  // namespace castaway
