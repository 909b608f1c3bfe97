#include "blinkspot/host/triangulation.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <cstring>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
// The AVX2 paths are compiled for their own target (function attributes) and chosen at run time,
// so the library as a whole still runs on any x86-64.
#if defined(__SSE2__) && defined(__GNUC__) && !defined(__clang__)
#define BLINKSPOT_X86_DISPATCH 1
#include <immintrin.h>
#endif

namespace blinkspot::host {

Triangulator::Triangulator(const Calibration& c, double tolerance, int iterations, int grid)
    : pc_(c.camera_projection()),
      pp_(c.projector_projection()),
      k_(c.camera_matrix),
      dist_(c.camera_distortion),
      tolerance_(tolerance),
      iterations_(iterations) {
  // The batch triangulation's coordinates (Y = M_c X + p_c, see triangulate_lanes()): X =
  // M_c^-1 (Y - p_c), and P_p [X; 1] = P_p M_c^-1 Y + (p_p - P_p M_c^-1 p_c).
  const cv::Matx33d m_c = pc_.get_minor<3, 3>(0, 0), m_p = pp_.get_minor<3, 3>(0, 0);
  const cv::Vec3d p_c(pc_(0, 3), pc_(1, 3), pc_(2, 3)), p_p(pp_(0, 3), pp_(1, 3), pp_(2, 3));
  const cv::Matx33d m_c_inv = m_c.inv(cv::DECOMP_LU);
  const cv::Vec3d offset = -(m_c_inv * p_c);
  const cv::Matx33d q = m_p * m_c_inv;
  const cv::Vec3d q_offset = p_p + m_p * offset;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      camera_to_world_(r, c) = m_c_inv(r, c);
      proj_in_camera_(r, c) = q(r, c);
    }
    camera_to_world_(r, 3) = offset(r);
    proj_in_camera_(r, 3) = q_offset(r);
  }
  for (int i = 0; i < 5; ++i) has_distortion_ = has_distortion_ || dist_(i) != 0.0;
  if (!has_distortion_ || grid <= 0 || c.camera_size.width <= 0 || c.camera_size.height <= 0)
    return;
  grid_step_ = grid;
  grid_inv_ = 1.0 / grid;
  // One node beyond the last pixel on each side, so every pixel has four nodes around it.
  grid_w_ = (c.camera_size.width - 1) / grid + 2;
  grid_h_ = (c.camera_size.height - 1) / grid + 2;
  grid_.resize(static_cast<std::size_t>(2 * grid_w_ * grid_h_));
  for (int gy = 0; gy < grid_h_; ++gy) {
    for (int gx = 0; gx < grid_w_; ++gx) {
      const cv::Point2d m(gx * grid, gy * grid);
      const cv::Point2d u = undistort(m);
      float* node = &grid_[static_cast<std::size_t>(2 * (gy * grid_w_ + gx))];
      node[0] = static_cast<float>(u.x - m.x);
      node[1] = static_cast<float>(u.y - m.y);
    }
  }
}

// The fixed-point iteration of cv::undistortPoints, from the start in (x, y), to convergence.
void Triangulator::undistort_normalized(double x0, double y0, double& x, double& y) const {
  const double k1 = dist_(0), k2 = dist_(1), p1 = dist_(2), p2 = dist_(3), k3 = dist_(4);
  for (int it = 0; it < iterations_; ++it) {
    const double r2 = x * x + y * y;
    const double icdist = 1.0 / (1.0 + ((k3 * r2 + k2) * r2 + k1) * r2);
    const double dx = 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
    const double dy = p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
    const double nx = (x0 - dx) * icdist;
    const double ny = (y0 - dy) * icdist;
    const double step = std::fabs(nx - x) + std::fabs(ny - y);
    x = nx;
    y = ny;
    if (!(step >= tolerance_)) break;  // also stops on NaN
  }
}

cv::Point2d Triangulator::undistort(cv::Point2d measured) const {
  if (!has_distortion_) return measured;
  const double fx = k_(0, 0), fy = k_(1, 1), cx = k_(0, 2), cy = k_(1, 2), skew = k_(0, 1);
  const double y0 = (measured.y - cy) / fy;
  const double x0 = (measured.x - cx - skew * y0) / fx;
  double x = x0, y = y0;
  undistort_normalized(x0, y0, x, y);
  return {fx * x + skew * y + cx, fy * y + cy};
}

namespace {

// The bilinear weights of a cell at fractions (fu, fv) and their sum over the four nodes, in
// single precision: the nodes are floats (the table's resolution, about 1e-7 of a displacement
// of a few pixels, is the same), and four float lanes hold two nodes' X and Y, so the batch
// needs half the operations of double lanes. The result, a displacement of a few pixels, is
// within about 1e-6 px of the double-precision sum; it is added to the measured position in
// double. The batch's lanes round exactly as this does (same operations, same order).
struct Weights {
  float w00, w01, w10, w11;
  Weights(double fu, double fv) {
    const float u = static_cast<float>(fu), v = static_cast<float>(fv);
    const float ou = 1.0f - u, ov = 1.0f - v;
    w00 = ou * ov;
    w01 = u * ov;
    w10 = ou * v;
    w11 = u * v;
  }
  // Coordinate xy (0: X, 1: Y) of the displacement: n00 and n10 the cell's top-left and
  // bottom-left nodes, each followed by its right neighbour.
  double apply(const float* n00, const float* n10, int xy) const {
    return static_cast<double>((n00[xy] * w00 + n10[xy] * w10) +
                               (n00[2 + xy] * w01 + n10[2 + xy] * w11));
  }
};

#if defined(BLINKSPOT_X86_DISPATCH)
// Read once at load time; before that (a static initializer elsewhere calling in) it is false,
// which only selects the SSE2 path.
const bool kHasAvx2 = [] {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") != 0;
}();

// The table's constants for the AVX2 batch.
struct TableView {
  const float* grid;
  double inv, last_u, last_v;
  int gw;
};

// Four points per step: (gu, gv), the bounds test, the cell and (fu, fv) as four double lanes,
// the weights and products as eight float lanes, two points per vector in the layout of the
// SSE2 pairs below (a cell's row: two nodes' (dx, dy)). Each lane does Weights' operations in
// its order (the target has no FMA, so nothing is contracted), so the results are bitwise the
// per-point undistort_fast(). The nodes by eight 16-byte loads, not 64-bit gathers (one per
// node for the four points): those took four instructions fewer per point (4.2 k against 6.2 k
// per 253) but ran slower, 0.77 against 0.72 us per 253 points and 13.0 against 11.0 us per
// 4,055 in a loop. A group with a point outside the table goes to `outside` point by point (the
// table where it reaches, else the iteration). Returns the number of points done (a multiple of
// four).
template <class Outside>
__attribute__((target("avx2"))) std::size_t undistort_avx2(const TableView& t, std::size_t i,
                                                           std::size_t n, const double* x,
                                                           const double* y, double* ux, double* uy,
                                                           Outside& outside) {
  const __m256d inv = _mm256_set1_pd(t.inv), last_u = _mm256_set1_pd(t.last_u),
                last_v = _mm256_set1_pd(t.last_v), zero = _mm256_setzero_pd();
  const __m128i gw = _mm_set1_epi32(t.gw);
  const __m128 one = _mm_set1_ps(1.0f);
  const std::size_t row = 2 * static_cast<std::size_t>(t.gw);
  for (; i + 4 <= n; i += 4) {
    const __m256d mx = _mm256_loadu_pd(x + i), my = _mm256_loadu_pd(y + i);
    const __m256d gu = _mm256_mul_pd(mx, inv), gv = _mm256_mul_pd(my, inv);
    const __m256d inside = _mm256_and_pd(
        _mm256_and_pd(_mm256_cmp_pd(gu, zero, _CMP_GE_OQ), _mm256_cmp_pd(gv, zero, _CMP_GE_OQ)),
        _mm256_and_pd(_mm256_cmp_pd(gu, last_u, _CMP_LT_OQ),
                      _mm256_cmp_pd(gv, last_v, _CMP_LT_OQ)));
    if (_mm256_movemask_pd(inside) != 15) {
      for (std::size_t k = i; k < i + 4; ++k) outside(k);
      continue;
    }
    const __m128i iu = _mm256_cvttpd_epi32(gu), iv = _mm256_cvttpd_epi32(gv);
    const __m256d fu = _mm256_sub_pd(gu, _mm256_cvtepi32_pd(iu));
    const __m256d fv = _mm256_sub_pd(gv, _mm256_cvtepi32_pd(iv));
    const __m128i node = _mm_add_epi32(_mm_mullo_epi32(iv, gw), iu);
    const float* c0 = t.grid + 2 * static_cast<unsigned>(_mm_cvtsi128_si32(node));
    const float* c1 = t.grid + 2 * static_cast<unsigned>(_mm_extract_epi32(node, 1));
    const float* c2 = t.grid + 2 * static_cast<unsigned>(_mm_extract_epi32(node, 2));
    const float* c3 = t.grid + 2 * static_cast<unsigned>(_mm_extract_epi32(node, 3));
    // A cell's top (n00, n01) and bottom (n10, n11) rows, (dx, dy) each, two points per vector.
    const __m256 t01 =
        _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(c0)), _mm_loadu_ps(c1), 1);
    const __m256 t23 =
        _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(c2)), _mm_loadu_ps(c3), 1);
    const __m256 b01 = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(c0 + row)),
                                            _mm_loadu_ps(c1 + row), 1);
    const __m256 b23 = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(c2 + row)),
                                            _mm_loadu_ps(c3 + row), 1);
    // Weights' u, v, 1 - u, 1 - v for the four points, then per pair of points the lanes of
    // their rows: x01 = (1 - u, 1 - u, u, u) of point 0 and of point 1, ov01 = 1 - v and v01 = v
    // of point 0 four times and of point 1, so that x01 ov01 = (w00, w00, w01, w01) and x01 v01
    // = (w10, w10, w11, w11), each point's.
    const __m128 u4 = _mm256_cvtpd_ps(fu), v4 = _mm256_cvtpd_ps(fv);
    const __m128 ou4 = _mm_sub_ps(one, u4), ov4 = _mm_sub_ps(one, v4);
    const __m256 uu = _mm256_insertf128_ps(_mm256_castps128_ps256(ou4), u4, 1);
    const __m256 vv = _mm256_insertf128_ps(_mm256_castps128_ps256(ov4), v4, 1);
    const __m256 x01 = _mm256_permutevar8x32_ps(uu, _mm256_setr_epi32(0, 0, 4, 4, 1, 1, 5, 5));
    const __m256 x23 = _mm256_permutevar8x32_ps(uu, _mm256_setr_epi32(2, 2, 6, 6, 3, 3, 7, 7));
    const __m256 ov01 = _mm256_permutevar8x32_ps(vv, _mm256_setr_epi32(0, 0, 0, 0, 1, 1, 1, 1));
    const __m256 v01 = _mm256_permutevar8x32_ps(vv, _mm256_setr_epi32(4, 4, 4, 4, 5, 5, 5, 5));
    const __m256 ov23 = _mm256_permutevar8x32_ps(vv, _mm256_setr_epi32(2, 2, 2, 2, 3, 3, 3, 3));
    const __m256 v23 = _mm256_permutevar8x32_ps(vv, _mm256_setr_epi32(6, 6, 6, 6, 7, 7, 7, 7));
    // (w00 n00 + w10 n10) and (w01 n01 + w11 n11), X and Y, then their sum (the other half of
    // each point's four lanes swapped in: addition is commutative, so this is Weights' order).
    const __m256 p01 = _mm256_add_ps(_mm256_mul_ps(t01, _mm256_mul_ps(x01, ov01)),
                                     _mm256_mul_ps(b01, _mm256_mul_ps(x01, v01)));
    const __m256 p23 = _mm256_add_ps(_mm256_mul_ps(t23, _mm256_mul_ps(x23, ov23)),
                                     _mm256_mul_ps(b23, _mm256_mul_ps(x23, v23)));
    const __m256 s01 = _mm256_add_ps(p01, _mm256_permute_ps(p01, _MM_SHUFFLE(1, 0, 3, 2)));
    const __m256 s23 = _mm256_add_ps(p23, _mm256_permute_ps(p23, _MM_SHUFFLE(1, 0, 3, 2)));
    // The four X, then the four Y.
    const __m256 dxy =
        _mm256_permutevar8x32_ps(_mm256_shuffle_ps(s01, s23, _MM_SHUFFLE(1, 0, 1, 0)),
                                 _mm256_setr_epi32(0, 4, 2, 6, 1, 5, 3, 7));
    _mm256_storeu_pd(ux + i, _mm256_add_pd(mx, _mm256_cvtps_pd(_mm256_castps256_ps128(dxy))));
    _mm256_storeu_pd(uy + i, _mm256_add_pd(my, _mm256_cvtps_pd(_mm256_extractf128_ps(dxy, 1))));
  }
  return i;
}

const bool kHasAvx512Undistort = [] {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
}();

// AVX-512F has fused multiply-adds of its own (without the FMA extension): contraction off for
// the 512-bit undistortion, which must round as the per-point lookup does.
#define BLINKSPOT_AVX512_NO_FMA \
  __attribute__((target("avx512f,avx512dq"), optimize("fp-contract=off")))

// The rows (two nodes' (dx, dy)) of four cells `off` floats below the cells' top-left nodes.
BLINKSPOT_AVX512_NO_FMA __attribute__((always_inline)) inline __m512 cell_rows(const float* grid,
                                                                               const unsigned* node,
                                                                               std::size_t off) {
  auto row = [&](int k) __attribute__((always_inline)) {
    return _mm_loadu_ps(grid + 2 * static_cast<std::size_t>(node[k]) + off);
  };
  __m512 r = _mm512_castps128_ps512(row(0));
  r = _mm512_insertf32x4(r, row(1), 1);
  r = _mm512_insertf32x4(r, row(2), 2);
  return _mm512_insertf32x4(r, row(3), 3);
}

// Eight points per step, undistort_avx2()'s operations on 512-bit vectors (four points' rows
// per vector): bitwise the per-point lookup as well. In a loop over 253 points 0.59 against
// 0.72 us for the AVX2 groups, over 4,055 8.8 against 11.0 us. Returns the index after the last
// point done (the rest, fewer than eight, to undistort_avx2()).
template <class Outside>
BLINKSPOT_AVX512_NO_FMA std::size_t undistort_avx512(const TableView& t, std::size_t i,
                                                     std::size_t n, const double* x,
                                                     const double* y, double* ux, double* uy,
                                                     Outside& outside) {
  const __m512d inv = _mm512_set1_pd(t.inv), last_u = _mm512_set1_pd(t.last_u),
                last_v = _mm512_set1_pd(t.last_v), zero = _mm512_setzero_pd();
  const __m256i gw = _mm256_set1_epi32(t.gw);
  const __m256 one = _mm256_set1_ps(1.0f);
  const std::size_t row = 2 * static_cast<std::size_t>(t.gw);
  // (The maskz forms of the conversions and permutes: the plain intrinsics' undefined sources
  // draw GCC 12's -Wmaybe-uninitialized.)
  const __mmask8 all8 = 0xFF;
  const __mmask16 all16 = 0xFFFF;
  for (; i + 8 <= n; i += 8) {
    const __m512d mx = _mm512_loadu_pd(x + i), my = _mm512_loadu_pd(y + i);
    const __m512d gu = _mm512_mul_pd(mx, inv), gv = _mm512_mul_pd(my, inv);
    const __mmask8 inside =
        _mm512_cmp_pd_mask(gu, zero, _CMP_GE_OQ) & _mm512_cmp_pd_mask(gv, zero, _CMP_GE_OQ) &
        _mm512_cmp_pd_mask(gu, last_u, _CMP_LT_OQ) & _mm512_cmp_pd_mask(gv, last_v, _CMP_LT_OQ);
    if (inside != 0xFF) {
      for (std::size_t k = i; k < i + 8; ++k) outside(k);
      continue;
    }
    const __m256i iu = _mm512_maskz_cvttpd_epi32(all8, gu);
    const __m256i iv = _mm512_maskz_cvttpd_epi32(all8, gv);
    const __m512d fu = _mm512_sub_pd(gu, _mm512_maskz_cvtepi32_pd(all8, iu));
    const __m512d fv = _mm512_sub_pd(gv, _mm512_maskz_cvtepi32_pd(all8, iv));
    alignas(32) unsigned node[8];
    _mm256_store_si256(reinterpret_cast<__m256i*>(node),
                       _mm256_add_epi32(_mm256_mullo_epi32(iv, gw), iu));
    const __m512 t0 = cell_rows(t.grid, node, 0), t1 = cell_rows(t.grid, node + 4, 0);
    const __m512 b0 = cell_rows(t.grid, node, row), b1 = cell_rows(t.grid, node + 4, row);
    // As in undistort_avx2(), four points per vector: x0 ov0 = (w00, w00, w01, w01) and x0 v0 =
    // (w10, w10, w11, w11) of points 0-3, x1 ov1 and x1 v1 of points 4-7.
    const __m256 u8 = _mm512_maskz_cvtpd_ps(all8, fu), v8 = _mm512_maskz_cvtpd_ps(all8, fv);
    const __m256 ou8 = _mm256_sub_ps(one, u8), ov8 = _mm256_sub_ps(one, v8);
    const __m512 uu = _mm512_insertf32x8(_mm512_castps256_ps512(ou8), u8, 1);
    const __m512 vv = _mm512_insertf32x8(_mm512_castps256_ps512(ov8), v8, 1);
    const __m512i ix0 = _mm512_setr_epi32(0, 0, 8, 8, 1, 1, 9, 9, 2, 2, 10, 10, 3, 3, 11, 11);
    const __m512i ix1 = _mm512_setr_epi32(4, 4, 12, 12, 5, 5, 13, 13, 6, 6, 14, 14, 7, 7, 15, 15);
    const __m512i iov0 = _mm512_setr_epi32(0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3);
    const __m512i iov1 = _mm512_setr_epi32(4, 4, 4, 4, 5, 5, 5, 5, 6, 6, 6, 6, 7, 7, 7, 7);
    const __m512i eight = _mm512_set1_epi32(8);
    const __m512 x0 = _mm512_maskz_permutexvar_ps(all16, ix0, uu);
    const __m512 x1 = _mm512_maskz_permutexvar_ps(all16, ix1, uu);
    const __m512 ov0 = _mm512_maskz_permutexvar_ps(all16, iov0, vv);
    const __m512 v0 = _mm512_maskz_permutexvar_ps(all16, _mm512_add_epi32(iov0, eight), vv);
    const __m512 ov1 = _mm512_maskz_permutexvar_ps(all16, iov1, vv);
    const __m512 v1 = _mm512_maskz_permutexvar_ps(all16, _mm512_add_epi32(iov1, eight), vv);
    const __m512 p0 = _mm512_add_ps(_mm512_mul_ps(t0, _mm512_mul_ps(x0, ov0)),
                                    _mm512_mul_ps(b0, _mm512_mul_ps(x0, v0)));
    const __m512 p1 = _mm512_add_ps(_mm512_mul_ps(t1, _mm512_mul_ps(x1, ov1)),
                                    _mm512_mul_ps(b1, _mm512_mul_ps(x1, v1)));
    const __m512 s0 =
        _mm512_add_ps(p0, _mm512_maskz_permute_ps(all16, p0, _MM_SHUFFLE(1, 0, 3, 2)));
    const __m512 s1 =
        _mm512_add_ps(p1, _mm512_maskz_permute_ps(all16, p1, _MM_SHUFFLE(1, 0, 3, 2)));
    // (X, Y) in lanes 0 and 1 of each point's four: the eight X, then the eight Y.
    const __m512 dxy = _mm512_permutex2var_ps(
        s0, _mm512_setr_epi32(0, 4, 8, 12, 16, 20, 24, 28, 1, 5, 9, 13, 17, 21, 25, 29), s1);
    _mm512_storeu_pd(
        ux + i,
        _mm512_add_pd(mx, _mm512_maskz_cvtps_pd(all8, _mm512_maskz_extractf32x8_ps(all8, dxy, 0))));
    _mm512_storeu_pd(
        uy + i,
        _mm512_add_pd(my, _mm512_maskz_cvtps_pd(all8, _mm512_maskz_extractf32x8_ps(all8, dxy, 1))));
  }
  return i;
}
#endif

}  // namespace

cv::Point2d Triangulator::undistort_fast(cv::Point2d measured) const {
  if (!has_distortion_) return measured;
  const double gu = measured.x * grid_inv_, gv = measured.y * grid_inv_;
  if (!(grid_step_ > 0 && gu >= 0 && gv >= 0 && gu < grid_w_ - 1 && gv < grid_h_ - 1))
    return undistort(measured);
  const int iu = static_cast<int>(gu), iv = static_cast<int>(gv);
  const double fu = gu - iu, fv = gv - iv;
  const float* n00 = &grid_[static_cast<std::size_t>(2 * (iv * grid_w_ + iu))];
  const float* n10 = n00 + 2 * grid_w_;
  const Weights w(fu, fv);
  return {measured.x + w.apply(n00, n10, 0), measured.y + w.apply(n00, n10, 1)};
}

void Triangulator::undistort_fast(std::size_t n, const double* x, const double* y, double* ux,
                                  double* uy) const {
  if (!has_distortion_) {
    for (std::size_t i = 0; i < n; ++i) {
      ux[i] = x[i];
      uy[i] = y[i];
    }
    return;
  }
  const float* grid = grid_.data();
  const std::size_t row = static_cast<std::size_t>(2 * grid_w_);
  // The table's constants in locals: the stores to ux and uy (doubles) may alias the members,
  // which GCC would otherwise reload for every point.
  const bool has_grid = grid_step_ > 0;
  const double inv = grid_inv_;
  const int gw = grid_w_;
  const double last_u = grid_w_ - 1, last_v = grid_h_ - 1;
#if defined(__SSE2__)
  // A point's X in the low lane, Y in the high one throughout: (gu, gv), the bounds test, the
  // truncation to the cell (iu, iv) and (fu, fv) each one two-lane operation instead of two
  // scalar ones, the weights and products (Weights) four float lanes. Each lane rounds as the
  // scalar code below does (the products are the same pairs of factors, added in the same
  // order; float to double and int to double are exact), so the results are bitwise the same.
  const __m128d inv2 = _mm_set1_pd(inv), last2 = _mm_set_pd(last_v, last_u);
  const __m128d zero2 = _mm_setzero_pd();
  const __m128 one4 = _mm_set1_ps(1.0f);
  // A point's (mx, my) and (gu, gv), and whether it lies inside the table (both lanes).
  struct Lookup {
    __m128d m, g;
    bool inside;
  };
  auto locate = [&](std::size_t i) __attribute__((always_inline)) {
    Lookup p;
    p.m = _mm_set_pd(y[i], x[i]);
    p.g = _mm_mul_pd(p.m, inv2);  // (gu, gv)
    p.inside = has_grid &&
               _mm_movemask_pd(_mm_and_pd(_mm_cmpge_pd(p.g, zero2), _mm_cmplt_pd(p.g, last2))) == 3;
    return p;
  };
  // The iterated undistortion, where the table does not reach (also for NaN).
  auto iterate = [&](std::size_t i) {
    const cv::Point2d u = undistort({x[i], y[i]});
    ux[i] = u.x;
    uy[i] = u.y;
  };
  // The interpolation of points a and b (both inside), each operation applied to a and then to
  // b: two chains of dependent operations (the cell, the node loads, the four products added in
  // turn) interleaved in program order, so that one point's operations run while the other's
  // wait. One point is the same with b = a (its duplicate results discarded).
  auto interpolate = [&](const Lookup& a, const Lookup& b, std::size_t ia, std::size_t ib,
                         bool pair) __attribute__((always_inline)) {
    const __m128i cell_a = _mm_cvttpd_epi32(a.g), cell_b = _mm_cvttpd_epi32(b.g);  // (iu, iv)
    const __m128d fa = _mm_sub_pd(a.g, _mm_cvtepi32_pd(cell_a));                   // (fu, fv)
    const __m128d fb = _mm_sub_pd(b.g, _mm_cvtepi32_pd(cell_b));
    const float* na =
        grid + static_cast<std::size_t>(2 * (_mm_cvtsi128_si32(_mm_shuffle_epi32(cell_a, 1)) * gw +
                                             _mm_cvtsi128_si32(cell_a)));
    const float* nb =
        grid + static_cast<std::size_t>(2 * (_mm_cvtsi128_si32(_mm_shuffle_epi32(cell_b, 1)) * gw +
                                             _mm_cvtsi128_si32(cell_b)));
    // The weights and the four products in single precision (the nodes are floats): four
    // lanes, a node's X and Y and its neighbour's, per operation. (fu, fv) -> floats.
    const __m128 fa32 = _mm_cvtpd_ps(fa), fb32 = _mm_cvtpd_ps(fb);  // (fu, fv, 0, 0)
    const __m128 oma = _mm_sub_ps(one4, fa32),
                 omb = _mm_sub_ps(one4, fb32);  // (1 - fu, 1 - fv, ..)
    // (1 - fu, 1 - fu, fu, fu): the X weight of the left and right node, for X and Y
    const __m128 xa = _mm_shuffle_ps(_mm_unpacklo_ps(oma, fa32), _mm_unpacklo_ps(oma, fa32),
                                     _MM_SHUFFLE(1, 1, 0, 0));
    const __m128 xb = _mm_shuffle_ps(_mm_unpacklo_ps(omb, fb32), _mm_unpacklo_ps(omb, fb32),
                                     _MM_SHUFFLE(1, 1, 0, 0));
    const __m128 wta = _mm_mul_ps(xa, _mm_shuffle_ps(oma, oma, _MM_SHUFFLE(1, 1, 1, 1)));
    const __m128 wtb = _mm_mul_ps(xb, _mm_shuffle_ps(omb, omb, _MM_SHUFFLE(1, 1, 1, 1)));
    const __m128 wba = _mm_mul_ps(xa, _mm_shuffle_ps(fa32, fa32, _MM_SHUFFLE(1, 1, 1, 1)));
    const __m128 wbb = _mm_mul_ps(xb, _mm_shuffle_ps(fb32, fb32, _MM_SHUFFLE(1, 1, 1, 1)));
    // X in lanes 0 and 2, Y in 1 and 3: a node's (dx, dy) floats are adjacent, one row's two
    // nodes one load.
    const __m128 top_a = _mm_loadu_ps(na), top_b = _mm_loadu_ps(nb);
    const __m128 bottom_a = _mm_loadu_ps(na + row), bottom_b = _mm_loadu_ps(nb + row);
    // (w00 n00 + w10 n10) + (w01 n01 + w11 n11), then added to the measured position in double.
    const __m128 pa = _mm_add_ps(_mm_mul_ps(top_a, wta), _mm_mul_ps(bottom_a, wba));
    const __m128 pb = _mm_add_ps(_mm_mul_ps(top_b, wtb), _mm_mul_ps(bottom_b, wbb));
    const __m128d ra = _mm_add_pd(a.m, _mm_cvtps_pd(_mm_add_ps(pa, _mm_movehl_ps(pa, pa))));
    const __m128d rb = _mm_add_pd(b.m, _mm_cvtps_pd(_mm_add_ps(pb, _mm_movehl_ps(pb, pb))));
    ux[ia] = _mm_cvtsd_f64(ra);
    uy[ia] = _mm_cvtsd_f64(_mm_unpackhi_pd(ra, ra));
    if (pair) {
      ux[ib] = _mm_cvtsd_f64(rb);
      uy[ib] = _mm_cvtsd_f64(_mm_unpackhi_pd(rb, rb));
    }
  };
  auto one = [&](std::size_t i) __attribute__((always_inline)) {
    const Lookup p = locate(i);
    if (p.inside)
      interpolate(p, p, i, i, false);
    else
      iterate(i);
  };
  std::size_t i = 0;
#if defined(BLINKSPOT_X86_DISPATCH)
  if (kHasAvx2 && has_grid) {
    const TableView table{grid, inv, last_u, last_v, gw};
    if (kHasAvx512Undistort) i = undistort_avx512(table, i, n, x, y, ux, uy, one);
    i = undistort_avx2(table, i, n, x, y, ux, uy, one);
  }
#endif
  for (; i + 2 <= n; i += 2) {
    const Lookup a = locate(i), b = locate(i + 1);
    if (a.inside && b.inside) {
      interpolate(a, b, i, i + 1, true);
    } else {
      one(i);
      one(i + 1);
    }
  }
  if (i < n) one(i);
#else
  for (std::size_t i = 0; i < n; ++i) {
    const double mx = x[i], my = y[i];
    const double gu = mx * inv, gv = my * inv;
    if (!(has_grid && gu >= 0 && gv >= 0 && gu < last_u && gv < last_v)) {
      const cv::Point2d u = undistort({mx, my});
      ux[i] = u.x;
      uy[i] = u.y;
      continue;
    }
    const int iu = static_cast<int>(gu), iv = static_cast<int>(gv);
    const double fu = gu - iu, fv = gv - iv;
    const float* n00 = grid + static_cast<std::size_t>(2 * (iv * gw + iu));
    const float* n10 = n00 + row;
    const Weights w(fu, fv);
    ux[i] = mx + w.apply(n00, n10, 0);
    uy[i] = my + w.apply(n00, n10, 1);
  }
#endif
}

cv::Point2d Triangulator::distort(cv::Point2d ideal) const {
  if (!has_distortion_) return ideal;
  const double fx = k_(0, 0), fy = k_(1, 1), cx = k_(0, 2), cy = k_(1, 2), skew = k_(0, 1);
  const double k1 = dist_(0), k2 = dist_(1), p1 = dist_(2), p2 = dist_(3), k3 = dist_(4);
  const double y = (ideal.y - cy) / fy;
  const double x = (ideal.x - cx - skew * y) / fx;
  const double r2 = x * x + y * y;
  const double radial = 1.0 + ((k3 * r2 + k2) * r2 + k1) * r2;
  const double xd = x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
  const double yd = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
  return {fx * xd + skew * yd + cx, fy * yd + cy};
}

namespace {

cv::Point2d project(const cv::Matx34d& p, const cv::Vec3d& X) {
  const double w = p(2, 0) * X(0) + p(2, 1) * X(1) + p(2, 2) * X(2) + p(2, 3);
  return {(p(0, 0) * X(0) + p(0, 1) * X(1) + p(0, 2) * X(2) + p(0, 3)) / w,
          (p(1, 0) * X(0) + p(1, 1) * X(1) + p(1, 2) * X(2) + p(1, 3)) / w};
}

// |det A^T A| below this fraction of the diagonal's product: rays (nearly) parallel.
constexpr double kSingular = 1e-12;

}  // namespace

cv::Point2d Triangulator::project_camera(const cv::Vec3d& point) const {
  return project(pc_, point);
}
cv::Point2d Triangulator::project_projector(const cv::Vec3d& point) const {
  return project(pp_, point);
}

ProjectorRows Triangulator::prepare(cv::Point2d projector) const {
  ProjectorRows r{};
  const double uv[2] = {projector.x, projector.y};
  for (int row = 0; row < 2; ++row) {
    for (int j = 0; j < 3; ++j) r.a[row][j] = uv[row] * pp_(2, j) - pp_(row, j);
    r.b[row] = pp_(row, 3) - uv[row] * pp_(2, 3);
  }
  int n = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j) r.ata[n++] = r.a[0][i] * r.a[0][j] + r.a[1][i] * r.a[1][j];
  for (int i = 0; i < 3; ++i) r.atb[i] = r.a[0][i] * r.b[0] + r.a[1][i] * r.b[1];
  return r;
}

bool Triangulator::triangulate(cv::Point2d camera, cv::Point2d projector, cv::Vec3d& point,
                               double& residual) const {
  return triangulate(camera, prepare(projector), point, residual);
}

bool Triangulator::triangulate(cv::Point2d camera, const ProjectorRows& pr, cv::Vec3d& point,
                               double& residual) const {
  // Eq. 3.8-3.9 with H eliminated: u (P row 3) - (P row 1) = 0 and v (P row 3) - (P row 2) = 0
  // for each device, four equations A [x y z]^T = b in three unknowns, solved through the
  // normal equations (A^T A is 3x3 and well conditioned for a camera-projector baseline).
  using Eigen::Vector3d;
  const Vector3d p1(pc_(0, 0), pc_(0, 1), pc_(0, 2)), p2(pc_(1, 0), pc_(1, 1), pc_(1, 2)),
      p3(pc_(2, 0), pc_(2, 1), pc_(2, 2));
  const Vector3d a1 = camera.x * p3 - p1, a2 = camera.y * p3 - p2;
  const double b1 = pc_(0, 3) - camera.x * pc_(2, 3), b2 = pc_(1, 3) - camera.y * pc_(2, 3);
  const Vector3d q1(pr.a[0][0], pr.a[0][1], pr.a[0][2]), q2(pr.a[1][0], pr.a[1][1], pr.a[1][2]);
  Eigen::Matrix3d ata;
  ata << pr.ata[0], pr.ata[1], pr.ata[2], pr.ata[1], pr.ata[3], pr.ata[4], pr.ata[2], pr.ata[4],
      pr.ata[5];
  ata.noalias() += a1 * a1.transpose() + a2 * a2.transpose();
  const Vector3d atb = Vector3d(pr.atb[0], pr.atb[1], pr.atb[2]) + b1 * a1 + b2 * a2;
  // Cofactors of the symmetric A^T A: one division for the solve.
  const double c00 = ata(1, 1) * ata(2, 2) - ata(1, 2) * ata(1, 2);
  const double c01 = ata(0, 2) * ata(1, 2) - ata(0, 1) * ata(2, 2);
  const double c02 = ata(0, 1) * ata(1, 2) - ata(0, 2) * ata(1, 1);
  const double c11 = ata(0, 0) * ata(2, 2) - ata(0, 2) * ata(0, 2);
  const double c12 = ata(0, 1) * ata(0, 2) - ata(0, 0) * ata(1, 2);
  const double c22 = ata(0, 0) * ata(1, 1) - ata(0, 1) * ata(0, 1);
  const double det = ata(0, 0) * c00 + ata(0, 1) * c01 + ata(0, 2) * c02;
  // Parallel rays (or garbage input) leave A^T A singular: no point. (For a symmetric positive
  // semi-definite matrix det <= a00 a11 a22, with equality for a diagonal one.)
  if (!(std::fabs(det) > kSingular * ata(0, 0) * ata(1, 1) * ata(2, 2))) return false;
  Eigen::Matrix3d adj;
  adj << c00, c01, c02, c01, c11, c12, c02, c12, c22;
  const Vector3d x = adj * atb * (1.0 / det);
  if (!x.allFinite()) return false;
  point = cv::Vec3d(x(0), x(1), x(2));
  // Each row's residual is its device's depth times that coordinate's reprojection error.
  const double wc = p3.dot(x) + pc_(2, 3);
  const double wp = pp_(2, 0) * x(0) + pp_(2, 1) * x(1) + pp_(2, 2) * x(2) + pp_(2, 3);
  const double e1 = a1.dot(x) - b1, e2 = a2.dot(x) - b2;
  const double e3 = q1.dot(x) - pr.b[0], e4 = q2.dot(x) - pr.b[1];
  const double inv = 1.0 / (wc * wp), iwc = wp * inv, iwp = wc * inv;
  residual = std::sqrt(((e1 * e1 + e2 * e2) * iwc * iwc + (e3 * e3 + e4 * e4) * iwp * iwp) / 4.0);
  return std::isfinite(residual);
}

namespace {

// The lane types' operations inlined whatever the optimization level: at -O0 a call from the
// AVX or AVX-512 copy of the batch into one compiled for the default target passed the 32- or
// 64-byte vectors by a different convention (the test crashed in a -O0 build, before these
// too), and the AVX-512 type's builtins need the caller's target.
#if defined(__GNUC__)
#define BLINKSPOT_ALWAYS_INLINE __attribute__((always_inline)) inline
#else
#define BLINKSPOT_ALWAYS_INLINE inline
#endif

#if defined(__SSE2__)
// Two doubles in one SSE2 register (every x86-64 CPU has SSE2): the batch kernel below runs on
// these two lanes at a time. Each operation rounds exactly as its scalar counterpart does.
struct Lanes2 {
  __m128d v;
};
BLINKSPOT_ALWAYS_INLINE Lanes2 operator+(Lanes2 a, Lanes2 b) { return {_mm_add_pd(a.v, b.v)}; }
BLINKSPOT_ALWAYS_INLINE Lanes2 operator-(Lanes2 a, Lanes2 b) { return {_mm_sub_pd(a.v, b.v)}; }
BLINKSPOT_ALWAYS_INLINE Lanes2 operator*(Lanes2 a, Lanes2 b) { return {_mm_mul_pd(a.v, b.v)}; }
BLINKSPOT_ALWAYS_INLINE Lanes2 operator/(Lanes2 a, Lanes2 b) { return {_mm_div_pd(a.v, b.v)}; }
BLINKSPOT_ALWAYS_INLINE Lanes2 lanes_sqrt(Lanes2 a) { return {_mm_sqrt_pd(a.v)}; }
BLINKSPOT_ALWAYS_INLINE Lanes2 splat(double x, Lanes2) { return {_mm_set1_pd(x)}; }
// Lane masks: all ones where the condition holds.
BLINKSPOT_ALWAYS_INLINE Lanes2 regular_mask(Lanes2 det, Lanes2 bound) {
  const __m128d abs_mask = _mm_castsi128_pd(_mm_set1_epi64x(0x7FFFFFFFFFFFFFFF));
  return {_mm_cmpgt_pd(_mm_and_pd(det.v, abs_mask), bound.v)};
}
BLINKSPOT_ALWAYS_INLINE Lanes2 finite_mask(Lanes2 x) {
  return {_mm_cmpeq_pd(_mm_sub_pd(x.v, x.v), _mm_setzero_pd())};
}
BLINKSPOT_ALWAYS_INLINE Lanes2 operator&(Lanes2 a, Lanes2 b) { return {_mm_and_pd(a.v, b.v)}; }
#endif

#if defined(__SSE2__) && defined(__GNUC__) && !defined(__clang__)
#define BLINKSPOT_LANES4 1
// Four doubles in one GCC vector: in the AVX copy of the batch below one 256-bit register and
// instruction per operation (half the instructions of two SSE2 pairs), in the SSE2 copy two
// 128-bit ones. Every lane is rounded as its scalar counterpart is (no FMA is enabled).
typedef double Doubles4 __attribute__((vector_size(32)));
typedef long long Mask4 __attribute__((vector_size(32)));
struct Lanes4 {
  Doubles4 v;
};
struct Lanes4Mask {
  Mask4 v;
};
BLINKSPOT_ALWAYS_INLINE Lanes4 operator+(Lanes4 a, Lanes4 b) { return {a.v + b.v}; }
BLINKSPOT_ALWAYS_INLINE Lanes4 operator-(Lanes4 a, Lanes4 b) { return {a.v - b.v}; }
BLINKSPOT_ALWAYS_INLINE Lanes4 operator*(Lanes4 a, Lanes4 b) { return {a.v * b.v}; }
BLINKSPOT_ALWAYS_INLINE Lanes4 operator/(Lanes4 a, Lanes4 b) { return {a.v / b.v}; }
BLINKSPOT_ALWAYS_INLINE Lanes4 splat(double x, Lanes4) { return {Doubles4{x, x, x, x}}; }
// The square root two lanes at a time (SSE2's, exactly rounded as std::sqrt is).
BLINKSPOT_ALWAYS_INLINE Lanes4 lanes_sqrt(Lanes4 a) {
  const __m128d lo = _mm_sqrt_pd(_mm_set_pd(a.v[1], a.v[0]));
  const __m128d hi = _mm_sqrt_pd(_mm_set_pd(a.v[3], a.v[2]));
  return {Doubles4{_mm_cvtsd_f64(lo), _mm_cvtsd_f64(_mm_unpackhi_pd(lo, lo)), _mm_cvtsd_f64(hi),
                   _mm_cvtsd_f64(_mm_unpackhi_pd(hi, hi))}};
}
BLINKSPOT_ALWAYS_INLINE Lanes4Mask regular_mask(Lanes4 det, Lanes4 bound) {
  const Mask4 abs_bits = {0x7FFFFFFFFFFFFFFF, 0x7FFFFFFFFFFFFFFF, 0x7FFFFFFFFFFFFFFF,
                          0x7FFFFFFFFFFFFFFF};
  return {reinterpret_cast<Doubles4>(reinterpret_cast<Mask4>(det.v) & abs_bits) > bound.v};
}
BLINKSPOT_ALWAYS_INLINE Lanes4Mask finite_mask(Lanes4 x) {
  return {(x.v - x.v) == Doubles4{0, 0, 0, 0}};
}
BLINKSPOT_ALWAYS_INLINE Lanes4Mask operator&(Lanes4Mask a, Lanes4Mask b) { return {a.v & b.v}; }
// The mask's lanes as bits 0-3 (each lane is all ones or all zeros, so its sign bit says which).
BLINKSPOT_ALWAYS_INLINE int mask_bits(Lanes4Mask m) {
  const __m128d lo = _mm_castsi128_pd(_mm_set_epi64x(m.v[1], m.v[0]));
  const __m128d hi = _mm_castsi128_pd(_mm_set_epi64x(m.v[3], m.v[2]));
  return _mm_movemask_pd(lo) | (_mm_movemask_pd(hi) << 2);
}

// Two groups of four lanes side by side, each operation applied to the first group and then to
// the second: the kernel's one long chain of dependent operations (two divisions, a square root)
// is then two chains interleaved in program order, so that the processor runs one group's
// operations while the other's wait on a division. (In one group per step, the next group's
// work only started when the reorder window had room for it behind the whole chain.) Each lane
// is still rounded as its scalar counterpart is.
template <class L>
struct Interleaved {
  L a, b;
};
// Eight doubles in one GCC vector, for the AVX-512 copy of the batch (triangulate_batch_avx512)
// only, where every operation is one 512-bit instruction.
typedef double Doubles8 __attribute__((vector_size(64)));
typedef long long Mask8 __attribute__((vector_size(64)));
struct Lanes8w {
  Doubles8 v;
};
// The lanes' bits, as AVX-512 comparisons give them.
struct Lanes8wMask {
  __mmask8 m;
};
// (Passed and returned only within always-inlined code, up to the AVX-512 batch below: GCC's
// -Wpsabi note on the ABI of 64-byte vector arguments outside AVX-512 code does not apply, and
// host/CMakeLists.txt turns it off for this file.)
BLINKSPOT_ALWAYS_INLINE Lanes8w operator+(Lanes8w a, Lanes8w b) { return {a.v + b.v}; }
BLINKSPOT_ALWAYS_INLINE Lanes8w operator-(Lanes8w a, Lanes8w b) { return {a.v - b.v}; }
BLINKSPOT_ALWAYS_INLINE Lanes8w operator*(Lanes8w a, Lanes8w b) { return {a.v * b.v}; }
BLINKSPOT_ALWAYS_INLINE Lanes8w operator/(Lanes8w a, Lanes8w b) { return {a.v / b.v}; }
BLINKSPOT_ALWAYS_INLINE Lanes8w splat(double x, Lanes8w) {
  return {Doubles8{x, x, x, x, x, x, x, x}};
}
// The square root and the comparisons by GCC's builtins, not the intrinsics: an intrinsic needs
// the AVX-512 target on the function that calls it, and these are inlined into the
// lane-type-generic kernel (whose own target is the default), which is only ever inlined into
// the AVX-512 batch. (Generic vector comparisons of 64-byte vectors became one scalar compare
// per lane there.)
BLINKSPOT_ALWAYS_INLINE Lanes8w lanes_sqrt(Lanes8w a) {
  return {
      __builtin_ia32_sqrtpd512_mask(a.v, a.v, static_cast<__mmask8>(-1), _MM_FROUND_CUR_DIRECTION)};
}
BLINKSPOT_ALWAYS_INLINE Lanes8wMask regular_mask(Lanes8w det, Lanes8w bound) {
  const long long abs_bits = 0x7FFFFFFFFFFFFFFF;
  const Mask8 abs8 = {abs_bits, abs_bits, abs_bits, abs_bits,
                      abs_bits, abs_bits, abs_bits, abs_bits};
  const Doubles8 magnitude = reinterpret_cast<Doubles8>(reinterpret_cast<Mask8>(det.v) & abs8);
  return {__builtin_ia32_cmppd512_mask(magnitude, bound.v, _CMP_GT_OQ, static_cast<__mmask8>(-1),
                                       _MM_FROUND_CUR_DIRECTION)};
}
BLINKSPOT_ALWAYS_INLINE Lanes8wMask finite_mask(Lanes8w x) {
  return {__builtin_ia32_cmppd512_mask(x.v - x.v, Doubles8{}, _CMP_EQ_OQ, static_cast<__mmask8>(-1),
                                       _MM_FROUND_CUR_DIRECTION)};
}
BLINKSPOT_ALWAYS_INLINE Lanes8wMask operator&(Lanes8wMask a, Lanes8wMask b) {
  return {static_cast<__mmask8>(a.m & b.m)};
}

using Lanes8 = Interleaved<Lanes4>;
using Lanes8Mask = Interleaved<Lanes4Mask>;
BLINKSPOT_ALWAYS_INLINE Lanes8 operator+(Lanes8 x, Lanes8 y) { return {x.a + y.a, x.b + y.b}; }
BLINKSPOT_ALWAYS_INLINE Lanes8 operator-(Lanes8 x, Lanes8 y) { return {x.a - y.a, x.b - y.b}; }
BLINKSPOT_ALWAYS_INLINE Lanes8 operator*(Lanes8 x, Lanes8 y) { return {x.a * y.a, x.b * y.b}; }
BLINKSPOT_ALWAYS_INLINE Lanes8 operator/(Lanes8 x, Lanes8 y) { return {x.a / y.a, x.b / y.b}; }
BLINKSPOT_ALWAYS_INLINE Lanes8 splat(double x, Lanes8) {
  return {splat(x, Lanes4{}), splat(x, Lanes4{})};
}
BLINKSPOT_ALWAYS_INLINE Lanes8 lanes_sqrt(Lanes8 x) { return {lanes_sqrt(x.a), lanes_sqrt(x.b)}; }
BLINKSPOT_ALWAYS_INLINE Lanes8Mask regular_mask(Lanes8 det, Lanes8 bound) {
  return {regular_mask(det.a, bound.a), regular_mask(det.b, bound.b)};
}
BLINKSPOT_ALWAYS_INLINE Lanes8Mask finite_mask(Lanes8 x) {
  return {finite_mask(x.a), finite_mask(x.b)};
}
BLINKSPOT_ALWAYS_INLINE Lanes8Mask operator&(Lanes8Mask x, Lanes8Mask y) {
  return {x.a & y.a, x.b & y.b};
}

// Four 0/1 bytes per 4-bit mask, in memory order (lane 0 first).
constexpr std::uint8_t kOkBytes[16][4] = {{0, 0, 0, 0}, {1, 0, 0, 0}, {0, 1, 0, 0}, {1, 1, 0, 0},
                                          {0, 0, 1, 0}, {1, 0, 1, 0}, {0, 1, 1, 0}, {1, 1, 1, 0},
                                          {0, 0, 0, 1}, {1, 0, 0, 1}, {0, 1, 0, 1}, {1, 1, 0, 1},
                                          {0, 0, 1, 1}, {1, 0, 1, 1}, {0, 1, 1, 1}, {1, 1, 1, 1}};
#endif

BLINKSPOT_ALWAYS_INLINE double lanes_sqrt(double a) { return std::sqrt(a); }
BLINKSPOT_ALWAYS_INLINE double splat(double x, double) { return x; }
// The one-lane masks are 0 / 1 integers, not bool: triangulate_lanes combines every lane type's
// masks with a branch-free `&`, which on bool operands clang's -Wbitwise-instead-of-logical
// rejects.
BLINKSPOT_ALWAYS_INLINE unsigned regular_mask(double det, double bound) {
  return std::fabs(det) > bound;
}
// x - x is 0 only for finite x (the per-point version's allFinite and isfinite).
BLINKSPOT_ALWAYS_INLINE unsigned finite_mask(double x) { return (x - x) == 0.0; }

// The batch kernel solves the per-point triangulate()'s least squares in the camera's own
// projective coordinates Y = M_c X + p_c (M_c, p_c: the left 3 x 3 block and last column of
// P_c), in which P_c is [I | 0] and the camera's two equations u Y_2 - Y_0 = 0 and
// v Y_2 - Y_1 = 0 have the constant rows (-1, 0, u) and (0, -1, v) and zero right-hand sides.
// An invertible affine change of the unknowns leaves every equation's value at a given 3D point
// unchanged, so the minimizer is the same point; only the rounding differs from the per-point
// version (tested: within 1e-9 mm and px). The camera's share of the normal equations is then
// five additions instead of 16 products and 12 sums of the camera's rows, its residual terms
// two products, and X = M_c^-1 (Y - p_c) costs nine multiply-adds. The projector matrix in
// these coordinates and the way back are worked out once, in the constructor.
// The entries of P_p M_c^-1 | (p_p - P_p M_c^-1 p_c) and M_c^-1 | -M_c^-1 p_c (row-major, 12
// each) and the kernel's constants, broadcast to the lane type once per batch rather than once
// per point.
template <class T>
struct KernelConstants {
  T q[12], back[12];
  T singular, one, quarter;
  KernelConstants(const cv::Matx34d& proj_in_camera, const cv::Matx34d& camera_to_world) {
    const T lane{};
    for (int i = 0; i < 12; ++i) {
      q[i] = splat(proj_in_camera.val[i], lane);
      back[i] = splat(camera_to_world.val[i], lane);
    }
    singular = splat(kSingular, lane);
    one = splat(1.0, lane);
    quarter = splat(0.25, lane);
  }
};

// One lane type T (double, or two, four or eight lanes): the point (x0, x1, x2) and its
// residual from the ideal camera pixel (u, v) and the projector pixel (s, t). Returns the
// success mask (regular normal equations, finite point and residual). Always inlined: as a call
// (GCC's choice for a body this long) it passed and returned every lane through memory, and it
// would run as SSE2 code inside the AVX copy of the batch.
template <class T>
BLINKSPOT_ALWAYS_INLINE auto triangulate_lanes(const KernelConstants<T>& k, T u, T v, T s, T t,
                                               T& x0, T& x1, T& x2, T& res) {
  auto q = [&](int row, int col) __attribute__((always_inline)) { return k.q[4 * row + col]; };
  auto back = [&](int row, int col) __attribute__((always_inline)) {
    return k.back[4 * row + col];
  };
  // Projector rows (prepare()'s, in camera coordinates).
  const T c0 = s * q(2, 0) - q(0, 0), c1 = s * q(2, 1) - q(0, 1), c2 = s * q(2, 2) - q(0, 2);
  const T d0 = t * q(2, 0) - q(1, 0), d1 = t * q(2, 1) - q(1, 1), d2 = t * q(2, 2) - q(1, 2);
  const T bc = q(0, 3) - s * q(2, 3), bd = q(1, 3) - t * q(2, 3);
  // Normal equations: the projector's share, plus the camera's rows (-1, 0, u), (0, -1, v).
  const T m00 = (c0 * c0 + d0 * d0) + k.one;
  const T m01 = c0 * c1 + d0 * d1;
  const T m02 = (c0 * c2 + d0 * d2) - u;
  const T m11 = (c1 * c1 + d1 * d1) + k.one;
  const T m12 = (c1 * c2 + d1 * d2) - v;
  const T m22 = (c2 * c2 + d2 * d2) + (u * u + v * v);
  const T r0 = c0 * bc + d0 * bd;
  const T r1 = c1 * bc + d1 * bd;
  const T r2 = c2 * bc + d2 * bd;
  const T k00 = m11 * m22 - m12 * m12;
  const T k01 = m02 * m12 - m01 * m22;
  const T k02 = m01 * m12 - m02 * m11;
  const T k11 = m00 * m22 - m02 * m02;
  const T k12 = m01 * m02 - m00 * m12;
  const T k22 = m00 * m11 - m01 * m01;
  const T det = m00 * k00 + m01 * k01 + m02 * k02;
  const auto regular = regular_mask(det, k.singular * m00 * m11 * m22);
  const T inv_det = k.one / det;
  const T y0 = (k00 * r0 + k01 * r1 + k02 * r2) * inv_det;
  const T y1 = (k01 * r0 + k11 * r1 + k12 * r2) * inv_det;
  const T y2 = (k02 * r0 + k12 * r1 + k22 * r2) * inv_det;
  // Each row's residual is its device's depth times that coordinate's reprojection error; the
  // camera's depth is Y_2.
  // The projector's rows as s W_2 - W_0 and t W_2 - W_1 with W = P_p [X; 1] (the same values
  // as c . Y - bc and d . Y - bd): two more operations than the rows' dot products, but the rows
  // are then dead after the normal equations, which leaves fewer values to spill in the two
  // groups of four lanes.
  const T wp = (q(2, 0) * y0 + q(2, 1) * y1 + q(2, 2) * y2) + q(2, 3);
  const T w0 = (q(0, 0) * y0 + q(0, 1) * y1 + q(0, 2) * y2) + q(0, 3);
  const T w1 = (q(1, 0) * y0 + q(1, 1) * y1 + q(1, 2) * y2) + q(1, 3);
  const T f1 = u * y2 - y0, f2 = v * y2 - y1;
  const T f3 = s * wp - w0, f4 = t * wp - w1;
  const T inv = k.one / (y2 * wp), iwc = wp * inv, iwp = y2 * inv;
  res = lanes_sqrt(((f1 * f1 + f2 * f2) * iwc * iwc + (f3 * f3 + f4 * f4) * iwp * iwp) * k.quarter);
  x0 = (back(0, 0) * y0 + back(0, 1) * y1 + back(0, 2) * y2) + back(0, 3);
  x1 = (back(1, 0) * y0 + back(1, 1) * y1 + back(1, 2) * y2) + back(1, 3);
  x2 = (back(2, 0) * y0 + back(2, 1) * y1 + back(2, 2) * y2) + back(2, 3);
  return regular & finite_mask(x0) & finite_mask(x1) & finite_mask(x2) & finite_mask(res);
}

// The batch solve over n points. Compiled three times, for plain SSE2, for AVX and for AVX with
// FMA, and the best copy the CPU has chosen at load time: with AVX the four-lane vectors are
// single 256-bit registers, and the two-lane code uses the three-operand (VEX) forms, which drop
// the register copies SSE2's two-operand forms need in this long chain of operations on many
// live values; with FMA GCC fuses each product with the sum or difference it feeds (about half
// of the kernel's operations), which rounds once instead of twice (the copies' results differ in
// the last bits; tested against the per-point version with a tolerance).
#if defined(__SSE2__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("fma", "avx", "default")))
#endif
void triangulate_batch(const cv::Matx34d& proj_in_camera, const cv::Matx34d& camera_to_world,
                       std::size_t n,
                       const double* cam_x, const double* cam_y, const double* proj_x,
                       const double* proj_y, double* px, double* py, double* pz,
                       double* residual, std::uint8_t* ok) {
  std::size_t i = 0;
#if defined(__SSE2__)
  const KernelConstants<Lanes2> k2(proj_in_camera, camera_to_world);
  auto pair = [&](std::size_t j) __attribute__((always_inline)) {
    Lanes2 x0, x1, x2, res;
    const Lanes2 good = triangulate_lanes(
        k2, Lanes2{_mm_loadu_pd(cam_x + j)}, Lanes2{_mm_loadu_pd(cam_y + j)},
        Lanes2{_mm_loadu_pd(proj_x + j)}, Lanes2{_mm_loadu_pd(proj_y + j)}, x0, x1, x2, res);
    _mm_storeu_pd(px + j, x0.v);
    _mm_storeu_pd(py + j, x1.v);
    _mm_storeu_pd(pz + j, x2.v);
    _mm_storeu_pd(residual + j, res.v);
    const int mask = _mm_movemask_pd(good.v);
    ok[j] = static_cast<std::uint8_t>(mask & 1);
    ok[j + 1] = static_cast<std::uint8_t>((mask >> 1) & 1);
  };
#if defined(BLINKSPOT_LANES4)
  // Four points per step (the solve is one long chain of dependent operations, two divisions
  // and a square root, which the other lanes' work fills).
  const KernelConstants<Lanes4> k4(proj_in_camera, camera_to_world);
  auto load4 = [](const double* p) __attribute__((always_inline)) {
    return Lanes4{Doubles4{p[0], p[1], p[2], p[3]}};
  };
  // Whole-vector stores (unaligned), and the four success bytes from the mask's sign bits as
  // one 32-bit store: element by element, GCC extracted every lane and tested every mask word.
  auto store4 = [&](std::size_t j, Lanes4 x0, Lanes4 x1, Lanes4 x2, Lanes4 res, Lanes4Mask good)
      __attribute__((always_inline)) {
    std::memcpy(px + j, &x0.v, sizeof x0.v);
    std::memcpy(py + j, &x1.v, sizeof x1.v);
    std::memcpy(pz + j, &x2.v, sizeof x2.v);
    std::memcpy(residual + j, &res.v, sizeof res.v);
    std::memcpy(ok + j, &kOkBytes[mask_bits(good)], 4);
  };
  // Eight points per step, two groups of four interleaved (Lanes8).
  const KernelConstants<Lanes8> k8(proj_in_camera, camera_to_world);
  auto load8 = [&](const double* p) __attribute__((always_inline)) {
    return Lanes8{load4(p), load4(p + 4)};
  };
  for (; i + 8 <= n; i += 8) {
    Lanes8 x0, x1, x2, res;
    const Lanes8Mask good =
        triangulate_lanes(k8, load8(cam_x + i), load8(cam_y + i), load8(proj_x + i),
                          load8(proj_y + i), x0, x1, x2, res);
    store4(i, x0.a, x1.a, x2.a, res.a, good.a);
    store4(i + 4, x0.b, x1.b, x2.b, res.b, good.b);
  }
  for (; i + 4 <= n; i += 4) {
    Lanes4 x0, x1, x2, res;
    const Lanes4Mask good =
        triangulate_lanes(k4, load4(cam_x + i), load4(cam_y + i), load4(proj_x + i),
                          load4(proj_y + i), x0, x1, x2, res);
    store4(i, x0, x1, x2, res, good);
  }
#else
  // Two independent pairs per step: the solve is one long chain of dependent operations
  // (two divisions, a square root), which the second pair's work fills.
  for (; i + 4 <= n; i += 4) {
    pair(i);
    pair(i + 2);
  }
#endif
  for (; i + 2 <= n; i += 2) pair(i);
#endif
  const KernelConstants<double> k1(proj_in_camera, camera_to_world);
  for (; i < n; ++i) {
    const bool good = triangulate_lanes(k1, cam_x[i], cam_y[i], proj_x[i], proj_y[i], px[i], py[i],
                                        pz[i], residual[i]);
    ok[i] = static_cast<std::uint8_t>(good);
  }
}

#if defined(BLINKSPOT_LANES4)
const bool kHasAvx512 = [] {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
         __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl");
}();

// The batch as triangulate_batch's FMA copy computes it, eight points per 512-bit vector, the
// last group with masked loads and stores (the lanes beyond n compute on zeros and are never
// stored). Same source expressions, so GCC fuses the same products: the results are bitwise the
// FMA copy's. One group per step: two interleaved (as Lanes8 does with four lanes) spilled more
// of the 32 registers and ran no faster (in a loop over 253 points, 1.19-1.21 us against
// 1.18-1.20; 4,055 points: 17.8-18.2 against 17.3-17.5 us).
#define BLINKSPOT_AVX512 __attribute__((target("avx512f,avx512dq,avx512bw,avx512vl,avx2,fma")))
// (Helpers with the batch's target, not lambdas: a lambda does not inherit it.)
BLINKSPOT_AVX512 BLINKSPOT_ALWAYS_INLINE Lanes8w load8(const double* p, __mmask8 lanes) {
  return Lanes8w{static_cast<Doubles8>(_mm512_maskz_loadu_pd(lanes, p))};
}
struct Outputs {
  double *px, *py, *pz, *residual;
  std::uint8_t* ok;
};
BLINKSPOT_AVX512 BLINKSPOT_ALWAYS_INLINE void store8(const Outputs& out, std::size_t j,
                                                     __mmask8 lanes, Lanes8w x0, Lanes8w x1,
                                                     Lanes8w x2, Lanes8w res, Lanes8wMask good) {
  _mm512_mask_storeu_pd(out.px + j, lanes, x0.v);
  _mm512_mask_storeu_pd(out.py + j, lanes, x1.v);
  _mm512_mask_storeu_pd(out.pz + j, lanes, x2.v);
  _mm512_mask_storeu_pd(out.residual + j, lanes, res.v);
  _mm_mask_storeu_epi8(out.ok + j, lanes, _mm_maskz_set1_epi8(good.m, 1));
}
BLINKSPOT_AVX512 void triangulate_batch_avx512(const cv::Matx34d& proj_in_camera,
                                               const cv::Matx34d& camera_to_world, std::size_t n,
                                               const double* cam_x, const double* cam_y,
                                               const double* proj_x, const double* proj_y,
                                               const Outputs& out) {
  const KernelConstants<Lanes8w> k8(proj_in_camera, camera_to_world);
  std::size_t i = 0;
  // An odd last point alone in double, as triangulate_batch does: GCC fuses that copy's scalar
  // expressions slightly differently from its vector ones, and this keeps the results bitwise.
  const std::size_t even = n & ~std::size_t(1);
  for (; i < even; i += 8) {
    const __mmask8 lanes =
        even - i >= 8 ? __mmask8(0xFF) : static_cast<__mmask8>((1u << (even - i)) - 1);
    Lanes8w x0, x1, x2, res;
    const auto good =
        triangulate_lanes(k8, load8(cam_x + i, lanes), load8(cam_y + i, lanes),
                          load8(proj_x + i, lanes), load8(proj_y + i, lanes), x0, x1, x2, res);
    store8(out, i, lanes, x0, x1, x2, res, good);
  }
  if (even < n) {
    const KernelConstants<double> k1(proj_in_camera, camera_to_world);
    const std::size_t j = even;
    out.ok[j] = static_cast<std::uint8_t>(triangulate_lanes(k1, cam_x[j], cam_y[j], proj_x[j],
                                                            proj_y[j], out.px[j], out.py[j],
                                                            out.pz[j], out.residual[j]));
  }
}
#endif

}  // namespace

void Triangulator::triangulate(std::size_t n, const double* cam_x, const double* cam_y,
                               const double* proj_x, const double* proj_y, double* px, double* py,
                               double* pz, double* residual, std::uint8_t* ok) const {
#if defined(BLINKSPOT_LANES4)
  if (kHasAvx512) {
    triangulate_batch_avx512(proj_in_camera_, camera_to_world_, n, cam_x, cam_y, proj_x, proj_y,
                             {px, py, pz, residual, ok});
    return;
  }
#endif
  triangulate_batch(proj_in_camera_, camera_to_world_, n, cam_x, cam_y, proj_x, proj_y, px, py, pz,
                    residual, ok);
}

}  // namespace blinkspot::host
