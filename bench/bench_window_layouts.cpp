// Layouts of the window loop's table lookup, measured on the no-detection update of the filter's
// window (docs/performance.md, issue 14): which one src/core/window_kernels.cpp uses, and why.
// Part of castaway_windows_bench (x86-64 only):
//   taskset -c 1 build/bench/castaway_windows_bench --benchmark_filter=Layout
// A table of its own (the paper's radar, 4096 nodes) in two forms: (value, slope) pairs as
// DetectionTable holds it, and separate value and slope arrays. One window repeated, its mass
// restored every 8 scans (timed: about 0.06 ns a cell).
#if defined(__x86_64__) && defined(__GNUC__)
#include <benchmark/benchmark.h>
#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

// GCC 12 warns of the self-initialised undefined vectors inside its own AVX-512 intrinsics.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

namespace {

struct Table {
  std::vector<double> nodes, value, slope;  // pairs; the same apart
  double inv = 0.0, last = 0.0;
  Table() {
    const int n = 4096;
    const double radius = 946.3, step = radius * radius / (n - 1);
    inv = 1.0 / step;
    last = n - 1;
    for (int k = 0; k < n; ++k) {
      const double d = std::hypot(250.0, std::sqrt(k * step)), q = 250.0 / d;
      value.push_back(0.8 * q * q * q * q * std::exp(-2.0 * (0.004 * d - 1.0)));
    }
    for (int k = 0; k < n; ++k) slope.push_back(k + 1 < n ? value[k + 1] - value[k] : 0.0);
    for (int k = 0; k < n; ++k) nodes.insert(nodes.end(), {value[k], slope[k]});
  }
};

struct Row {
  int first, count;
  double dx0, dy2;
};

struct Window {
  Table table;
  std::vector<Row> rows;
  std::vector<double> mass0;
  std::size_t cells = 0;
  Window() {
    // 160 × 160 cells of 25 m about the origin, the sensor at (-30.3, 41.7).
    const int n = 160;
    const double c = 25.0, x0 = -2000.0, x = -30.3, y = 41.7, r = 946.3;
    for (int j = 0; j < n; ++j) {
      const double dy = x0 + (j + 0.5) * c - y, rem = r * r - dy * dy;
      if (rem <= 0.0) continue;
      const double h = std::sqrt(rem);
      const int i0 = std::max(0, static_cast<int>(std::ceil((x - h - x0) / c - 0.5)));
      const int i1 = std::min(n - 1, static_cast<int>(std::floor((x + h - x0) / c - 0.5)));
      if (i1 < i0) continue;
      rows.push_back({j * n + i0, i1 - i0 + 1, x0 + (i0 + 0.5) * c - x, dy * dy});
      cells += static_cast<std::size_t>(i1 - i0 + 1);
    }
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double px = x0 + (i + 0.5) * c, py = x0 + (j + 0.5) * c;
        mass0.push_back(std::exp(-(px * px + py * py) / (2.0 * 500.0 * 500.0)));
      }
  }
};

const Window& window() {
  static const Window w;
  return w;
}

double scalar(const Table& t, double* m) {
  double sum = 0.0;
  for (const Row& r : window().rows) {
    double dx = r.dx0;
    for (int q = 0; q < r.count; ++q, dx += 25.0) {
      const double tt = (dx * dx + r.dy2) * t.inv;
      const auto k = static_cast<std::size_t>(std::min(tt, t.last));
      const double p = t.nodes[2 * k] + (tt - static_cast<double>(k)) * t.nodes[2 * k + 1];
      const double d = m[r.first + q] * p;
      sum += d;
      m[r.first + q] -= d;
    }
  }
  return sum;
}

enum Layout { separate_gather, pair_gather, pair_loads_permute, pair_loads_unpack, pair_loads_extract };

#define LAYOUT_AVX512 __attribute__((target("avx512f,avx512dq")))
#define LAYOUT_AVX2 __attribute__((target("avx2")))

template <Layout L>
LAYOUT_AVX512 double avx512(const Table& t, double* m) {
  const __m512d inv = _mm512_set1_pd(t.inv), last = _mm512_set1_pd(t.last), c = _mm512_set1_pd(25.0);
  const double* n = t.nodes.data();
  __m512d sum = _mm512_setzero_pd();
  for (const Row& r : window().rows) {
    __m512d q = _mm512_setr_pd(0, 1, 2, 3, 4, 5, 6, 7);
    const __m512d dx0 = _mm512_set1_pd(r.dx0), dy2 = _mm512_set1_pd(r.dy2);
    for (int i = 0; i < r.count; i += 8) {
      const int left = r.count - i;
      const __mmask8 mask = left >= 8 ? __mmask8(0xff) : static_cast<__mmask8>((1u << left) - 1u);
      const __m512d dx = _mm512_add_pd(dx0, _mm512_mul_pd(q, c));
      q = _mm512_add_pd(q, _mm512_set1_pd(8.0));
      const __m512d tt = _mm512_mul_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), dy2), inv);
      const __m512d kd =
          _mm512_min_pd(_mm512_roundscale_pd(tt, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC), last);
      const __m256i idx = _mm512_cvttpd_epi32(kd);
      __m512d v, s;
      if constexpr (L == separate_gather) {
        v = _mm512_i32gather_pd(idx, t.value.data(), 8);
        s = _mm512_i32gather_pd(idx, t.slope.data(), 8);
      } else if constexpr (L == pair_gather) {
        const __m256i i2 = _mm256_add_epi32(idx, idx);
        v = _mm512_i32gather_pd(i2, n, 8);
        s = _mm512_i32gather_pd(i2, n + 1, 8);
      } else {
        std::int32_t ix[8];
        if constexpr (L == pair_loads_extract) {
          const __m128i lo = _mm256_castsi256_si128(idx), hi = _mm256_extracti128_si256(idx, 1);
          ix[0] = _mm_cvtsi128_si32(lo), ix[1] = _mm_extract_epi32(lo, 1), ix[2] = _mm_extract_epi32(lo, 2);
          ix[3] = _mm_extract_epi32(lo, 3), ix[4] = _mm_cvtsi128_si32(hi), ix[5] = _mm_extract_epi32(hi, 1);
          ix[6] = _mm_extract_epi32(hi, 2), ix[7] = _mm_extract_epi32(hi, 3);
        } else {
          _mm256_storeu_si256(reinterpret_cast<__m256i*>(ix), idx);
        }
        // permute: a = nodes 0–3, b = 4–7; unpack and extract: a = nodes 0, 2, 4, 6, b = 1, 3, 5, 7.
        const int o = L == pair_loads_permute ? 1 : 2, h = L == pair_loads_permute ? 4 : 1;
        __m512d a = _mm512_castpd128_pd512(_mm_loadu_pd(n + 2 * ix[0]));
        a = _mm512_insertf64x2(a, _mm_loadu_pd(n + 2 * ix[o]), 1);
        a = _mm512_insertf64x2(a, _mm_loadu_pd(n + 2 * ix[2 * o]), 2);
        a = _mm512_insertf64x2(a, _mm_loadu_pd(n + 2 * ix[3 * o]), 3);
        __m512d b = _mm512_castpd128_pd512(_mm_loadu_pd(n + 2 * ix[h]));
        b = _mm512_insertf64x2(b, _mm_loadu_pd(n + 2 * ix[h + o]), 1);
        b = _mm512_insertf64x2(b, _mm_loadu_pd(n + 2 * ix[h + 2 * o]), 2);
        b = _mm512_insertf64x2(b, _mm_loadu_pd(n + 2 * ix[h + 3 * o]), 3);
        if constexpr (L == pair_loads_permute) {
          v = _mm512_permutex2var_pd(a, _mm512_setr_epi64(0, 2, 4, 6, 8, 10, 12, 14), b);
          s = _mm512_permutex2var_pd(a, _mm512_setr_epi64(1, 3, 5, 7, 9, 11, 13, 15), b);
        } else {
          v = _mm512_unpacklo_pd(a, b);
          s = _mm512_unpackhi_pd(a, b);
        }
      }
      const __m512d p = _mm512_add_pd(v, _mm512_mul_pd(_mm512_sub_pd(tt, kd), s));
      double* at = m + r.first + i;
      const __m512d mm = _mm512_maskz_loadu_pd(mask, at);
      const __m512d d = _mm512_mul_pd(mm, p);
      sum = _mm512_add_pd(sum, d);
      _mm512_mask_storeu_pd(at, mask, _mm512_sub_pd(mm, d));
    }
  }
  return _mm512_reduce_add_pd(sum);
}

template <Layout L>
LAYOUT_AVX2 double avx2(const Table& t, double* m) {
  const __m256d inv = _mm256_set1_pd(t.inv), last = _mm256_set1_pd(t.last), c = _mm256_set1_pd(25.0);
  const double* n = t.nodes.data();
  __m256d sum = _mm256_setzero_pd();
  double tail = 0.0;
  for (const Row& r : window().rows) {
    __m256d q = _mm256_setr_pd(0, 1, 2, 3);
    const __m256d dx0 = _mm256_set1_pd(r.dx0), dy2 = _mm256_set1_pd(r.dy2);
    int i = 0;
    for (; i + 4 <= r.count; i += 4) {
      const __m256d dx = _mm256_add_pd(dx0, _mm256_mul_pd(q, c));
      q = _mm256_add_pd(q, _mm256_set1_pd(4.0));
      const __m256d tt = _mm256_mul_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), dy2), inv);
      const __m256d kd = _mm256_min_pd(_mm256_round_pd(tt, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC), last);
      const __m128i idx = _mm256_cvttpd_epi32(kd);
      __m256d v, s;
      if constexpr (L == separate_gather) {
        v = _mm256_i32gather_pd(t.value.data(), idx, 8);
        s = _mm256_i32gather_pd(t.slope.data(), idx, 8);
      } else if constexpr (L == pair_gather) {
        const __m128i i2 = _mm_add_epi32(idx, idx);
        v = _mm256_i32gather_pd(n, i2, 8);
        s = _mm256_i32gather_pd(n + 1, i2, 8);
      } else {
        const __m256d a =
            _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(n + 2 * _mm_cvtsi128_si32(idx))),
                                 _mm_loadu_pd(n + 2 * _mm_extract_epi32(idx, 2)), 1);
        const __m256d b =
            _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(n + 2 * _mm_extract_epi32(idx, 1))),
                                 _mm_loadu_pd(n + 2 * _mm_extract_epi32(idx, 3)), 1);
        v = _mm256_unpacklo_pd(a, b);
        s = _mm256_unpackhi_pd(a, b);
      }
      const __m256d p = _mm256_add_pd(v, _mm256_mul_pd(_mm256_sub_pd(tt, kd), s));
      double* at = m + r.first + i;
      const __m256d mm = _mm256_loadu_pd(at);
      const __m256d d = _mm256_mul_pd(mm, p);
      sum = _mm256_add_pd(sum, d);
      _mm256_storeu_pd(at, _mm256_sub_pd(mm, d));
    }
    for (double dx = r.dx0 + i * 25.0; i < r.count; ++i, dx += 25.0) {  // the last 0–3 cells
      const double tt = (dx * dx + r.dy2) * t.inv;
      const auto k = static_cast<std::size_t>(std::min(tt, t.last));
      const double d = m[r.first + i] * (t.nodes[2 * k] + (tt - static_cast<double>(k)) * t.nodes[2 * k + 1]);
      tail += d;
      m[r.first + i] -= d;
    }
  }
  alignas(32) double s[4];
  _mm256_store_pd(s, sum);
  return (s[0] + s[2]) + (s[1] + s[3]) + tail;
}

template <class F>
void layout(benchmark::State& state, bool supported, F f) {
  if (!supported) {
    state.SkipWithError("this CPU lacks the instructions");
    return;
  }
  const Window& w = window();
  std::vector<double> m = w.mass0;
  double sum = 0.0;
  for (auto _ : state) {
    for (int k = 0; k < 8; ++k) sum += f(w.table, m.data());
    std::copy(w.mass0.begin(), w.mass0.end(), m.begin());
    benchmark::DoNotOptimize(sum);
  }
  state.counters["ns_per_cell"] =
      benchmark::Counter(static_cast<double>(w.cells) * 8 * 1e-9,
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

bool has_avx512() { return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq"); }
bool has_avx2() { return __builtin_cpu_supports("avx2"); }

}  // namespace

static void BM_LayoutScalar(benchmark::State& s) { layout(s, true, scalar); }
static void BM_LayoutAvx512SeparateGather(benchmark::State& s) {
  layout(s, has_avx512(), avx512<separate_gather>);
}
static void BM_LayoutAvx512PairGather(benchmark::State& s) { layout(s, has_avx512(), avx512<pair_gather>); }
static void BM_LayoutAvx512PairLoadsPermute(benchmark::State& s) {
  layout(s, has_avx512(), avx512<pair_loads_permute>);
}
static void BM_LayoutAvx512PairLoadsUnpack(benchmark::State& s) {
  layout(s, has_avx512(), avx512<pair_loads_unpack>);
}
static void BM_LayoutAvx512PairLoadsExtract(benchmark::State& s) {
  layout(s, has_avx512(), avx512<pair_loads_extract>);
}
static void BM_LayoutAvx2SeparateGather(benchmark::State& s) { layout(s, has_avx2(), avx2<separate_gather>); }
static void BM_LayoutAvx2PairGather(benchmark::State& s) { layout(s, has_avx2(), avx2<pair_gather>); }
static void BM_LayoutAvx2PairLoadsUnpack(benchmark::State& s) {
  layout(s, has_avx2(), avx2<pair_loads_unpack>);
}
BENCHMARK(BM_LayoutScalar);
BENCHMARK(BM_LayoutAvx512SeparateGather);
BENCHMARK(BM_LayoutAvx512PairGather);
BENCHMARK(BM_LayoutAvx512PairLoadsPermute);
BENCHMARK(BM_LayoutAvx512PairLoadsUnpack);
BENCHMARK(BM_LayoutAvx512PairLoadsExtract);
BENCHMARK(BM_LayoutAvx2SeparateGather);
BENCHMARK(BM_LayoutAvx2PairGather);
BENCHMARK(BM_LayoutAvx2PairLoadsUnpack);
#endif
