#pragma once
//! Prediction engines: the belief convolved with a displacement kernel, Eq. (1).

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

#include "castaway/core/belief.hpp"
#include "castaway/core/kernel.hpp"
#include "castaway/core/motion.hpp"

namespace castaway {

enum class ConvolutionMethod {
  automatic,  //!< separable if the kernel factors, direct for small kernels, FFT otherwise
  direct,     //!< the plain sum over kernel offsets
  separable,  //!< two one-dimensional passes (the kernel must factor)
  fft,        //!< real-to-complex FFT (FFTW), plans reused per size
};

[[nodiscard]] std::string to_string(ConvolutionMethod method);

//! Convolves beliefs with kernels. Mass carried off the grid joins the belief's outside mass: it
//! is still probability, only no longer detectable. Holds FFTW plans and work buffers, reused while
//! the sizes stay the same; one Convolver is for one thread at a time.
class Convolver {
 public:
  Convolver();
  ~Convolver();
  Convolver(const Convolver&) = delete;
  Convolver& operator=(const Convolver&) = delete;

  //! Kernels with at most this many cells go to the direct sum under `automatic` (measured
  //! crossover with the FFT: about 45 cells on 256², 75 on 1024² grids; docs/performance.md).
  static constexpr int kDirectLimit = 64;

  void apply(Belief& belief, const DisplacementKernel& kernel,
             ConvolutionMethod method = ConvolutionMethod::automatic);
  [[nodiscard]] static ConvolutionMethod choose(const DisplacementKernel& kernel);

 private:
  struct Fft;
  std::unique_ptr<Fft> fft_;
  std::vector<double> scratch_;
};

//! A motion model given by a displacement kernel per step: wind drift (Eq. (18)), diffusion, or
//! drift with diffusion. Kernels are computed once per distinct dt and kept.
class KernelMotion final : public MotionModel {
 public:
  enum class Kind { wind_drift, gaussian };
  //! With `follow_drift` the grid moves with the mean drift velocity and the kernel only spreads
  //! the mass about it: a search that lasts while the target drifts kilometres keeps a grid sized
  //! to the uncertainty, and the mean motion is exact instead of diffusing over the cells.
  explicit KernelMotion(WindDrift drift, ConvolutionMethod method = ConvolutionMethod::automatic,
                        bool follow_drift = true);
  KernelMotion(std::array<double, 2> velocity, std::array<double, 3> diffusion,
               ConvolutionMethod method = ConvolutionMethod::automatic, bool follow_drift = true);

  void predict(Belief& belief, double dt) const override;
  [[nodiscard]] std::string name() const override;
  [[nodiscard]] std::unique_ptr<MotionModel> clone() const override;
  //! The kernel this model uses for a step of dt on cells of cell_size (relative to the frame).
  [[nodiscard]] const DisplacementKernel& kernel(double dt, double cell_size) const;
  [[nodiscard]] const DisplacementKernel* step_kernel(double dt, double cell_size) const override {
    return &kernel(dt, cell_size);
  }
  [[nodiscard]] std::array<double, 2> frame_velocity() const override { return frame_velocity_; }
  [[nodiscard]] bool follows_drift() const { return follow_; }

 private:
  Kind kind_;
  WindDrift drift_;
  std::array<double, 2> velocity_{0.0, 0.0};
  std::array<double, 3> diffusion_{0.0, 0.0, 0.0};
  ConvolutionMethod method_;
  bool follow_;
  std::array<double, 2> frame_velocity_{0.0, 0.0};
  mutable std::mutex mutex_;
  mutable std::map<std::pair<double, double>, DisplacementKernel> kernels_;
  mutable std::unique_ptr<Convolver> convolver_;
};

}  // namespace castaway
