// Cascade (cascade.hpp): staging of the rows, their norms and sparsity, and row values.
#include "cascade.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace mocca::qp::detail {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

/// One pass over x[0..n): returns the number of non-zero entries (NaN counts as non-zero) and
/// sets ss to the sum of squares. Two entries at a time where SSE2 is available (GCC vectorises
/// neither the count nor, without reassociation, the sum).
int scanRow(const double* x, int n, double& ss) {
  int count = 0, i = 0;
  double sum = 0.0;
#if defined(__SSE2__)
  const __m128d zero = _mm_setzero_pd();
  __m128d acc0 = zero, acc1 = zero;
  for (; i + 4 <= n; i += 4) {
    const __m128d u = _mm_loadu_pd(x + i), v = _mm_loadu_pd(x + i + 2);
    acc0 = _mm_add_pd(acc0, _mm_mul_pd(u, u));
    acc1 = _mm_add_pd(acc1, _mm_mul_pd(v, v));
    const int mu = _mm_movemask_pd(_mm_cmpneq_pd(u, zero));
    const int mv = _mm_movemask_pd(_mm_cmpneq_pd(v, zero));
    count += (mu & 1) + (mu >> 1) + (mv & 1) + (mv >> 1);
  }
  double lanes[2];
  _mm_storeu_pd(lanes, _mm_add_pd(acc0, acc1));
  sum = lanes[0] + lanes[1];
#endif
  for (; i < n; ++i) {
    sum += x[i] * x[i];
    count += x[i] != 0.0;
  }
  ss = sum;
  return count;
}

/// Writes the indices and values of the `count` non-zeros of x[0..n), skipping zero quadruples
/// with one test where SSE2 is available, and stopping after the last non-zero.
void compactRow(const double* x, int n, int count, int* idx, double* val) {
  int t = 0, i = 0;
#if defined(__SSE2__)
  const __m128d zero = _mm_setzero_pd();
  for (; i + 4 <= n && t < count; i += 4) {
    const int mask = _mm_movemask_pd(_mm_cmpneq_pd(_mm_loadu_pd(x + i), zero)) |
                     _mm_movemask_pd(_mm_cmpneq_pd(_mm_loadu_pd(x + i + 2), zero)) << 2;
    if (mask == 0) continue;
    for (int b = 0; b < 4; ++b)
      if (mask & (1 << b)) {
        idx[t] = i + b;
        val[t++] = x[i + b];
      }
  }
#endif
  for (; i < n && t < count; ++i)
    if (x[i] != 0.0) {
      idx[t] = i;
      val[t++] = x[i];
    }
}

#if defined(__SSE2__)
/// The number of set bits of b (the x86-64 baseline has no popcnt instruction; GCC's builtin
/// then calls into libgcc).
inline int bitCount(std::uint64_t b) {
  b -= (b >> 1) & 0x5555555555555555ULL;
  b = (b & 0x3333333333333333ULL) + ((b >> 2) & 0x3333333333333333ULL);
  b = (b + (b >> 4)) & 0x0f0f0f0f0f0f0f0fULL;
  return static_cast<int>((b * 0x0101010101010101ULL) >> 56);
}

/// Adds the non-zeros of entries [c0, c0 + 64) of a staged row d (bit b of `bits` set: d[c0 + b]
/// is non-zero) to the row's `count` so far, recording them in its slot (idx, val) while the row
/// can still be sparse (at most cap non-zeros). Returns the new count.
inline int appendNonZeros(std::uint64_t bits, int c0, const double* d, int count, int cap, int* idx,
                          double* val) {
  const int total = count + bitCount(bits);
  if (total <= cap)
    for (; bits != 0; bits &= bits - 1) {
      const int c = c0 + __builtin_ctzll(bits);
      idx[count] = c;
      val[count++] = d[c];
    }
  return total;
}
#endif
}  // namespace

bool Cascade::recordRow(int row, double ss, int count, bool eq, bool compact) {
  const size_t stride = sparseCap_ + 1;
  const auto col = (eq ? AeT : CiT).col(row).head(n_);
  // A NaN or infinite entry makes the sum of squares non-finite; so does overflow of a finite row
  // (|a| > 1e154), which the exact test then tells apart.
  const bool finite = std::isfinite(ss) || col.allFinite();
  (eq ? aeNorm_ : ciNorm_)[row] = std::sqrt(ss);
  int& nnz = (eq ? aeNnz_ : ciNnz_)[row];
  nnz = count > sparseCap_ ? -1 : count;
  if (compact && nnz >= 0)
    compactRow(col.data(), n_, count, (eq ? aeIdx_ : ciIdx_).data() + row * stride,
               (eq ? aeVal_ : ciVal_).data() + row * stride);
  return finite;
}

bool Cascade::analyseRows(int at, int m, bool eq) {
  // Per row, contiguous in the store: one pass for its sum of squares and non-zero count.
  const Eigen::MatrixXd& store = eq ? AeT : CiT;
  bool finite = true;
  for (int row = at; row < at + m; ++row) {
    double ss;
    const int count = scanRow(store.col(row).data(), n_, ss);
    finite &= recordRow(row, ss, count, eq);
  }
  return finite;
}

bool Cascade::stageRows(const Eigen::MatrixXd& rows, int at, bool eq) {
  // Two rows of the source at a time, along all its columns: each 2 × 2 block becomes two
  // 2-entry stores in the transposed store, the rows' sums of squares stay in one register (each
  // row's summed in its own column order), and each stored pair, compared with zero, sets two of
  // its row's non-zero bits (64 columns at a time). The bits give the counts, and the indices of
  // the rows that stay sparse (at most sparseCap_ non-zeros), so no branch depends on the
  // entries: recording the non-zeros as they were met, or compacting the staged rows afterwards,
  // took about half the staging. A last odd row (or all, without SSE2): one entry at a time.
  const int m = static_cast<int>(rows.rows());
  if (m == 0) return true;
  const int n = n_;
  Eigen::MatrixXd& store = eq ? AeT : CiT;
  const long ldT = store.rows();
  const int stride = sparseCap_ + 1;
  int* idxBase = (eq ? aeIdx_ : ciIdx_).data() + static_cast<size_t>(at) * stride;
  double* valBase = (eq ? aeVal_ : ciVal_).data() + static_cast<size_t>(at) * stride;
  double* dst = store.data() + at * ldT;
  const double* src = rows.data();
  bool finite = true;
  int i = 0;
#if defined(__SSE2__)
  double* norm = (eq ? aeNorm_ : ciNorm_).data() + at;
  int* nnz = (eq ? aeNnz_ : ciNnz_).data() + at;
  const __m128d zero = _mm_setzero_pd(), inf = _mm_set1_pd(kInf);
  for (; i + 2 <= m; i += 2) {
    int* idx0 = idxBase + i * stride;
    double* val0 = valBase + i * stride;
    double* d0 = dst + i * ldT;
    double* d1 = d0 + ldT;
    int n0 = 0, n1 = 0;
    __m128d ss = zero;
    for (int c0 = 0; c0 < n; c0 += 64) {
      const int c1 = std::min(n, c0 + 64);
      // Per row, bit c − c0 set in either lane: its entry c is non-zero (`bit`: those of c and
      // c + 1).
      __m128i nz0 = _mm_setzero_si128(), nz1 = nz0, bit = _mm_set_epi64x(2, 1);
      int c = c0;
      for (; c + 2 <= c1; c += 2, bit = _mm_slli_epi64(bit, 2)) {
        const __m128d a = _mm_loadu_pd(src + static_cast<long>(c) * m + i);
        const __m128d b = _mm_loadu_pd(src + static_cast<long>(c + 1) * m + i);
        ss = _mm_add_pd(ss, _mm_add_pd(_mm_mul_pd(a, a), _mm_mul_pd(b, b)));
        const __m128d lo = _mm_unpacklo_pd(a, b), hi = _mm_unpackhi_pd(a, b);
        _mm_storeu_pd(d0 + c, lo);
        _mm_storeu_pd(d1 + c, hi);
        nz0 = _mm_or_si128(nz0, _mm_and_si128(_mm_castpd_si128(_mm_cmpneq_pd(lo, zero)), bit));
        nz1 = _mm_or_si128(nz1, _mm_and_si128(_mm_castpd_si128(_mm_cmpneq_pd(hi, zero)), bit));
      }
      if (c < c1) {  // n odd: the last column
        const __m128d a = _mm_loadu_pd(src + static_cast<long>(c) * m + i);
        ss = _mm_add_pd(ss, _mm_mul_pd(a, a));
        _mm_storel_pd(d0 + c, a);
        _mm_storeh_pd(d1 + c, a);
        const __m128d lo = _mm_unpacklo_pd(a, zero), hi = _mm_unpackhi_pd(a, zero);
        nz0 = _mm_or_si128(nz0, _mm_and_si128(_mm_castpd_si128(_mm_cmpneq_pd(lo, zero)), bit));
        nz1 = _mm_or_si128(nz1, _mm_and_si128(_mm_castpd_si128(_mm_cmpneq_pd(hi, zero)), bit));
      }
      std::uint64_t bits[4];
      _mm_storeu_si128(reinterpret_cast<__m128i*>(bits), nz0);
      _mm_storeu_si128(reinterpret_cast<__m128i*>(bits + 2), nz1);
      n0 = appendNonZeros(bits[0] | bits[1], c0, d0, n0, sparseCap_, idx0, val0);
      n1 = appendNonZeros(bits[2] | bits[3], c0, d1, n1, sparseCap_, idx0 + stride, val0 + stride);
    }
    // What recordRow() records, for both rows at once. A finite sum of squares has only finite
    // terms, so testing both rows' entries exactly when either sum is not finite tests that row.
    _mm_storeu_pd(norm + i, _mm_sqrt_pd(ss));
    nnz[i] = n0 > sparseCap_ ? -1 : n0;
    nnz[i + 1] = n1 > sparseCap_ ? -1 : n1;
    if (_mm_movemask_pd(_mm_cmplt_pd(ss, inf)) != 3)
      finite &= store.col(at + i).head(n).allFinite() && store.col(at + i + 1).head(n).allFinite();
  }
#endif
  for (; i < m; ++i) {
    int* idx = idxBase + i * stride;
    double* val = valBase + i * stride;
    double* d = dst + i * ldT;
    int count = 0;
    double ss = 0.0;
    int c = 0;
    for (; c + 2 <= n; c += 2) {  // the sum of squares in the same order as above
      const double a = src[static_cast<long>(c) * m + i], b = src[static_cast<long>(c + 1) * m + i];
      ss += a * a + b * b;
      d[c] = a;
      d[c + 1] = b;
      if (a != 0.0) {
        if (count < stride) idx[count] = c, val[count] = a;
        ++count;
      }
      if (b != 0.0) {
        if (count < stride) idx[count] = c + 1, val[count] = b;
        ++count;
      }
    }
    for (; c < n; ++c) {
      const double a = src[static_cast<long>(c) * m + i];
      ss += a * a;
      d[c] = a;
      if (a != 0.0) {
        if (count < stride) idx[count] = c, val[count] = a;
        ++count;
      }
    }
    finite &= recordRow(at + i, ss, count, eq, false);
  }
  return finite;
}

bool Cascade::stageEq(int at, const Eigen::MatrixXd& rows) { return stageRows(rows, at, true); }

bool Cascade::stageIneq(int at, const Eigen::MatrixXd& rows) { return stageRows(rows, at, false); }

void Cascade::analyseEq(int at, int m) {
  if (m > 0) analyseRows(at, m, true);
}

void Cascade::analyseIneq(int at, int m) {
  if (m > 0) analyseRows(at, m, false);
}

void Cascade::ineqValues(int begin, int end, const double* x, double* out) const {
  // Row j is column j of CiT: a sparse row (bounds, wrench-cone rows) is a few products from its
  // recorded non-zeros; a dense one a dot product of length n (two accumulators).
  const size_t stride = sparseCap_ + 1;
  const long ld = CiT.rows();
  const int n = n_;
  for (int j = begin; j < end; ++j) {
    const int nnz = ciNnz_[j];
    double acc = 0.0;
    if (nnz >= 0) {
      const int* idx = &ciIdx_[j * stride];
      const double* val = &ciVal_[j * stride];
      for (int t = 0; t < nnz; ++t) acc += val[t] * x[idx[t]];
    } else {
      const double* c = CiT.data() + j * ld;
      int i = 0;
#if defined(__SSE2__)
      __m128d a0 = _mm_setzero_pd(), a1 = a0;
      for (; i + 4 <= n; i += 4) {
        a0 = _mm_add_pd(a0, _mm_mul_pd(_mm_loadu_pd(c + i), _mm_loadu_pd(x + i)));
        a1 = _mm_add_pd(a1, _mm_mul_pd(_mm_loadu_pd(c + i + 2), _mm_loadu_pd(x + i + 2)));
      }
      double lanes[2];
      _mm_storeu_pd(lanes, _mm_add_pd(a0, a1));
      acc = lanes[0] + lanes[1];
#endif
      for (; i < n; ++i) acc += c[i] * x[i];
    }
    out[j] = acc;
  }
}

double Cascade::rowMotion(int end) {
  basis_.applyZ(step_.data(), stepX_.data());
  ineqValues(0, end, stepX_.data(), rowProducts_.data());
  return stepX_.norm();
}

void Cascade::relaxByViolation(int begin, int end, const double* values) {
  if (values == nullptr) {
    ineqValues(begin, end, x_.data(), rowProducts_.data());
    values = rowProducts_.data();
  }
  for (int j = begin; j < end; ++j) {
    const double c = values[j];
    const double w = c - std::clamp(c, li[j], ui[j]);
    lower_[j] = li[j] + w;
    upper_[j] = ui[j] + w;
  }
}

}  // namespace mocca::qp::detail
