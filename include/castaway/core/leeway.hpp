#pragma once
//! The leeway of a drifting object: its motion through the water driven by the 10 m wind, by object
//! class, from the US Coast Guard's field experiments (Allen and Plourde 1999; Allen 2005).
//!
//! The model (docs/model.md, "Leeway"). For a wind U = (east, north) of speed U10 = |U| > 0, let
//! d̂ = U / U10 be the downwind direction (where the wind blows to) and r̂ the direction 90° clockwise
//! from d̂ seen from above: to the right of an observer looking downwind (wind towards north ⇒ r̂ is
//! east). An object on branch b moves at v = L_dw d̂ + L_cw r̂ with
//!   L_dw = a_dw U10 + b_dw + σ_dw s(U10) z_dw,   L_cw = a_b U10 + b_b + σ_b s(U10) z_cw,
//! (a, b, σ) the class's slope, offset and standard deviation for the downwind component and for
//! branch b's crosswind component (right: mostly a > 0, right of downwind; left: mostly a < 0), and
//! s(U10) = 1/2 + U10 / (2 kLeewaySdReferenceWind): the error is split evenly between the slope and the
//! offset (σ z / 20 per m/s on the slope, σ z / 2 on the offset, in the table's units), so its
//! standard deviation is the tabulated one at 10 m/s, half of it at calm and grows linearly with the
//! wind, as in OpenDrift's Leeway model and the operational model it comes from (Breivik and Allen
//! 2008). z_cw is standard normal; z_dw is standard normal truncated to keep the perturbed downwind
//! slope a_dw + σ_dw z_dw / (2 kLeewaySdReferenceWind) non-negative (no object sails upwind in a
//! strong wind; it removes more than 1 % of the draws only for PIW-1, PIW-2, LIFE-RAFT-NB-5 and
//! SEPIRB, 12 % at most, PIW-2).
//! An object draws (z_dw, z_cw) once, for its life, and keeps them when it jibes; jibing switches
//! its branch at `LeewayParameters::jibing_rate`. At calm (U10 = 0) the downwind direction is
//! undefined and the leeway is zero: mean, error and covariance alike.

#include <array>
#include <random>
#include <string>
#include <string_view>
#include <vector>

namespace castaway {

//! Wind speed at which the tabulated standard deviations hold [m/s].
inline constexpr double kLeewaySdReferenceWind = 10.0;

//! One leeway component, linear in the 10 m wind speed: slope U10 + offset, with an error whose
//! standard deviation is `sd` at U10 = kLeewaySdReferenceWind.
struct LeewayCoefficients {
  double slope = 0.0;   //!< leeway per unit wind speed (a fraction: 0.0096 for the table's 0.96 %)
  double offset = 0.0;  //!< leeway at zero wind (the regression's intercept) [m/s]
  double sd = 0.0;      //!< standard deviation of the leeway at 10 m/s wind [m/s]
};

//! Which side of downwind an object drifts to: right (clockwise from downwind, seen from above) or
//! left.
enum class LeewayBranch { right, left };

//! The other branch: where a jibe takes an object.
[[nodiscard]] constexpr LeewayBranch other_branch(LeewayBranch branch) {
  return branch == LeewayBranch::right ? LeewayBranch::left : LeewayBranch::right;
}

//! One object class of the leeway table, in SI units.
struct LeewayClass {
  std::string key;              //!< class name, e.g. "LIFE-RAFT-DB-11"
  int id = 0;                   //!< class number in the table (1–85)
  std::string description;      //!< what the object is, without the table's sub-class markers
  int depth = 0;                //!< 0 for a main class, 1–3 for a sub-class (`>`, `>>`, `>>>` in the table)
  LeewayCoefficients downwind;  //!< the downwind component
  LeewayCoefficients right;     //!< the crosswind component on the right branch
  LeewayCoefficients left;      //!< the crosswind component on the left branch

  //! The crosswind coefficients of a branch.
  [[nodiscard]] const LeewayCoefficients& crosswind(LeewayBranch branch) const {
    return branch == LeewayBranch::right ? right : left;
  }
  //! Throws ParameterError ("LeewayClass.downwind.slope", …) unless every coefficient is finite, the
  //! standard deviations are non-negative and the downwind slope is non-negative (the sampler's
  //! truncation needs it).
  void validate() const;
};

//! The 85 classes of data/leeway-classes.csv, embedded in the library at build time and parsed on
//! first use (safe from several threads), in the table's order.
[[nodiscard]] const std::vector<LeewayClass>& leeway_classes();

//! The class whose key is `key`, ignoring case. Throws ParameterError naming
//! LeewayParameters.object_class, with the three nearest keys by edit distance, for an unknown one.
[[nodiscard]] const LeewayClass& leeway_class(std::string_view key);

//! The leeway velocity of a branch in a wind as an affine function of an object's errors:
//! v = nominal + z_dw · per_downwind_error + z_cw · per_crosswind_error. All zero at calm.
struct LeewayResponse {
  std::array<double, 2> nominal{};              //!< v at z = 0: the regression's leeway [m/s]
  std::array<double, 2> per_downwind_error{};   //!< ∂v/∂z_dw = σ_dw s(U10) d̂ [m/s]
  std::array<double, 2> per_crosswind_error{};  //!< ∂v/∂z_cw = σ_b s(U10) r̂ [m/s]
};

//! The response of class `c` on `branch` to the 10 m wind `wind` (east, north) [m/s].
[[nodiscard]] LeewayResponse leeway_response(const LeewayClass& c, LeewayBranch branch,
                                             std::array<double, 2> wind);

//! The deterministic leeway (errors zero): L_dw d̂ + L_cw r̂ (east, north) [m/s] in the 10 m wind
//! `wind` (east, north) [m/s]; zero at calm.
[[nodiscard]] std::array<double, 2> leeway_velocity(const LeewayClass& c, LeewayBranch branch,
                                                    std::array<double, 2> wind);

//! Moments of an object's downwind error z_dw (a standard normal truncated below at
//! −2 kLeewaySdReferenceWind a_dw / σ_dw; z_cw is standard normal).
struct LeewayErrorMoments {
  double downwind_mean = 0.0;      //!< E[z_dw]
  double downwind_variance = 1.0;  //!< Var[z_dw]
  double downwind_lower = 0.0;     //!< the truncation point; −infinity when σ_dw = 0
};

//! The moments of class `c`'s downwind error.
[[nodiscard]] LeewayErrorMoments leeway_error_moments(const LeewayClass& c);

//! The mean leeway velocity of the objects of class `c` on `branch` in the wind `wind` (east, north)
//! [m/s]: the deterministic leeway plus E[z_dw] · per_downwind_error.
[[nodiscard]] std::array<double, 2> mean_leeway_velocity(const LeewayClass& c, LeewayBranch branch,
                                                         std::array<double, 2> wind);

//! The covariance {xx, xy, yy} [m²/s²] of the leeway velocity of the objects of class `c` on `branch`
//! in the wind `wind` (east, north) [m/s]: Var[z_dw] e_dw e_dwᵀ + e_cw e_cwᵀ with e the response's
//! per-error vectors. Errors are persistent, so an object's displacement over a time T of constant
//! wind has T² times this covariance (not T times: its leeway is not a diffusion).
[[nodiscard]] std::array<double, 3> leeway_velocity_covariance(const LeewayClass& c, LeewayBranch branch,
                                                               std::array<double, 2> wind);

//! The object class and how often an object jibes.
struct LeewayParameters {
  //! Limit of validate(): a jibe a minute on average. Faster, the two branches mix within any time
  //! step of a search and stop being branches (at the default an object keeps its side a day on average).
  static constexpr double kMaxJibingRate = 1.0 / 60.0;
  //! Default jibing rate: 4 % per hour, the rate the leeway data give (../shared/data/README.md) [1/s].
  static constexpr double kDefaultJibingRate = 0.04 / 3600.0;

  //! A key of leeway_classes(), any case; the default is the general deep-ballast life raft.
  std::string object_class = "LIFE-RAFT-DB-10";
  double jibing_rate = kDefaultJibingRate;  //!< rate of switching branch [1/s]
  //! Throws ParameterError naming LeewayParameters.object_class (unknown, with the nearest keys) or
  //! LeewayParameters.jibing_rate (must be finite in [0, kMaxJibingRate] 1/s).
  void validate() const;
  //! The class named by object_class (throws as validate() for an unknown one).
  [[nodiscard]] const LeewayClass& leeway_class() const { return castaway::leeway_class(object_class); }
};

//! The probability 1 − exp(−rate dt) that an object jibes at least once within dt [s] at `jibing_rate`
//! [1/s] (a Poisson process; an odd number of jibes switches the branch, but over a step short beside
//! 1/rate the difference is of order (rate dt)²). Throws std::invalid_argument unless rate and dt are
//! finite and non-negative.
[[nodiscard]] double jibe_probability(double jibing_rate, double dt);

//! One simulated object: its branch and its errors, drawn once for its life (see the file's comment).
struct LeewayObject {
  LeewayBranch branch = LeewayBranch::right;
  double downwind_error = 0.0;   //!< z_dw: standard normal, truncated (LeewayErrorMoments)
  double crosswind_error = 0.0;  //!< z_cw: standard normal

  //! Its leeway velocity (east, north) [m/s] as an object of class `c` in the 10 m wind `wind`
  //! (east, north) [m/s]; zero at calm.
  [[nodiscard]] std::array<double, 2> velocity(const LeewayClass& c, std::array<double, 2> wind) const;
  //! One step of jibing: switches the branch when `uniform` (a draw in [0, 1)) is below
  //! `probability` (jibe_probability(rate, dt)); returns whether it jibed. The errors stay.
  bool step_branch(double probability, double uniform);
};

//! Draws an object of class `c` on `branch`: z_cw from N(0, 1), z_dw from N(0, 1) by rejection of
//! the draws below the truncation point (at most half of them, since a_dw >= 0). Throws as
//! c.validate().
[[nodiscard]] LeewayObject sample_leeway_object(const LeewayClass& c, LeewayBranch branch,
                                                std::mt19937_64& rng);
//! Draws an object of class `c` on a branch chosen with probability 1/2 each, then as above.
[[nodiscard]] LeewayObject sample_leeway_object(const LeewayClass& c, std::mt19937_64& rng);

}  // namespace castaway
