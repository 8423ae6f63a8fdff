#include "castaway/core/convolution.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <new>
#include <stdexcept>

namespace castaway {
namespace {

//! FFTW's planner is not thread-safe; execution with new arrays is.
std::mutex& fftw_planner_mutex() {
  static std::mutex m;
  return m;
}

//! Smallest n' ≥ n whose only prime factors are 2, 3, 5 and 7 (fast FFT sizes).
int fast_size(int n) {
  for (int m = std::max(1, n);; ++m) {
    int r = m;
    for (int p : {2, 3, 5, 7})
      while (r % p == 0) r /= p;
    if (r == 1) return m;
  }
}

//! Mass that left the grid joins the outside mass (never negative: rounding).
void settle(Belief& belief, double before) {
  const double after = belief.grid_mass();
  belief.set_outside_mass(belief.outside_mass() + std::max(0.0, before - after));
}

void convolve_direct(Belief& belief, const DisplacementKernel& k, std::vector<double>& out) {
  const Grid& g = belief.grid();
  const auto& in = belief.cell_mass();
  out.assign(in.size(), 0.0);
  for (int dj = -k.radius_y(); dj <= k.radius_y(); ++dj)
    for (int di = -k.radius_x(); di <= k.radius_x(); ++di) {
      const double w = k.weight(di, dj);
      if (w == 0.0) continue;
      // mass moves from (i, j) to (i + di, j + dj)
      const int j0 = std::max(0, -dj), j1 = std::min(g.ny, g.ny - dj);
      const int i0 = std::max(0, -di), i1 = std::min(g.nx, g.nx - di);
      for (int j = j0; j < j1; ++j) {
        const double* src = &in[g.index(0, j)];
        double* dst = &out[g.index(0, j + dj)] + di;
        for (int i = i0; i < i1; ++i) dst[i] += w * src[i];
      }
    }
}

void convolve_separable(Belief& belief, const DisplacementKernel& k, std::vector<double>& out) {
  const Grid& g = belief.grid();
  const auto& in = belief.cell_mass();
  const auto& fx = k.factor_x();
  const auto& fy = k.factor_y();
  std::vector<double> tmp(in.size(), 0.0);
  for (int j = 0; j < g.ny; ++j) {
    const double* src = &in[g.index(0, j)];
    double* dst = &tmp[g.index(0, j)];
    for (int di = -k.radius_x(); di <= k.radius_x(); ++di) {
      const double w = fx[di + k.radius_x()];
      if (w == 0.0) continue;
      const int i0 = std::max(0, -di), i1 = std::min(g.nx, g.nx - di);
      for (int i = i0; i < i1; ++i) dst[i + di] += w * src[i];
    }
  }
  out.assign(in.size(), 0.0);
  for (int dj = -k.radius_y(); dj <= k.radius_y(); ++dj) {
    const double w = fy[dj + k.radius_y()];
    if (w == 0.0) continue;
    const int j0 = std::max(0, -dj), j1 = std::min(g.ny, g.ny - dj);
    for (int j = j0; j < j1; ++j) {
      const double* src = &tmp[g.index(0, j)];
      double* dst = &out[g.index(0, j + dj)];
      for (int i = 0; i < g.nx; ++i) dst[i] += w * src[i];
    }
  }
}

}  // namespace

std::string to_string(ConvolutionMethod method) {
  switch (method) {
    case ConvolutionMethod::automatic:
      return "automatic";
    case ConvolutionMethod::direct:
      return "direct";
    case ConvolutionMethod::separable:
      return "separable";
    case ConvolutionMethod::fft:
      return "fft";
  }
  return "unknown";
}

//! Real-to-complex plans and buffers for one padded size, and the spectrum of the last kernel.
struct Convolver::Fft {
  int rows = 0, cols = 0;  // padded size
  double* real = nullptr;
  fftw_complex* spectrum = nullptr;
  fftw_complex* kernel_spectrum = nullptr;
  fftw_plan forward = nullptr, backward = nullptr;
  const DisplacementKernel* kernel = nullptr;
  std::vector<double> kernel_weights;  // to recognise the same kernel again
  int kernel_px = -1, kernel_py = -1;  // and the part of it placed

  ~Fft() { release(); }
  void release() {
    std::lock_guard lock(fftw_planner_mutex());
    if (forward) fftw_destroy_plan(forward);
    if (backward) fftw_destroy_plan(backward);
    fftw_free(real);
    fftw_free(spectrum);
    fftw_free(kernel_spectrum);
    forward = backward = nullptr;
    real = nullptr;
    spectrum = kernel_spectrum = nullptr;
  }
  [[nodiscard]] std::size_t complex_count() const { return static_cast<std::size_t>(rows) * (cols / 2 + 1); }
  void prepare(int r, int c) {
    if (r == rows && c == cols) return;
    release();
    rows = r;
    cols = c;
    kernel = nullptr;
    real = fftw_alloc_real(static_cast<std::size_t>(rows) * cols);
    spectrum = fftw_alloc_complex(complex_count());
    kernel_spectrum = fftw_alloc_complex(complex_count());
    if (!real || !spectrum || !kernel_spectrum) {  // FFTW returns null where new would throw
      release();
      rows = cols = 0;
      throw std::bad_alloc();
    }
    std::lock_guard lock(fftw_planner_mutex());
    // FFTW_ESTIMATE: plans chosen without timing runs, so results are reproducible bit for bit.
    forward = fftw_plan_dft_r2c_2d(rows, cols, real, spectrum, FFTW_ESTIMATE);
    backward = fftw_plan_dft_c2r_2d(rows, cols, spectrum, real, FFTW_ESTIMATE);
  }
  //! Places the kernel's offsets |di| <= px, |dj| <= py (the padding): the others move mass off the grid.
  void set_kernel(const DisplacementKernel& k, int px, int py) {
    if (kernel == &k && kernel_weights == k.weights() && kernel_px == px && kernel_py == py) return;
    std::fill(real, real + static_cast<std::size_t>(rows) * cols, 0.0);
    // The kernel's offset (di, dj) sits at (di mod cols, dj mod rows): a circular convolution
    // with enough zero padding is the linear one, already centred.
    for (int dj = -py; dj <= py; ++dj)
      for (int di = -px; di <= px; ++di)
        real[static_cast<std::size_t>((dj + rows) % rows) * cols + (di + cols) % cols] = k.weight(di, dj);
    fftw_execute_dft_r2c(forward, real, kernel_spectrum);
    kernel = &k;
    kernel_weights = k.weights();
    kernel_px = px;
    kernel_py = py;
  }
};

Convolver::Convolver() = default;
Convolver::~Convolver() = default;

ConvolutionMethod Convolver::choose(const DisplacementKernel& kernel) {
  if (kernel.width() * kernel.height() <= kDirectLimit) return ConvolutionMethod::direct;
  if (kernel.separable()) return ConvolutionMethod::separable;
  return ConvolutionMethod::fft;
}

void Convolver::apply(Belief& belief, const DisplacementKernel& kernel, ConvolutionMethod method) {
  if (method == ConvolutionMethod::automatic) method = choose(kernel);
  if (method == ConvolutionMethod::separable && !kernel.separable())
    throw std::invalid_argument("Convolver: the separable method needs a kernel that factors");
  const Grid& g = belief.grid();
  const double before = belief.grid_mass();
  switch (method) {
    case ConvolutionMethod::direct:
      convolve_direct(belief, kernel, scratch_);
      break;
    case ConvolutionMethod::separable:
      convolve_separable(belief, kernel, scratch_);
      break;
    default: {
      if (!fft_) fft_ = std::make_unique<Fft>();
      Fft& f = *fft_;
      // An offset of a whole grid or more moves mass only off the grid (where settle() counts it):
      // padding stops there, so a kernel wider than the grid costs no more memory than the grid.
      const int px = std::min(kernel.radius_x(), g.nx - 1), py = std::min(kernel.radius_y(), g.ny - 1);
      f.prepare(fast_size(g.ny + 2 * py), fast_size(g.nx + 2 * px));
      f.set_kernel(kernel, px, py);
      std::fill(f.real, f.real + static_cast<std::size_t>(f.rows) * f.cols, 0.0);
      const auto& in = belief.cell_mass();
      for (int j = 0; j < g.ny; ++j)
        std::copy_n(&in[g.index(0, j)], g.nx, f.real + static_cast<std::size_t>(j) * f.cols);
      fftw_execute_dft_r2c(f.forward, f.real, f.spectrum);
      const double scale = 1.0 / (static_cast<double>(f.rows) * f.cols);
      for (std::size_t k = 0; k < f.complex_count(); ++k) {
        const double re =
            f.spectrum[k][0] * f.kernel_spectrum[k][0] - f.spectrum[k][1] * f.kernel_spectrum[k][1];
        const double im =
            f.spectrum[k][0] * f.kernel_spectrum[k][1] + f.spectrum[k][1] * f.kernel_spectrum[k][0];
        f.spectrum[k][0] = re * scale;
        f.spectrum[k][1] = im * scale;
      }
      fftw_execute_dft_c2r(f.backward, f.spectrum, f.real);
      scratch_.resize(in.size());
      // Rounding leaves values of order 1e-18 where the mass is zero; a mass is never negative.
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i)
          scratch_[g.index(i, j)] = std::max(0.0, f.real[static_cast<std::size_t>(j) * f.cols + i]);
      break;
    }
  }
  std::swap(belief.cell_mass(), scratch_);
  settle(belief, before);
}

}  // namespace castaway
