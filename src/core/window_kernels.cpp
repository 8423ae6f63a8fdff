// The sensor-window loops: a generic path in portable C++, and on x86-64 an AVX2 and an AVX-512
// path (GCC target attributes and intrinsics), chosen once from what the CPU supports.
//
// Every path takes the same rows (WindowRows), computes each cell's likelihood with the same
// operations in the same order, each rounded once (this file is compiled with -ffp-contract=off,
// src/CMakeLists.txt, so that no multiply and add fuse on a path that has FMA):
//   dx = dx0 + q·c, t = (dx·dx + dy²)·(1/step), k = min(trunc t, last), P = value_k + (t − k)·slope_k
// and sums the cells into 8 partial sums by their position in the row (combine_partial_sums). So
// the results are the same bits on every path and every CPU.
//
// The table lookup: indices stored to memory, each node's value and slope read by one 16-byte
// load, and the 8 (or 4) loads put into a value and a slope vector by in-lane unpacks. Measured
// against AVX-512 and AVX2 gathers from the same interleaved nodes and from separate value and
// slope arrays (bench/bench_window_layouts.cpp, docs/performance.md): the gathers take 1.3–2× as
// long on this Zen 5. The AVX-512 path looks up in two passes over runs of up to 128 cells (of
// one or more rows): first where each cell falls in the table (node offsets and fractions, to
// memory), then the node loads and the update. In one pass the node loads wait at the end of a long
// chain (t, the index, its store and load) and the work queued behind them fills the scheduler.

#include "window_kernels.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "castaway/core/sensor.hpp"
#include "code_paths.hpp"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define CASTAWAY_WINDOW_X86 1
#include <immintrin.h>
// GCC 12 warns of the self-initialised undefined vectors inside its own AVX-512 intrinsics
// (`__m512d __Y = __Y;`) where they are inlined.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#else
#define CASTAWAY_WINDOW_X86 0
#endif

namespace castaway {
namespace detail {

WindowRows::WindowRows(const Grid& g, double x, double y, double radius)
    : g_(g), x_(x), y_(y), r2max_(radius * radius), inv_c_(1.0 / g.cell_size) {
  // Rows and columns are clamped to the grid in double before the conversion to int: a window
  // wider than the grid (a huge disc) covers the whole grid instead of overflowing into nothing.
  j_ = clamped_index(std::ceil((y - radius - g.y_min) * inv_c_ - 0.5), 0, g.ny);
  j1_ = clamped_index(std::floor((y + radius - g.y_min) * inv_c_ - 0.5), -1, g.ny - 1);
}

__attribute__((always_inline)) inline int WindowRows::next(WindowRow* out) {
  int n = 0;
  for (; j_ <= j1_ && n < kBatch; ++j_) {
    const double dy = g_.center_y(j_) - y_;
    const double rem = r2max_ - dy * dy;
    if (rem <= 0.0) continue;
    const double half = std::sqrt(rem);
    const int i0 = clamped_index(std::ceil((x_ - half - g_.x_min) * inv_c_ - 0.5), 0, g_.nx);
    const int i1 = clamped_index(std::floor((x_ + half - g_.x_min) * inv_c_ - 0.5), -1, g_.nx - 1);
    if (i1 < i0) continue;
    out[n++] = WindowRow{g_.index(i0, j_), j_, i0, i1, g_.center_x(i0) - x_, dy * dy};
  }
  return n;
}

namespace {

// ---------------------------------------------------------------------------------------------
// The generic path: one cell at a time, the partial sums in an array.

inline double likelihood(const WindowTable& t, double dx, double dy2) {
  const double tt = (dx * dx + dy2) * t.inv_step;
  // k = min(trunc t, last), NaN to last as the vector minimum does (no window cell has one).
  const std::int64_t k = tt < t.last ? static_cast<std::int64_t>(tt) : t.last_index;
  return t.nodes[2 * k] + (tt - static_cast<double>(k)) * t.nodes[2 * k + 1];
}

//! Cell q of a row on the generic path: its likelihood p (or given[q]), d into `sum`.
template <WindowOp Op>
inline void cell_generic(const WindowTable& t, double dx, double dy2, const double* src, double* dst,
                         const double* given, int q, double& sum) {
  if constexpr (Op == WindowOp::given) {
    const double d = dst[q] * given[q];
    sum += d;
    dst[q] = dst[q] - d;
  } else {
    const double p = likelihood(t, dx, dy2);
    if constexpr (Op == WindowOp::detected) {
      sum += src[q] * p;
    } else if constexpr (Op == WindowOp::no_detection) {
      const double d = dst[q] * p;
      sum += d;
      dst[q] = dst[q] - d;
    } else if constexpr (Op == WindowOp::detection) {
      const double d = src[q] * p;
      dst[q] = d;
      sum += d;
    } else {
      const double d = p * (src[q] - dst[q]);
      sum += d;
      dst[q] = dst[q] + d;
    }
  }
}

template <WindowOp Op>
double run_generic(const WindowJob& job) {
  // Eight sums held in registers: the blocks of 8 cells unrolled, the last block's cells tested.
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0, s4 = 0.0, s5 = 0.0, s6 = 0.0, s7 = 0.0;
  const WindowTable t = job.table;  // a copy: the stores to dst cannot change it
  const double c = job.grid->cell_size;
  const double* given = job.given;
  WindowRows rows(*job.grid, job.x, job.y, job.radius);
  WindowRow batch[WindowRows::kBatch];
  for (int n = rows.next(batch); n > 0; n = rows.next(batch)) {
    for (int b = 0; b < n; ++b) {
      const WindowRow& r = batch[b];
      if (job.row != nullptr) job.row(job.context, r.j, r.i0, r.i1);
      const int count = r.i1 - r.i0 + 1;
      const double* src = job.src != nullptr ? job.src + r.first : nullptr;
      double* dst = job.dst != nullptr ? job.dst + r.first : nullptr;
      const double dx0 = r.dx0, dy2 = r.dy2;
      double qd = 0.0;  // q as a double, exact
      const auto at = [&](double k) { return dx0 + (qd + k) * c; };
      int q = 0;
      for (; q + 8 <= count; q += 8, qd += 8.0) {
        cell_generic<Op>(t, at(0.0), dy2, src, dst, given, q, s0);
        cell_generic<Op>(t, at(1.0), dy2, src, dst, given, q + 1, s1);
        cell_generic<Op>(t, at(2.0), dy2, src, dst, given, q + 2, s2);
        cell_generic<Op>(t, at(3.0), dy2, src, dst, given, q + 3, s3);
        cell_generic<Op>(t, at(4.0), dy2, src, dst, given, q + 4, s4);
        cell_generic<Op>(t, at(5.0), dy2, src, dst, given, q + 5, s5);
        cell_generic<Op>(t, at(6.0), dy2, src, dst, given, q + 6, s6);
        cell_generic<Op>(t, at(7.0), dy2, src, dst, given, q + 7, s7);
      }
      const int left = count - q;
      if (left > 0) cell_generic<Op>(t, at(0.0), dy2, src, dst, given, q, s0);
      if (left > 1) cell_generic<Op>(t, at(1.0), dy2, src, dst, given, q + 1, s1);
      if (left > 2) cell_generic<Op>(t, at(2.0), dy2, src, dst, given, q + 2, s2);
      if (left > 3) cell_generic<Op>(t, at(3.0), dy2, src, dst, given, q + 3, s3);
      if (left > 4) cell_generic<Op>(t, at(4.0), dy2, src, dst, given, q + 4, s4);
      if (left > 5) cell_generic<Op>(t, at(5.0), dy2, src, dst, given, q + 5, s5);
      if (left > 6) cell_generic<Op>(t, at(6.0), dy2, src, dst, given, q + 6, s6);
      if constexpr (Op == WindowOp::given) given += count;
    }
  }
  const double sums[8] = {s0, s1, s2, s3, s4, s5, s6, s7};
  return combine_partial_sums(sums);
}

void likelihoods_generic(const WindowTable& t, double c, double dx0, double dy2, int q0, int count,
                         double* out) {
  for (int q = 0; q < count; ++q) out[q] = likelihood(t, dx0 + static_cast<double>(q0 + q) * c, dy2);
}

#if CASTAWAY_WINDOW_X86

// ---------------------------------------------------------------------------------------------
// AVX-512 (F, DQ): 8 cells a vector, the row's last cells under a mask.

//! The value and slope of the node at offset 2k (in doubles).
inline __m128d node128_at(const double* nodes, std::int32_t twice_k) { return _mm_loadu_pd(nodes + twice_k); }

#define CASTAWAY_AVX512 __attribute__((target("avx512f,avx512dq"), always_inline)) inline

struct Constants512 {
  __m512d inv, last, c, eight;
};

//! Where cells fall in the table: the nodes' offsets 2k (in doubles) into `offsets`, t − k returned.
CASTAWAY_AVX512 __m512d place512(const Constants512& k, __m512d dx, __m512d dy2, std::int32_t* offsets) {
  const __m512d t = _mm512_mul_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), dy2), k.inv);
  // vminpd gives its second operand where the first is NaN: last, as the generic path does.
  const __m512d kd = _mm512_min_pd(_mm512_roundscale_pd(t, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC), k.last);
  const __m256i k32 = _mm512_cvttpd_epi32(kd);
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(offsets), _mm256_add_epi32(k32, k32));
  return _mm512_sub_pd(t, kd);
}

//! The nodes at offsets l and h (in doubles), each (value, slope).
CASTAWAY_AVX512 __m256d pair256(const double* nodes, std::int32_t l, std::int32_t h) {
  return _mm256_insertf128_pd(_mm256_castpd128_pd256(node128_at(nodes, l)), node128_at(nodes, h), 1);
}

//! P = value_k + (t − k)·slope_k of 8 cells placed by place512.
CASTAWAY_AVX512 __m512d read512(const double* nodes, const std::int32_t* ix, __m512d frac) {
  // a = nodes (0, 2, 4, 6), b = nodes (1, 3, 5, 7), each (value, slope), one 16-byte load each
  // (put together in 256-bit halves, as fast as inserting into 512 bits or merging broadcasts);
  // unpacking the 128-bit lanes gives the values and the slopes in cell order.
  const __m512d a = _mm512_insertf64x4(_mm512_castpd256_pd512(pair256(nodes, ix[0], ix[2])),
                                       pair256(nodes, ix[4], ix[6]), 1);
  const __m512d b = _mm512_insertf64x4(_mm512_castpd256_pd512(pair256(nodes, ix[1], ix[3])),
                                       pair256(nodes, ix[5], ix[7]), 1);
  const __m512d value = _mm512_unpacklo_pd(a, b), slope = _mm512_unpackhi_pd(a, b);
  return _mm512_add_pd(value, _mm512_mul_pd(frac, slope));
}

CASTAWAY_AVX512 __m512d likelihood512(const double* nodes, const Constants512& k, __m512d dx, __m512d dy2) {
  alignas(32) std::int32_t ix[8];
  const __m512d frac = place512(k, dx, dy2, ix);
  // Through memory: 8 scalar loads (load ports) instead of the 8 extractions GCC makes of a store
  // it can see through (FP pipes, then a sign extension and a shift each).
  __asm__("" : "+m"(ix));
  return read512(nodes, ix, frac);
}

//! The cells q … q + 7 of a row (those under `m`): d into the sum, dst updated.
template <WindowOp Op>
CASTAWAY_AVX512 __m512d cells512(__m512d p, __mmask8 m, const double* src, double* dst) {
  if constexpr (Op == WindowOp::detected) {
    return _mm512_mul_pd(_mm512_maskz_loadu_pd(m, src), p);
  } else if constexpr (Op == WindowOp::no_detection || Op == WindowOp::given) {
    const __m512d v = _mm512_maskz_loadu_pd(m, dst);
    const __m512d d = _mm512_mul_pd(v, p);
    _mm512_mask_storeu_pd(dst, m, _mm512_sub_pd(v, d));
    return d;
  } else if constexpr (Op == WindowOp::detection) {
    const __m512d d = _mm512_mul_pd(_mm512_maskz_loadu_pd(m, src), p);
    _mm512_mask_storeu_pd(dst, m, d);
    return d;
  } else {
    const __m512d v = _mm512_maskz_loadu_pd(m, dst);
    const __m512d d = _mm512_mul_pd(p, _mm512_sub_pd(_mm512_maskz_loadu_pd(m, src), v));
    _mm512_mask_storeu_pd(dst, m, _mm512_add_pd(v, d));
    return d;
  }
}

//! Where the likelihoods of a row's cells come from: given (p[q], the bound) or placed in the
//! table (the offsets and fractions of place512, read from the nodes).
struct Placed512 {
  const double* p = nullptr;
  const std::int32_t* offsets = nullptr;
  const double* fractions = nullptr;
  const double* nodes = nullptr;
};

template <WindowOp Op>
CASTAWAY_AVX512 __m512d p512(const Placed512& from, int i, __mmask8 m) {
  if constexpr (Op == WindowOp::given)
    return _mm512_maskz_loadu_pd(m, from.p + i);
  else
    return read512(from.nodes, from.offsets + i, _mm512_loadu_pd(from.fractions + i));
}

//! The cells 0 … count − 1 of a row: d into `sum`.
template <WindowOp Op>
CASTAWAY_AVX512 __m512d update_row512(const Placed512& from, int count, const double* src, double* dst,
                                      __m512d sum) {
  int i = 0;
  // Two whole vectors an iteration, then the rest under masks; each partial sum still takes its
  // cells in row order.
  for (; i + 16 <= count; i += 16) {
    const __m512d d0 = cells512<Op>(p512<Op>(from, i, 0xff), __mmask8(0xff),
                                    src != nullptr ? src + i : nullptr, dst != nullptr ? dst + i : nullptr);
    const __m512d d1 =
        cells512<Op>(p512<Op>(from, i + 8, 0xff), __mmask8(0xff), src != nullptr ? src + i + 8 : nullptr,
                     dst != nullptr ? dst + i + 8 : nullptr);
    sum = _mm512_add_pd(_mm512_add_pd(sum, d0), d1);
  }
  for (; i < count; i += 8) {
    const int left = count - i;
    const __mmask8 m = left >= 8 ? __mmask8(0xff) : static_cast<__mmask8>((1u << left) - 1u);
    sum = _mm512_add_pd(sum, cells512<Op>(p512<Op>(from, i, m), m, src != nullptr ? src + i : nullptr,
                                          dst != nullptr ? dst + i : nullptr));
  }
  return sum;
}

inline const double* src_at(const WindowJob& job, const WindowRow& r, int q) {
  return job.src != nullptr ? job.src + r.first + q : nullptr;
}
inline double* dst_at(const WindowJob& job, const WindowRow& r, int q) {
  return job.dst != nullptr ? job.dst + r.first + q : nullptr;
}

//! The update of `n` rows placed one after the other from `from` (their row calls made).
template <WindowOp Op>
CASTAWAY_AVX512 __m512d update_rows512(const WindowJob& job, const WindowRow* rows, int n, Placed512 from,
                                       __m512d sum) {
  for (int b = 0; b < n; ++b) {
    const WindowRow& r = rows[b];
    const int count = r.i1 - r.i0 + 1;
    sum = update_row512<Op>(from, count, src_at(job, r, 0), dst_at(job, r, 0), sum);
    // Only the source in use moves: the others are null, and null + n is undefined.
    if constexpr (Op == WindowOp::given) {
      from.p += count;
    } else {
      from.offsets += count;
      from.fractions += count;
    }
  }
  return sum;
}

//! Places the cells q0 … q0 + count − 1 of a row: offsets and fractions from [0], whole vectors (up
//! to 7 lanes past count written).
CASTAWAY_AVX512 void place_row512(const Constants512& k, const WindowRow& r, int q0, int count,
                                  std::int32_t* offsets, double* fractions) {
  const __m512d dx0 = _mm512_set1_pd(r.dx0), dy2 = _mm512_set1_pd(r.dy2);
  __m512d q = _mm512_add_pd(_mm512_setr_pd(0, 1, 2, 3, 4, 5, 6, 7), _mm512_set1_pd(static_cast<double>(q0)));
  for (int i = 0; i < count; i += 8) {
    _mm512_storeu_pd(fractions + i, place512(k, _mm512_add_pd(dx0, _mm512_mul_pd(q, k.c)), dy2, offsets + i));
    q = _mm512_add_pd(q, k.eight);
  }
}

//! The most cells placed at a time (of several rows).
constexpr int kPlaced512 = 128;

template <WindowOp Op>
__attribute__((target("avx512f,avx512dq"))) double run_avx512(const WindowJob& job) {
  const Constants512 k{_mm512_set1_pd(job.table.inv_step), _mm512_set1_pd(job.table.last),
                       _mm512_set1_pd(job.grid->cell_size), _mm512_set1_pd(8.0)};
  // Masked-off lanes add +0 (their loads are zero, their P finite): a sum that starts at +0 never
  // becomes −0, so that adds nothing.
  __m512d sum = _mm512_setzero_pd();
  WindowRows rows(*job.grid, job.x, job.y, job.radius);
  WindowRow batch[WindowRows::kBatch];
  if constexpr (Op == WindowOp::given) {
    // The bound: the update of each row with its likelihoods read.
    Placed512 from;
    from.p = job.given;
    for (int n = rows.next(batch); n > 0; n = rows.next(batch)) {
      for (int b = 0; b < n; ++b) {
        const WindowRow& r = batch[b];
        if (job.row != nullptr) job.row(job.context, r.j, r.i0, r.i1);
        const int count = r.i1 - r.i0 + 1;
        sum = update_row512<Op>(from, count, nullptr, job.dst + r.first, sum);
        from.p += count;
      }
    }
  } else {
    // Two passes: where several rows' cells fall in the table (offsets and fractions), then those
    // rows' lookups and update (the bound's loop). In one pass each cell's node loads wait at the
    // end of a long chain (t, its index, the store and load of the index), and what is queued
    // behind them fills the scheduler (about 0.2 ns a cell of 0.8 here).
    alignas(64) std::int32_t offsets[kPlaced512 + 8];
    alignas(64) double fractions[kPlaced512 + 8];
    const Placed512 placed{nullptr, offsets, fractions, job.table.nodes};
    for (int n = rows.next(batch); n > 0; n = rows.next(batch)) {
      int b0 = 0, used = 0;  // rows b0 … b − 1 are placed in [0, used)
      for (int b = 0; b < n; ++b) {
        const WindowRow& r = batch[b];
        const int count = r.i1 - r.i0 + 1;
        // The row call here, before its cells as promised, with few registers live (a call
        // spills every vector register).
        if (job.row != nullptr) job.row(job.context, r.j, r.i0, r.i1);
        if (used + count > kPlaced512) {
          __asm__("" : "+m"(offsets), "+m"(fractions));
          sum = update_rows512<Op>(job, batch + b0, b - b0, placed, sum);
          b0 = b;
          used = 0;
        }
        if (count > kPlaced512) {
          // A row longer than the buffers, in runs of whole vectors.
          for (int q0 = 0; q0 < count; q0 += kPlaced512) {
            const int run = std::min(kPlaced512, count - q0);
            place_row512(k, r, q0, run, offsets, fractions);
            __asm__("" : "+m"(offsets), "+m"(fractions));
            sum = update_row512<Op>(placed, run, src_at(job, r, q0), dst_at(job, r, q0), sum);
          }
          b0 = b + 1;
          continue;
        }
        place_row512(k, r, 0, count, offsets + used, fractions + used);
        used += count;
      }
      __asm__("" : "+m"(offsets), "+m"(fractions));
      sum = update_rows512<Op>(job, batch + b0, n - b0, placed, sum);
    }
  }
  alignas(64) double s[8];
  _mm512_store_pd(s, sum);
  return combine_partial_sums(s);
}

__attribute__((target("avx512f,avx512dq"))) void likelihoods_avx512(const WindowTable& t, double c,
                                                                    double dx0, double dy2, int q0, int count,
                                                                    double* out) {
  const Constants512 k{_mm512_set1_pd(t.inv_step), _mm512_set1_pd(t.last), _mm512_set1_pd(c),
                       _mm512_set1_pd(8.0)};
  const __m512d x0 = _mm512_set1_pd(dx0), y2 = _mm512_set1_pd(dy2);
  __m512d q = _mm512_add_pd(_mm512_setr_pd(0, 1, 2, 3, 4, 5, 6, 7), _mm512_set1_pd(static_cast<double>(q0)));
  for (int i = 0; i < count; i += 8) {
    const int left = count - i;
    const __mmask8 m = left >= 8 ? __mmask8(0xff) : static_cast<__mmask8>((1u << left) - 1u);
    _mm512_mask_storeu_pd(out + i, m,
                          likelihood512(t.nodes, k, _mm512_add_pd(x0, _mm512_mul_pd(q, k.c)), y2));
    q = _mm512_add_pd(q, k.eight);
  }
}

// ---------------------------------------------------------------------------------------------
// AVX2: 4 cells a vector, two vectors for the 8 partial sums; a row's last 1–3 cells through
// masked loads and scalar stores (AVX2's masked store is slow on AMD's cores).

#define CASTAWAY_AVX2 __attribute__((target("avx2"), always_inline)) inline

struct Constants256 {
  __m256d inv, last, c, four;
};

CASTAWAY_AVX2 __m256d likelihood256(const double* nodes, const Constants256& k, __m256d dx, __m256d dy2) {
  const __m256d t = _mm256_mul_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), dy2), k.inv);
  const __m256d kd = _mm256_min_pd(_mm256_round_pd(t, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC), k.last);
  const __m256d frac = _mm256_sub_pd(t, kd);
  // The nodes' offsets 2k through memory, as on the AVX-512 path.
  alignas(16) std::int32_t ix[4];
  const __m128i k32 = _mm256_cvttpd_epi32(kd);
  _mm_store_si128(reinterpret_cast<__m128i*>(ix), _mm_add_epi32(k32, k32));
  __asm__("" : "+m"(ix));
  const __m256d a =
      _mm256_insertf128_pd(_mm256_castpd128_pd256(node128_at(nodes, ix[0])), node128_at(nodes, ix[2]), 1);
  const __m256d b =
      _mm256_insertf128_pd(_mm256_castpd128_pd256(node128_at(nodes, ix[1])), node128_at(nodes, ix[3]), 1);
  return _mm256_add_pd(_mm256_unpacklo_pd(a, b), _mm256_mul_pd(frac, _mm256_unpackhi_pd(a, b)));
}

template <bool Full>
CASTAWAY_AVX2 __m256d load256(const double* at, __m256i mask) {
  if constexpr (Full)
    return _mm256_loadu_pd(at);
  else
    return _mm256_maskload_pd(at, mask);
}

template <bool Full>
CASTAWAY_AVX2 void store256(double* at, __m256d v, int lanes) {
  if constexpr (Full) {
    _mm256_storeu_pd(at, v);
  } else {
    alignas(32) double o[4];
    _mm256_store_pd(o, v);
    for (int l = 0; l < lanes; ++l) at[l] = o[l];
  }
}

//! A whole vector of cells (Full) or its first `lanes` under `mask`, their stores one by one.
template <WindowOp Op, bool Full>
CASTAWAY_AVX2 __m256d cells256(__m256d p, __m256i mask, int lanes, const double* src, double* dst) {
  if constexpr (Op == WindowOp::detected) {
    return _mm256_mul_pd(load256<Full>(src, mask), p);
  } else if constexpr (Op == WindowOp::no_detection || Op == WindowOp::given) {
    const __m256d v = load256<Full>(dst, mask);
    const __m256d d = _mm256_mul_pd(v, p);
    store256<Full>(dst, _mm256_sub_pd(v, d), lanes);
    return d;
  } else if constexpr (Op == WindowOp::detection) {
    const __m256d d = _mm256_mul_pd(load256<Full>(src, mask), p);
    store256<Full>(dst, d, lanes);
    return d;
  } else {
    const __m256d v = load256<Full>(dst, mask);
    const __m256d d = _mm256_mul_pd(p, _mm256_sub_pd(load256<Full>(src, mask), v));
    store256<Full>(dst, _mm256_add_pd(v, d), lanes);
    return d;
  }
}

alignas(32) constexpr std::int64_t kLaneMasks[8] = {-1, -1, -1, -1, 0, 0, 0, 0};

//! The first min(n, 4) lanes.
CASTAWAY_AVX2 __m256i lanes256(int n) {
  return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(kLaneMasks + 4 - std::min(n, 4)));
}

//! The likelihoods of a row's cells i … i + 3, whose q is `q` (moved on to the next four), or
//! given[i …] (those up to `count`).
template <WindowOp Op>
CASTAWAY_AVX2 __m256d likelihoods256(const double* nodes, const Constants256& k, __m256d dx0, __m256d dy2,
                                     __m256d& q, const double* given, int i, int count) {
  if constexpr (Op == WindowOp::given) {
    return count - i >= 4 ? _mm256_loadu_pd(given + i) : _mm256_maskload_pd(given + i, lanes256(count - i));
  } else {
    const __m256d p = likelihood256(nodes, k, _mm256_add_pd(dx0, _mm256_mul_pd(q, k.c)), dy2);
    q = _mm256_add_pd(q, k.four);
    return p;
  }
}

template <WindowOp Op>
__attribute__((target("avx2"))) double run_avx2(const WindowJob& job) {
  const Constants256 k{_mm256_set1_pd(job.table.inv_step), _mm256_set1_pd(job.table.last),
                       _mm256_set1_pd(job.grid->cell_size), _mm256_set1_pd(4.0)};
  const __m256d iota = _mm256_setr_pd(0, 1, 2, 3);
  const __m256i none = _mm256_setzero_si256();
  const double* nodes = job.table.nodes;
  const double* given = job.given;
  __m256d lo = _mm256_setzero_pd(), hi = _mm256_setzero_pd();  // partial sums 0–3, 4–7
  WindowRows rows(*job.grid, job.x, job.y, job.radius);
  WindowRow batch[WindowRows::kBatch];
  for (int n = rows.next(batch); n > 0; n = rows.next(batch)) {
    for (int b = 0; b < n; ++b) {
      const WindowRow& r = batch[b];
      if (job.row != nullptr) job.row(job.context, r.j, r.i0, r.i1);
      const int count = r.i1 - r.i0 + 1;
      const double* src = job.src != nullptr ? job.src + r.first : nullptr;
      double* dst = job.dst != nullptr ? job.dst + r.first : nullptr;
      const __m256d dx0 = _mm256_set1_pd(r.dx0), dy2 = _mm256_set1_pd(r.dy2);
      __m256d q = iota;
#define p_at(i) likelihoods256<Op>(nodes, k, dx0, dy2, q, given, (i), count)
      const auto s_at = [&](int i) { return src != nullptr ? src + i : nullptr; };
      const auto d_at = [&](int i) { return dst != nullptr ? dst + i : nullptr; };
      int i = 0;
      for (; i + 8 <= count; i += 8) {
        const __m256d p0 = p_at(i), p1 = p_at(i + 4);
        lo = _mm256_add_pd(lo, cells256<Op, true>(p0, none, 4, s_at(i), d_at(i)));
        hi = _mm256_add_pd(hi, cells256<Op, true>(p1, none, 4, s_at(i + 4), d_at(i + 4)));
      }
      // The last 0–7 cells: a whole vector into the low sums, a part of one into the next.
      bool into_hi = false;  // (no pointer to the sums: they stay in registers)
      if (i + 4 <= count) {
        lo = _mm256_add_pd(lo, cells256<Op, true>(p_at(i), none, 4, s_at(i), d_at(i)));
        i += 4;
        into_hi = true;
      }
      if (i < count) {
        const int left = count - i;
        const __m256d d = cells256<Op, false>(p_at(i), lanes256(left), left, s_at(i), d_at(i));
        if (into_hi)
          hi = _mm256_add_pd(hi, d);
        else
          lo = _mm256_add_pd(lo, d);
      }
#undef p_at
      if constexpr (Op == WindowOp::given) given += count;
    }
  }
  alignas(32) double s[8];
  _mm256_store_pd(s, lo);
  _mm256_store_pd(s + 4, hi);
  return combine_partial_sums(s);
}

__attribute__((target("avx2"))) void likelihoods_avx2(const WindowTable& t, double c, double dx0, double dy2,
                                                      int q0, int count, double* out) {
  const Constants256 k{_mm256_set1_pd(t.inv_step), _mm256_set1_pd(t.last), _mm256_set1_pd(c),
                       _mm256_set1_pd(4.0)};
  const __m256d x0 = _mm256_set1_pd(dx0), y2 = _mm256_set1_pd(dy2);
  __m256d q = _mm256_add_pd(_mm256_setr_pd(0, 1, 2, 3), _mm256_set1_pd(static_cast<double>(q0)));
  int i = 0;
  for (; i + 4 <= count; i += 4) {
    _mm256_storeu_pd(out + i, likelihood256(t.nodes, k, _mm256_add_pd(x0, _mm256_mul_pd(q, k.c)), y2));
    q = _mm256_add_pd(q, k.four);
  }
  if (i < count) {
    alignas(32) double o[4];
    _mm256_store_pd(o, likelihood256(t.nodes, k, _mm256_add_pd(x0, _mm256_mul_pd(q, k.c)), y2));
    for (int l = 0; i + l < count; ++l) out[i + l] = o[l];
  }
}

#endif  // CASTAWAY_WINDOW_X86

// ---------------------------------------------------------------------------------------------
// The choice of path.

bool cpu_supports(WindowPath path) {
  switch (path) {
    case WindowPath::generic:
      return true;
#if CASTAWAY_WINDOW_X86
    case WindowPath::avx2:
      return __builtin_cpu_supports("avx2");
    case WindowPath::avx512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
#else
    default:
      return false;
#endif
  }
  return false;
}

CodePathChoice<WindowPath>& path_choice() {
  // CASTAWAY_WINDOW_PATH=generic|avx2|avx512 chooses another path this CPU supports.
  static CodePathChoice<WindowPath> choice("CASTAWAY_WINDOW_PATH", cpu_supports);
  return choice;
}

WindowPath current() { return path_choice().current(); }

template <WindowOp Op>
double run_on(WindowPath path, const WindowJob& job) {
  switch (path) {
#if CASTAWAY_WINDOW_X86
    case WindowPath::avx512:
      return run_avx512<Op>(job);
    case WindowPath::avx2:
      return run_avx2<Op>(job);
#endif
    default:
      return run_generic<Op>(job);
  }
}

}  // namespace

double run_window(WindowOp op, const WindowJob& job) {
  const WindowPath path = current();
  switch (op) {
    case WindowOp::detected:
      return run_on<WindowOp::detected>(path, job);
    case WindowOp::no_detection:
      return run_on<WindowOp::no_detection>(path, job);
    case WindowOp::detection:
      return run_on<WindowOp::detection>(path, job);
    case WindowOp::difference:
      return run_on<WindowOp::difference>(path, job);
    case WindowOp::given:
      return run_on<WindowOp::given>(path, job);
  }
  return 0.0;
}

void window_likelihoods(const WindowTable& table, double cell, double dx0, double dy2, int q0, int count,
                        double* out) {
  switch (current()) {
#if CASTAWAY_WINDOW_X86
    case WindowPath::avx512:
      return likelihoods_avx512(table, cell, dx0, dy2, q0, count, out);
    case WindowPath::avx2:
      return likelihoods_avx2(table, cell, dx0, dy2, q0, count, out);
#endif
    default:
      return likelihoods_generic(table, cell, dx0, dy2, q0, count, out);
  }
}

void visit_window(const WindowTable& table, const Grid& grid, double x, double y, double radius,
                  void (*row)(void*, int, int, int), void (*cells)(void*, std::size_t, int, const double*),
                  void* context) {
  constexpr int kRun = 256;
  double p[kRun];
  WindowRows rows(grid, x, y, radius);
  WindowRow batch[WindowRows::kBatch];
  for (int n = rows.next(batch); n > 0; n = rows.next(batch)) {
    for (int b = 0; b < n; ++b) {
      const WindowRow& r = batch[b];
      if (row != nullptr) row(context, r.j, r.i0, r.i1);
      const int count = r.i1 - r.i0 + 1;
      for (int q = 0; q < count; q += kRun) {
        const int run = std::min(kRun, count - q);
        window_likelihoods(table, grid.cell_size, r.dx0, r.dy2, q, run, p);
        cells(context, r.first + static_cast<std::size_t>(q), run, p);
      }
    }
  }
}

}  // namespace detail

std::string to_string(WindowPath path) {
  switch (path) {
    case WindowPath::generic:
      return "generic";
    case WindowPath::avx2:
      return "avx2";
    case WindowPath::avx512:
      return "avx512";
  }
  return "unknown";
}

WindowPath window_path() { return detail::current(); }

bool window_path_supported(WindowPath path) { return detail::path_choice().supported(path); }

std::vector<WindowPath> supported_window_paths() { return detail::path_choice().supported_paths(); }

bool set_window_path(WindowPath path) { return detail::path_choice().set(path); }

void reset_window_path() { detail::path_choice().reset(); }

}  // namespace castaway
