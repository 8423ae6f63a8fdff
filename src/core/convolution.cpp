#include "castaway/core/convolution.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <new>
#include <span>
#include <stdexcept>

#include "code_paths.hpp"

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

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define CASTAWAY_CONVOLUTION_X86 1
#else
#define CASTAWAY_CONVOLUTION_X86 0
#endif

//! The sum of the output is the plain one, cell after cell in the order of the grid (the bits of
//! std::accumulate over it, and of the row-by-row loop before): one chain of dependent additions,
//! as long as the taps' arithmetic when it runs alone. It runs beside it instead: while a group of
//! rows is convolved, its blocks add the cells of the group before, kChainPerReach with each
//! reach, so that the chain's latency hides behind the taps' work.
constexpr int kChainPerReach = 4;

//! The cells of the output still to add to its sum, in order, and the sum so far.
struct Chain {
  const double* cells = nullptr;
  std::size_t next = 0, end = 0;
  double sum = 0.0;
  [[gnu::always_inline]] void add_upto(std::size_t upto) {
    for (upto = std::min(upto, end); next < upto; ++next) sum += cells[next];
  }
};

//! The most output rows a path computes at once (below).
constexpr int kMaxGroupRows = 4;

//! A direct convolution on a grid of nx × ny cells: out(i, j) = Σ_t w[t] · in(i − di[t], j − dj[t]),
//! each product added in the order of the taps (dj, then di) to a sum that starts at zero: the bits
//! of the plain sum over the kernel's offsets. A source cell off the grid holds no mass: its product
//! is +0, which leaves a sum's bits as they are, so every cell takes every tap and the vector loops
//! need no edge cases: a block whose sources all lie on the grid's rows reads them where they are
//! (rows off the grid from a row of zeros), the others (the blocks at the ends of a row) from a
//! ring of copies of the rows' ends, padded with zeros.
//!
//! A path computes R output rows j ... j + R − 1 at once, so that a vector loaded from a source row
//! serves every output row it reaches (each load of a 5 × 5 kernel's source cells then feeds up to
//! five rows' taps instead of one: the loads, not the arithmetic, bounded the row-by-row loop).
//! Source row j + q, q from R − 1 + reach_y down to −reach_y (dj = r − q rising for output row r),
//! each of its offsets di rising: one `Reach` each, with the weights of the R rows it reaches.
struct Reach {
  int q = 0, di = 0;
  unsigned rows = 0;             // bit r: output row j + r takes a tap (its weight is not 0)
  double w[kMaxGroupRows] = {};  // the taps' weights, times the scale
};

struct ConvolutionJob {
  int nx = 0, ny = 0;
  const double* in = nullptr;
  double* out = nullptr;
  std::span<const Reach> reaches;  // for the path's R
  int reach_x = 0, reach_y = 0;    // the largest |di|, |dj|
  //! Scratch: 2 reach_y + R padded rows (ring_row_cells() each), a pointer per reach and per padded
  //! row, spare_cells() (a padded row for the rows beyond ny, a block a row for partial blocks).
  double* ring = nullptr;
  const double** sources = nullptr;  // per reach, in the ring: cell i of a block at + i
  const double** direct = nullptr;   // per reach, on the grid: cell i of a block at + i − reach_x
  const double** slots = nullptr;
  double* spare = nullptr;
  const double* zeros = nullptr;  // ring_row_cells()
};

//! The cells of a block: every path's rows are padded to a multiple of it (at most
//! kMaxBlockCells), and what a partial block computes beyond nx is never written out.
constexpr int kMaxBlockCells = 64;
int padded_width(int nx) { return (nx + kMaxBlockCells - 1) / kMaxBlockCells * kMaxBlockCells; }
std::size_t ring_row_cells(int nx, int reach_x) {
  return static_cast<std::size_t>(padded_width(nx) + 2 * reach_x);
}
std::size_t spare_cells(int nx, int reach_x) {
  return ring_row_cells(nx, reach_x) + std::size_t{kMaxGroupRows} * kMaxBlockCells;
}

//! W doubles: what the baseline x86-64 splits into SSE2 pairs, one AVX or one AVX-512 register.
//! Spelt out (a vector_size that depends on a template parameter is lost in an alias template).
typedef double Vec2 __attribute__((vector_size(16)));
typedef double Vec4 __attribute__((vector_size(32)));
typedef double Vec8 __attribute__((vector_size(64)));
template <int W>
struct VecOf;
template <>
struct VecOf<2> {
  using type = Vec2;
};
template <>
struct VecOf<4> {
  using type = Vec4;
};
template <>
struct VecOf<8> {
  using type = Vec8;
};
template <int W>
using Vec = typename VecOf<W>::type;

//! Every lane of `v` set to x (through memory: a lane of a vector whose size depends on a template
//! parameter cannot be named; by reference: a vector returned by value changes the ABI with the
//! target).
template <int W>
[[gnu::always_inline]] inline void broadcast(double x, Vec<W>& v) {
  double lanes[W];
  std::fill_n(lanes, W, x);
  std::memcpy(&v, lanes, sizeof v);
}

//! V vectors of W cells from cell i of R output rows into at[r]: their partial sums stay in
//! registers while every tap adds to them, so each output cell is written once instead of once per
//! tap. Adds up to `chained` cells to the chain on the way.
template <int W, int V, int R>
[[gnu::always_inline]] inline void convolve_block(const ConvolutionJob& job, const double* const* sources,
                                                  int from, double* const* at, Chain& chain,
                                                  std::size_t chained) {
  Vec<W> acc[R][V] = {};
  const std::size_t chain_end = std::min(chain.end, chain.next + chained);
  for (std::size_t e = 0; e < job.reaches.size(); ++e) {
    chain.add_upto(std::min(chain_end, chain.next + kChainPerReach));
    const Reach& reach = job.reaches[e];
    const double* q = sources[e] + from;
    Vec<W> v[V];
    for (int b = 0; b < V; ++b) std::memcpy(&v[b], q + W * b, sizeof v[b]);
    for (int r = 0; r < R; ++r) {
      if (!(reach.rows & (1u << r))) continue;
      Vec<W> wt;
      broadcast<W>(reach.w[r], wt);
      for (int b = 0; b < V; ++b) acc[r][b] += wt * v[b];
    }
  }
  chain.add_upto(chain_end);
  for (int r = 0; r < R; ++r)
    for (int b = 0; b < V; ++b) std::memcpy(at[r] + W * b, &acc[r][b], sizeof acc[r][b]);
}

//! The whole convolution with blocks of V vectors of W doubles, R rows at once. GCC and Clang
//! vector types, built for the baseline and, inlined into the functions below, for AVX2 and AVX-512;
//! this file is compiled with -ffp-contract=off, so that no multiply and add fuse into an FMA on one
//! path and not on another. Returns Σ out.
template <int W, int V, int R>
[[gnu::always_inline]] inline double convolve_rows(const ConvolutionJob& job) {
  constexpr int kBlock = W * V;
  static_assert(kMaxBlockCells % kBlock == 0 && R <= kMaxGroupRows);
  const int nx = job.nx, ny = job.ny, rx = job.reach_x, ry = job.reach_y, height = 2 * ry + R;
  const std::size_t row_cells = ring_row_cells(nx, rx);
  // The blocks [inner_lo, inner_hi) read every source where it is on its row.
  const int inner_lo = (rx + kBlock - 1) / kBlock * kBlock;
  const int inner_hi = std::max(inner_lo, (nx - rx) / kBlock * kBlock);
  // The ring: source row s in slot s mod height, its cell i at rx + i, the rest of the slot zero.
  // The blocks at the row's ends read its cells [0, inner_lo + rx) and [inner_hi − rx, nx): only
  // they are copied.
  const bool inner = inner_hi > inner_lo;
  const int head = inner ? inner_lo + rx : nx, tail = inner ? std::max(head, inner_hi - rx) : nx;
  std::fill_n(job.ring, row_cells * static_cast<std::size_t>(height), 0.0);
  const auto load = [&](int s) {
    double* to = job.ring + static_cast<std::size_t>((s % height + height) % height) * row_cells + rx;
    if (s >= 0 && s < ny) {
      const double* row = job.in + static_cast<std::size_t>(s) * nx;
      std::memcpy(to, row, sizeof(double) * head);
      std::memcpy(to + tail, row + tail, sizeof(double) * (nx - tail));
    } else {
      std::fill_n(to, head, 0.0);
      std::fill_n(to + tail, nx - tail, 0.0);
    }
  };
  int next = -ry;  // the next source row to load
  const int blocks = (nx + kBlock - 1) / kBlock;
  Chain chain;
  chain.cells = job.out;
  for (int j = 0; j < ny; j += R) {
    // The chain's share of each block: the cells of the group before (written by now).
    chain.end = static_cast<std::size_t>(j) * nx;
    const std::size_t chained = (chain.end - chain.next + blocks - 1) / blocks;
    while (next <= j + R - 1 + ry) load(next++);
    // Source rows j − ry ... j + R − 1 + ry: their slots, one remainder per group.
    for (int k = 0, at = ((j - ry) % height + height) % height; k < height;
         ++k, at = at + 1 == height ? 0 : at + 1)
      job.slots[k] = job.ring + static_cast<std::size_t>(at) * row_cells;
    for (std::size_t e = 0; e < job.reaches.size(); ++e) {
      const Reach& reach = job.reaches[e];
      job.sources[e] = job.slots[reach.q + ry] + (rx - reach.di);
      const int s = j + reach.q;
      job.direct[e] =
          (s >= 0 && s < ny ? job.in + static_cast<std::size_t>(s) * nx : job.zeros) + (rx - reach.di);
    }
    // Rows beyond the grid (the last group's) are computed into the spare row, never summed.
    double* to[R];
    for (int r = 0; r < R; ++r)
      to[r] = j + r < ny ? job.out + static_cast<std::size_t>(j + r) * nx : job.spare;
    int i = 0;
    for (; i + kBlock <= nx; i += kBlock) {
      double* at[R];
      for (int r = 0; r < R; ++r) at[r] = to[r] + i;
      if (i >= inner_lo && i < inner_hi)
        convolve_block<W, V, R>(job, job.direct, i - rx, at, chain, chained);
      else
        convolve_block<W, V, R>(job, job.sources, i, at, chain, chained);
    }
    if (i < nx) {  // the last block, partial: its cells beyond nx are neither written nor summed
      double* part[R];
      for (int r = 0; r < R; ++r) part[r] = job.spare + row_cells + static_cast<std::size_t>(r) * kBlock;
      convolve_block<W, V, R>(job, job.sources, i, part, chain, chained);
      for (int r = 0; r < R && j + r < ny; ++r) std::memcpy(to[r] + i, part[r], sizeof(double) * (nx - i));
    }
    chain.add_upto(chain.end);
  }
  chain.end = static_cast<std::size_t>(ny) * nx;
  chain.add_upto(chain.end);
  return chain.sum;
}

//! The rows and vectors each path computes at once, the fastest measured on the paper's drift
//! (castaway_filter_bench): AVX-512 4 rows of 4 vectors (16 of its 32 registers hold sums), AVX2 2 of
//! 2 (more leave GCC 12 keeping the sums on the stack), SSE2 2 of 4.
constexpr int kGenericRows = 2, kAvx2Rows = 2, kAvx512Rows = 4;

double convolve_generic(const ConvolutionJob& job) { return convolve_rows<2, 4, kGenericRows>(job); }

#if CASTAWAY_CONVOLUTION_X86
__attribute__((target("avx2"))) double convolve_avx2(const ConvolutionJob& job) {
  return convolve_rows<4, 2, kAvx2Rows>(job);
}
__attribute__((target("avx512f"))) double convolve_avx512(const ConvolutionJob& job) {
  return convolve_rows<8, 4, kAvx512Rows>(job);
}
#endif

// ---------------------------------------------------------------------------------------------
// The choice of path (as the window loops choose theirs, sensor.hpp).

bool cpu_supports(ConvolutionPath path) {
  switch (path) {
    case ConvolutionPath::generic:
      return true;
#if CASTAWAY_CONVOLUTION_X86
    case ConvolutionPath::avx2:
      return __builtin_cpu_supports("avx2");
    case ConvolutionPath::avx512:
      return __builtin_cpu_supports("avx512f");
#else
    default:
      return false;
#endif
  }
  return false;
}

detail::CodePathChoice<ConvolutionPath>& path_choice() {
  // CASTAWAY_CONVOLUTION_PATH=generic|avx2|avx512 chooses another path this CPU supports.
  static detail::CodePathChoice<ConvolutionPath> choice("CASTAWAY_CONVOLUTION_PATH", cpu_supports);
  return choice;
}

ConvolutionPath current_path() { return path_choice().current(); }

int group_rows(ConvolutionPath path) {
  switch (path) {
    case ConvolutionPath::avx512:
      return kAvx512Rows;
    case ConvolutionPath::avx2:
      return kAvx2Rows;
    default:
      return kGenericRows;
  }
}

double convolve_on(ConvolutionPath path, const ConvolutionJob& job) {
  switch (path) {
#if CASTAWAY_CONVOLUTION_X86
    case ConvolutionPath::avx512:
      return convolve_avx512(job);
    case ConvolutionPath::avx2:
      return convolve_avx2(job);
#endif
    default:
      return convolve_generic(job);
  }
}

}  // namespace

//! The taps of a convolution and its scratch (reused from call to call).
struct Convolver::Taps {
  std::vector<int> di, dj;
  std::vector<double> w;
  int reach_x = 0, reach_y = 0;
  std::vector<Reach> reaches;
  std::vector<double> box, ring, spare, zeros;
  std::vector<const double*> sources, direct, slots;
  void clear() {
    di.clear();
    dj.clear();
    w.clear();
    reach_x = reach_y = 0;
  }
  //! A tap that reaches no cell of an nx × ny grid (an offset of the whole grid or more) moves
  //! mass only off it: left out, so that the scratch is no larger than the grid's.
  void add(int offset_x, int offset_y, double weight, int nx, int ny) {
    if (weight == 0.0 || std::abs(offset_x) >= nx || std::abs(offset_y) >= ny) return;
    di.push_back(offset_x);
    dj.push_back(offset_y);
    w.push_back(weight);
    reach_x = std::max(reach_x, std::abs(offset_x));
    reach_y = std::max(reach_y, std::abs(offset_y));
  }
  //! Convolves `in` (nx × ny cells) with the taps into `out`, on the path in use. Returns Σ out.
  double convolve(const double* in, double* out, int nx, int ny) {
    const ConvolutionPath path = current_path();
    const int rows = group_rows(path);
    // The taps in a box of offsets, then the reaches of the source rows of `rows` output rows.
    const int width = 2 * reach_x + 1;
    box.assign(static_cast<std::size_t>(width) * (2 * reach_y + 1), 0.0);
    for (std::size_t t = 0; t < w.size(); ++t)
      box[static_cast<std::size_t>(dj[t] + reach_y) * width + (di[t] + reach_x)] = w[t];
    reaches.clear();
    for (int q = rows - 1 + reach_y; q >= -reach_y; --q)
      for (int x = -reach_x; x <= reach_x; ++x) {
        Reach r;
        r.q = q;
        r.di = x;
        for (int k = 0; k < rows; ++k)
          if (const int y = k - q; std::abs(y) <= reach_y) {
            r.w[k] = box[static_cast<std::size_t>(y + reach_y) * width + (x + reach_x)];
            if (r.w[k] != 0.0) r.rows |= 1u << k;
          }
        if (r.rows != 0) reaches.push_back(r);
      }
    ring.resize(ring_row_cells(nx, reach_x) * static_cast<std::size_t>(2 * reach_y + rows));
    spare.resize(spare_cells(nx, reach_x));
    sources.resize(reaches.size());
    direct.resize(reaches.size());
    zeros.assign(ring_row_cells(nx, reach_x), 0.0);
    slots.resize(static_cast<std::size_t>(2 * reach_y + rows));
    ConvolutionJob job;
    job.nx = nx;
    job.ny = ny;
    job.in = in;
    job.out = out;
    job.reaches = reaches;
    job.reach_x = reach_x;
    job.reach_y = reach_y;
    job.ring = ring.data();
    job.sources = sources.data();
    job.direct = direct.data();
    job.zeros = zeros.data();
    job.slots = slots.data();
    job.spare = spare.data();
    return convolve_on(path, job);
  }
};

namespace {

//! The direct sum over the kernel's offsets: mass moves from (i, j) to (i + di, j + dj), each
//! weight times `scale`. Returns Σ out.
double convolve_direct(const Belief& belief, const DisplacementKernel& k, double scale,
                       std::vector<double>& out, Convolver::Taps& taps) {
  const Grid& g = belief.grid();
  const auto& in = belief.cell_mass();
  out.resize(in.size());
  taps.clear();
  for (int dj = -k.radius_y(); dj <= k.radius_y(); ++dj)
    for (int di = -k.radius_x(); di <= k.radius_x(); ++di)
      taps.add(di, dj, k.weight(di, dj) * scale, g.nx, g.ny);
  return taps.convolve(in.data(), out.data(), g.nx, g.ny);
}

//! Along x into `along`, then along y into `out`, the second pass's weights times `scale`.
//! Returns Σ out.
double convolve_separable(const Belief& belief, const DisplacementKernel& k, double scale,
                          std::vector<double>& out, std::vector<double>& along, Convolver::Taps& taps) {
  const Grid& g = belief.grid();
  const auto& in = belief.cell_mass();
  const auto& fx = k.factor_x();
  const auto& fy = k.factor_y();
  along.resize(in.size());
  out.resize(in.size());
  taps.clear();
  for (int di = -k.radius_x(); di <= k.radius_x(); ++di) taps.add(di, 0, fx[di + k.radius_x()], g.nx, g.ny);
  (void)taps.convolve(in.data(), along.data(), g.nx, g.ny);
  taps.clear();
  for (int dj = -k.radius_y(); dj <= k.radius_y(); ++dj)
    taps.add(0, dj, fy[dj + k.radius_y()] * scale, g.nx, g.ny);
  return taps.convolve(along.data(), out.data(), g.nx, g.ny);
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

std::string to_string(ConvolutionPath path) {
  switch (path) {
    case ConvolutionPath::generic:
      return "generic";
    case ConvolutionPath::avx2:
      return "avx2";
    case ConvolutionPath::avx512:
      return "avx512";
  }
  return "unknown";
}

ConvolutionPath convolution_path() { return current_path(); }

bool convolution_path_supported(ConvolutionPath path) { return path_choice().supported(path); }

std::vector<ConvolutionPath> supported_convolution_paths() { return path_choice().supported_paths(); }

bool set_convolution_path(ConvolutionPath path) { return path_choice().set(path); }

void reset_convolution_path() { path_choice().reset(); }

}  // namespace castaway
