#pragma once
//! Convolution of a belief with a displacement kernel: the uniform fast path of a transition.

#include <memory>
#include <string>
#include <vector>

#include "castaway/core/belief.hpp"
#include "castaway/core/kernel.hpp"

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

  //! Replaces the belief's masses by their convolution with `kernel`, all of it (the outside mass
  //! too) times `scale` > 0: a filter normalises in the same pass. Notes the new grid mass
  //! (Belief::note_grid_mass), summed as the cells are written. Throws std::invalid_argument for
  //! a scale that is not a finite number > 0 or a separable method with a kernel that does not factor.
  void apply(Belief& belief, const DisplacementKernel& kernel,
             ConvolutionMethod method = ConvolutionMethod::automatic, double scale = 1.0);
  //! apply() reading the masses of `from` and writing `to`, which must already have their grid's
  //! shape and the outside mass to scale (Belief::take_frame_of): a prediction kept beside the
  //! belief, without a copy of it first.
  void apply(const Belief& from, Belief& to, const DisplacementKernel& kernel,
             ConvolutionMethod method = ConvolutionMethod::automatic, double scale = 1.0);
  [[nodiscard]] static ConvolutionMethod choose(const DisplacementKernel& kernel);

  struct Taps;  // the taps of one output row (convolution.cpp)

 private:
  struct Fft;
  std::unique_ptr<Fft> fft_;
  std::unique_ptr<Taps> taps_;
  std::vector<double> scratch_, along_;
};

}  // namespace castaway
