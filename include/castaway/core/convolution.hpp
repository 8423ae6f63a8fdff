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

//! The code paths of the direct (and separable) convolution's rows: portable C++ and, on x86-64,
//! AVX2 and AVX-512, each multiply and add rounded alike (no FMA), each cell's taps and the output's
//! sum in the order of the plain loops: the same bits on every path and CPU. The best path the CPU supports
//! is chosen at the first convolution, or the one the environment variable CASTAWAY_CONVOLUTION_PATH names
//! (generic, avx2, avx512) where the CPU supports it.
enum class ConvolutionPath { generic, avx2, avx512 };
[[nodiscard]] std::string to_string(ConvolutionPath path);
//! The path the convolutions take now.
[[nodiscard]] ConvolutionPath convolution_path();
[[nodiscard]] bool convolution_path_supported(ConvolutionPath path);
//! The paths this CPU can run, generic first.
[[nodiscard]] std::vector<ConvolutionPath> supported_convolution_paths();
//! Makes every convolution from now on take `path` (for tests and benchmarks; other threads follow
//! it from their next row). False, and nothing changed, where the CPU cannot.
bool set_convolution_path(ConvolutionPath path);
//! Back to the path chosen at start.
void reset_convolution_path();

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
