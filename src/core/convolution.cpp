#include "castaway/core/convolution.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>
#include <new>
#include <span>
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

//! Four doubles: one AVX register, two SSE2 ones (the baseline x86-64), what GCC and Clang split
//! them into elsewhere. Spelt out because the compilers vectorise the tap loop below only in part
//! on their own.
using Quad = double __attribute__((vector_size(32)));

//! Cells written at once by the row loops: their partial sums stay in registers while every tap
//! adds to them, so each output cell is written once instead of once per tap.
constexpr int kQuads = 4;
constexpr int kBlock = 4 * kQuads;

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__) && \
    !defined(__SANITIZE_THREAD__)
// Built twice, for AVX2 and for the baseline, chosen when the program loads (an ifunc: not under the
// sanitizers, whose runtimes are not ready when the resolvers run). No FMA: a multiply and
// an add round as on the baseline, so the results are the same bits on every machine.
#define CASTAWAY_ROW_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define CASTAWAY_ROW_CLONES
#endif

//! One output row, out[i] = Σ_t w[t] · row[t][i − di[t]] over the taps whose source cell lies on the
//! row (0 <= i − di < nx), the taps in the order given (the order of the additions of every cell:
//! the plain sum over the kernel's offsets, dj then di, gives the same bits). Adds the row's cells
//! to `sum` in order: the sum of the whole output, in the order (and so with the bits) of a sum
//! over it after; its chain of additions runs beside the taps' arithmetic, not after it.
CASTAWAY_ROW_CLONES void convolve_row(int nx, int reach, std::span<const double* const> rows,
                                      std::span<const int> di, std::span<const double> w, double* out,
                                      double& sum) {
  const std::size_t taps = rows.size();
  const auto edge = [&](int i) {
    double a = 0.0;
    for (std::size_t t = 0; t < taps; ++t) {
      const int s = i - di[t];
      if (s >= 0 && s < nx) a += w[t] * rows[t][s];
    }
    out[i] = a;
    sum += a;
  };
  // The interior, where every tap's source cell is on the row.
  const int lo = std::min(nx, reach), hi = std::max(lo, nx - reach);
  for (int i = 0; i < lo; ++i) edge(i);
  int i = lo;
  for (; i + kBlock <= hi; i += kBlock) {
    Quad acc[kQuads] = {};
    for (std::size_t t = 0; t < taps; ++t) {
      const double* q = rows[t] + (i - di[t]);
      const Quad wt{w[t], w[t], w[t], w[t]};
      for (int b = 0; b < kQuads; ++b) {
        Quad v;
        std::memcpy(&v, q + 4 * b, sizeof v);
        acc[b] += wt * v;
      }
    }
    for (int b = 0; b < kQuads; ++b) {
      std::memcpy(out + i + 4 * b, &acc[b], sizeof acc[b]);
      for (int e = 0; e < 4; ++e) sum += acc[b][e];
    }
  }
  for (; i < hi; ++i) {
    double a = 0.0;
    for (std::size_t t = 0; t < taps; ++t) a += w[t] * rows[t][i - di[t]];
    out[i] = a;
    sum += a;
  }
  for (i = std::max(hi, lo); i < nx; ++i) edge(i);
}

}  // namespace

//! The taps of one output row (scratch reused from row to row and call to call).
struct Convolver::Taps {
  std::vector<const double*> rows;
  std::vector<int> di;
  std::vector<double> w;
  void clear() {
    rows.clear();
    di.clear();
    w.clear();
  }
  void add(const double* row, int offset, double weight) {
    rows.push_back(row);
    di.push_back(offset);
    w.push_back(weight);
  }
};

namespace {

//! The direct sum over the kernel's offsets, row by row: mass moves from (i, j) to (i + di, j + dj),
//! each weight times `scale`. Returns Σ out.
double convolve_direct(const Belief& belief, const DisplacementKernel& k, double scale,
                       std::vector<double>& out, Convolver::Taps& taps) {
  const Grid& g = belief.grid();
  const auto& in = belief.cell_mass();
  out.resize(in.size());
  double total = 0.0;
  for (int j = 0; j < g.ny; ++j) {
    taps.clear();
    for (int dj = -k.radius_y(); dj <= k.radius_y(); ++dj) {
      const int from = j - dj;
      if (from < 0 || from >= g.ny) continue;
      for (int di = -k.radius_x(); di <= k.radius_x(); ++di)
        if (const double w = k.weight(di, dj); w != 0.0) taps.add(&in[g.index(0, from)], di, w * scale);
    }
    convolve_row(g.nx, k.radius_x(), taps.rows, taps.di, taps.w, &out[g.index(0, j)], total);
  }
  return total;
}

//! Along x into `along`, then along y into `out`, row by row, the second pass's weights times
//! `scale`. Returns Σ out.
double convolve_separable(const Belief& belief, const DisplacementKernel& k, double scale,
                          std::vector<double>& out, std::vector<double>& along, Convolver::Taps& taps) {
  const Grid& g = belief.grid();
  const auto& in = belief.cell_mass();
  const auto& fx = k.factor_x();
  const auto& fy = k.factor_y();
  along.resize(in.size());
  out.resize(in.size());
  for (int j = 0; j < g.ny; ++j) {
    taps.clear();
    for (int di = -k.radius_x(); di <= k.radius_x(); ++di)
      if (const double w = fx[di + k.radius_x()]; w != 0.0) taps.add(&in[g.index(0, j)], di, w);
    double unused = 0.0;
    convolve_row(g.nx, k.radius_x(), taps.rows, taps.di, taps.w, &along[g.index(0, j)], unused);
  }
  double total = 0.0;
  for (int j = 0; j < g.ny; ++j) {
    taps.clear();
    for (int dj = -k.radius_y(); dj <= k.radius_y(); ++dj) {
      const int from = j - dj;
      if (from < 0 || from >= g.ny) continue;
      if (const double w = fy[dj + k.radius_y()]; w != 0.0) taps.add(&along[g.index(0, from)], 0, w * scale);
    }
    convolve_row(g.nx, 0, taps.rows, taps.di, taps.w, &out[g.index(0, j)], total);
  }
  return total;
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

Convolver::Convolver() : taps_(std::make_unique<Taps>()) {}
Convolver::~Convolver() = default;

ConvolutionMethod Convolver::choose(const DisplacementKernel& kernel) {
  if (kernel.width() * kernel.height() <= kDirectLimit) return ConvolutionMethod::direct;
  if (kernel.separable()) return ConvolutionMethod::separable;
  return ConvolutionMethod::fft;
}

void Convolver::apply(Belief& belief, const DisplacementKernel& kernel, ConvolutionMethod method,
                      double scale) {
  apply(belief, belief, kernel, method, scale);
}

void Convolver::apply(const Belief& from, Belief& belief, const DisplacementKernel& kernel,
                      ConvolutionMethod method, double scale) {
  if (!(scale > 0.0) || !std::isfinite(scale))
    throw std::invalid_argument("Convolver: the scale must be a finite number > 0");
  if (method == ConvolutionMethod::automatic) method = choose(kernel);
  if (method == ConvolutionMethod::separable && !kernel.separable())
    throw std::invalid_argument("Convolver: the separable method needs a kernel that factors");
  const Belief& in = from;  // read only: keeps a noted grid mass (`from` may be `belief`)
  const Grid& g = in.grid();
  const double before = in.grid_mass();
  double after = 0.0;  // Σ of the new masses, summed as they are written
  switch (method) {
    case ConvolutionMethod::direct:
      after = convolve_direct(in, kernel, scale, scratch_, *taps_);
      break;
    case ConvolutionMethod::separable:
      after = convolve_separable(in, kernel, scale, scratch_, along_, *taps_);
      break;
    default: {
      if (!fft_) fft_ = std::make_unique<Fft>();
      Fft& f = *fft_;
      // An offset of a whole grid or more moves mass only off the grid (where the sums count it):
      // padding stops there, so a kernel wider than the grid costs no more memory than the grid.
      const int px = std::min(kernel.radius_x(), g.nx - 1), py = std::min(kernel.radius_y(), g.ny - 1);
      f.prepare(fast_size(g.ny + 2 * py), fast_size(g.nx + 2 * px));
      f.set_kernel(kernel, px, py);
      std::fill(f.real, f.real + static_cast<std::size_t>(f.rows) * f.cols, 0.0);
      const auto& mass = in.cell_mass();
      for (int j = 0; j < g.ny; ++j)
        std::copy_n(&mass[g.index(0, j)], g.nx, f.real + static_cast<std::size_t>(j) * f.cols);
      fftw_execute_dft_r2c(f.forward, f.real, f.spectrum);
      const double factor = scale / (static_cast<double>(f.rows) * f.cols);
      for (std::size_t k = 0; k < f.complex_count(); ++k) {
        const double re =
            f.spectrum[k][0] * f.kernel_spectrum[k][0] - f.spectrum[k][1] * f.kernel_spectrum[k][1];
        const double im =
            f.spectrum[k][0] * f.kernel_spectrum[k][1] + f.spectrum[k][1] * f.kernel_spectrum[k][0];
        f.spectrum[k][0] = re * factor;
        f.spectrum[k][1] = im * factor;
      }
      fftw_execute_dft_c2r(f.backward, f.spectrum, f.real);
      scratch_.resize(mass.size());
      // Rounding leaves values of order 1e-18 where the mass is zero; a mass is never negative.
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
          const double m = std::max(0.0, f.real[static_cast<std::size_t>(j) * f.cols + i]);
          scratch_[g.index(i, j)] = m;
          after += m;
        }
      break;
    }
  }
  std::swap(belief.cell_mass(), scratch_);
  // Mass that left the grid joins the outside mass (never negative: rounding).
  belief.set_outside_mass(scale * belief.outside_mass() + std::max(0.0, scale * before - after));
  belief.note_grid_mass(after);
}

}  // namespace castaway
