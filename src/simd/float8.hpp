#pragma once
// Eight float lanes. The only file that touches intrinsics, chosen by SPHEREGUARD_SIMD_ISA
// (simd/isa.hpp): AVX2 + FMA; AVX-512VL, the same 256-bit lanes with the compares and blends in
// mask registers; otherwise (the scalar kernels and every file outside them) plain loops with the
// same meaning.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "simd/isa.hpp"

#if SPHEREGUARD_SIMD_ISA >= 1
#include <immintrin.h>
#endif

namespace sphereguard::simd {
inline namespace SPHEREGUARD_ISA_NS {

#if SPHEREGUARD_SIMD_ISA >= 1

struct Float8 {
  __m256 v;
};
struct Int8 {
  __m256i v;
};

inline Float8 load(const float* p) {
  return {_mm256_load_ps(p)};
}
inline Float8 loadu(const float* p) {
  return {_mm256_loadu_ps(p)};
}
inline Float8 min(Float8 a, Float8 b) {
  return {_mm256_min_ps(a.v, b.v)};
}
/// The smallest lane, in every lane.
inline Float8 hmin(Float8 a) {
  __m256 m = _mm256_min_ps(a.v, _mm256_permute2f128_ps(a.v, a.v, 1));
  m = _mm256_min_ps(m, _mm256_shuffle_ps(m, m, _MM_SHUFFLE(1, 0, 3, 2)));
  m = _mm256_min_ps(m, _mm256_shuffle_ps(m, m, _MM_SHUFFLE(2, 3, 0, 1)));
  return {m};
}
inline float first(Float8 a) {
  return _mm256_cvtss_f32(a.v);
}
/// Bit l set where a[l] == b[l].
inline int equal_mask(Float8 a, Float8 b) {
#if SPHEREGUARD_SIMD_ISA == 2
  return _mm256_cmp_ps_mask(a.v, b.v, _CMP_EQ_OQ);
#else
  return _mm256_movemask_ps(_mm256_cmp_ps(a.v, b.v, _CMP_EQ_OQ));
#endif
}
inline void store(float* p, Float8 a) {
  _mm256_store_ps(p, a.v);
}
inline void storeu(float* p, Float8 a) {
  _mm256_storeu_ps(p, a.v);
}
inline Float8 broadcast(float x) {
  return {_mm256_set1_ps(x)};
}
inline Float8 operator+(Float8 a, Float8 b) {
  return {_mm256_add_ps(a.v, b.v)};
}
inline Float8 operator-(Float8 a, Float8 b) {
  return {_mm256_sub_ps(a.v, b.v)};
}
inline Float8 operator*(Float8 a, Float8 b) {
  return {_mm256_mul_ps(a.v, b.v)};
}
inline Float8 max(Float8 a, Float8 b) {
  return {_mm256_max_ps(a.v, b.v)};
}
inline Float8 zero() {
  return {_mm256_setzero_ps()};
}
/// a * b + c per lane (one rounding).
inline Float8 fmadd(Float8 a, Float8 b, Float8 c) {
  return {_mm256_fmadd_ps(a.v, b.v, c.v)};
}
inline Float8 abs(Float8 a) {
  return {_mm256_andnot_ps(_mm256_set1_ps(-0.0f), a.v)};
}
/// The correctly rounded square root per lane (a >= 0).
inline Float8 sqrt(Float8 a) {
  return {_mm256_sqrt_ps(a.v)};
}
/// Bit l set where a[l] < b[l].
inline int less_mask(Float8 a, Float8 b) {
#if SPHEREGUARD_SIMD_ISA == 2
  return _mm256_cmp_ps_mask(a.v, b.v, _CMP_LT_OQ);
#else
  return _mm256_movemask_ps(_mm256_cmp_ps(a.v, b.v, _CMP_LT_OQ));
#endif
}
/// Where a < limit take x, else y (per lane).
inline Float8 select_less(Float8 a, Float8 limit, Float8 x, Float8 y) {
#if SPHEREGUARD_SIMD_ISA == 2
  return {_mm256_mask_blend_ps(_mm256_cmp_ps_mask(a.v, limit.v, _CMP_LT_OQ), y.v, x.v)};
#else
  return {_mm256_blendv_ps(y.v, x.v, _mm256_cmp_ps(a.v, limit.v, _CMP_LT_OQ))};
#endif
}
inline Int8 load_int(const std::int32_t* p) {
  return {_mm256_load_si256(reinterpret_cast<const __m256i*>(p))};
}
inline void store_int(std::int32_t* p, Int8 a) {
  _mm256_store_si256(reinterpret_cast<__m256i*>(p), a.v);
}
inline Int8 broadcast_int(std::int32_t x) {
  return {_mm256_set1_epi32(x)};
}
inline Int8 add(Int8 a, Int8 b) {
  return {_mm256_add_epi32(a.v, b.v)};
}
inline Int8 select_less(Float8 a, Float8 limit, Int8 x, Int8 y) {
#if SPHEREGUARD_SIMD_ISA == 2
  return {_mm256_mask_blend_epi32(_mm256_cmp_ps_mask(a.v, limit.v, _CMP_LT_OQ), y.v, x.v)};
#else
  const __m256 mask = _mm256_cmp_ps(a.v, limit.v, _CMP_LT_OQ);
  return {_mm256_castps_si256(
      _mm256_blendv_ps(_mm256_castsi256_ps(y.v), _mm256_castsi256_ps(x.v), mask))};
#endif
}
/// Bit l set where a[l] >= b[l] (false for NaN).
inline int greater_equal_mask(Float8 a, Float8 b) {
#if SPHEREGUARD_SIMD_ISA == 2
  return _mm256_cmp_ps_mask(a.v, b.v, _CMP_GE_OQ);
#else
  return _mm256_movemask_ps(_mm256_cmp_ps(a.v, b.v, _CMP_GE_OQ));
#endif
}
/// Each lane truncated toward zero (lanes in int32 range).
inline Int8 truncate(Float8 a) {
  return {_mm256_cvttps_epi32(a.v)};
}
/// Each lane as float.
inline Float8 to_float(Int8 a) {
  return {_mm256_cvtepi32_ps(a.v)};
}
/// The quarter-turn reduction of 8 angles theta (rad, |theta| < 2^51, in double): per lane k =
/// theta * 2/pi rounded to nearest even (by the 1.5 * 2^52 shift), r = float((theta - k hi) - k lo)
/// with hi + lo = pi/2, and a, b the quadrant k mod 4's sin and cos factors ({1, 0, -1, 0} and {0,
/// 1, 0, -1}): sin theta = a sin r + b cos r. Every step one IEEE double operation, as the scalar
/// form below, so both give the same bits.
inline void quarter_turns(const double* theta, float* r, float* a, float* b) {
  const __m256d two_over_pi = _mm256_set1_pd(0.63661977236758134308),
                shift = _mm256_set1_pd(0x1.8p52), hi = _mm256_set1_pd(1.5707963267948966),
                lo = _mm256_set1_pd(6.123233995736766e-17);
  // The compiler would fuse a product and a sum into one FMA (one rounding, other bits): each
  // product passes through an empty asm that it cannot see into.
  auto product = [](__m256d x, __m256d y) {
    __m256d p = _mm256_mul_pd(x, y);
    __asm__("" : "+x"(p));
    return p;
  };
  __m128 rr[2];
  __m128i quadrant[2];
  for (int h = 0; h < 2; ++h) {
    const __m256d t = _mm256_loadu_pd(theta + 4 * h);
    const __m256d k = _mm256_sub_pd(_mm256_add_pd(product(t, two_over_pi), shift), shift);
    rr[h] = _mm256_cvtpd_ps(_mm256_sub_pd(_mm256_sub_pd(t, product(k, hi)), product(k, lo)));
    quadrant[h] = _mm_and_si128(_mm256_cvttpd_epi32(k), _mm_set1_epi32(3));
  }
  const __m256i q = _mm256_setr_m128i(quadrant[0], quadrant[1]);
  _mm256_storeu_ps(r, _mm256_setr_m128(rr[0], rr[1]));
  _mm256_storeu_ps(a, _mm256_permutevar8x32_ps(_mm256_setr_ps(1, 0, -1, 0, 1, 0, -1, 0), q));
  _mm256_storeu_ps(b, _mm256_permutevar8x32_ps(_mm256_setr_ps(0, 1, 0, -1, 0, 1, 0, -1), q));
}

#else

struct Float8 {
  float v[8];
};
struct Int8 {
  std::int32_t v[8];
};

template <typename T, typename F>
inline T lanes(F f) {
  T out;
  for (int l = 0; l < 8; ++l) out.v[l] = f(l);
  return out;
}
inline Float8 load(const float* p) {
  return lanes<Float8>([&](int l) { return p[l]; });
}
inline Float8 loadu(const float* p) {
  return load(p);
}
inline Float8 min(Float8 a, Float8 b) {
  return lanes<Float8>([&](int l) { return b.v[l] < a.v[l] ? b.v[l] : a.v[l]; });
}
inline Float8 hmin(Float8 a) {
  float m = a.v[0];
  for (int l = 1; l < 8; ++l) m = a.v[l] < m ? a.v[l] : m;
  return lanes<Float8>([&](int) { return m; });
}
inline float first(Float8 a) {
  return a.v[0];
}
inline int equal_mask(Float8 a, Float8 b) {
  int mask = 0;
  for (int l = 0; l < 8; ++l) mask |= (a.v[l] == b.v[l]) << l;
  return mask;
}
inline void store(float* p, Float8 a) {
  std::copy(a.v, a.v + 8, p);
}
inline void storeu(float* p, Float8 a) {
  store(p, a);
}
inline Float8 broadcast(float x) {
  return lanes<Float8>([&](int) { return x; });
}
inline Float8 operator+(Float8 a, Float8 b) {
  return lanes<Float8>([&](int l) { return a.v[l] + b.v[l]; });
}
inline Float8 operator-(Float8 a, Float8 b) {
  return lanes<Float8>([&](int l) { return a.v[l] - b.v[l]; });
}
inline Float8 operator*(Float8 a, Float8 b) {
  return lanes<Float8>([&](int l) { return a.v[l] * b.v[l]; });
}
inline Float8 max(Float8 a, Float8 b) {
  return lanes<Float8>([&](int l) { return a.v[l] < b.v[l] ? b.v[l] : a.v[l]; });
}
inline Float8 zero() {
  return broadcast(0.0f);
}
inline Float8 fmadd(Float8 a, Float8 b, Float8 c) {
  return lanes<Float8>([&](int l) { return a.v[l] * b.v[l] + c.v[l]; });
}
inline Float8 abs(Float8 a) {
  return lanes<Float8>([&](int l) { return a.v[l] < 0.0f ? -a.v[l] : a.v[l]; });
}
inline Float8 sqrt(Float8 a) {
  return lanes<Float8>([&](int l) { return std::sqrt(a.v[l]); });
}
inline int less_mask(Float8 a, Float8 b) {
  int mask = 0;
  for (int l = 0; l < 8; ++l) mask |= (a.v[l] < b.v[l]) << l;
  return mask;
}
inline Float8 select_less(Float8 a, Float8 limit, Float8 x, Float8 y) {
  return lanes<Float8>([&](int l) { return a.v[l] < limit.v[l] ? x.v[l] : y.v[l]; });
}
inline Int8 load_int(const std::int32_t* p) {
  return lanes<Int8>([&](int l) { return p[l]; });
}
inline void store_int(std::int32_t* p, Int8 a) {
  std::copy(a.v, a.v + 8, p);
}
inline Int8 broadcast_int(std::int32_t x) {
  return lanes<Int8>([&](int) { return x; });
}
inline Int8 add(Int8 a, Int8 b) {
  return lanes<Int8>([&](int l) { return a.v[l] + b.v[l]; });
}
inline Int8 select_less(Float8 a, Float8 limit, Int8 x, Int8 y) {
  return lanes<Int8>([&](int l) { return a.v[l] < limit.v[l] ? x.v[l] : y.v[l]; });
}
inline int greater_equal_mask(Float8 a, Float8 b) {
  int mask = 0;
  for (int l = 0; l < 8; ++l) mask |= (a.v[l] >= b.v[l]) << l;
  return mask;
}
inline Int8 truncate(Float8 a) {
  return lanes<Int8>([&](int l) { return static_cast<std::int32_t>(a.v[l]); });
}
inline Float8 to_float(Int8 a) {
  return lanes<Float8>([&](int l) { return static_cast<float>(a.v[l]); });
}
inline void quarter_turns(const double* theta, float* r, float* a, float* b) {
  constexpr double kTwoOverPi = 0.63661977236758134308, kShift = 0x1.8p52;
  constexpr double kPiOver2Hi = 1.5707963267948966, kPiOver2Lo = 6.123233995736766e-17;
  static constexpr float kA[4] = {1.0f, 0.0f, -1.0f, 0.0f}, kB[4] = {0.0f, 1.0f, 0.0f, -1.0f};
  for (int l = 0; l < 8; ++l) {
    // Round to nearest (even), as std::nearbyint in the default mode, without its library call
    // at baseline x86-64 (no SSE4.1 round): exact for |x| < 2^51.
    const double k = (theta[l] * kTwoOverPi + kShift) - kShift;
    r[l] = static_cast<float>((theta[l] - k * kPiOver2Hi) - k * kPiOver2Lo);
    const auto quadrant = static_cast<unsigned>(static_cast<long long>(k) & 3);
    a[l] = kA[quadrant];
    b[l] = kB[quadrant];
  }
}

#endif

// Sixteen float lanes: two 8-lane blocks side by side (lanes 0-7 the first, 8-15 the second), for
// scans that take two blocks a step. AVX-512: one 512-bit register; otherwise two Float8.
#if SPHEREGUARD_SIMD_ISA == 2

struct Float16 {
  __m512 v;
};
struct Int16 {
  __m512i v;
};

/// The 8 floats at lo in lanes 0-7, the 8 at hi in lanes 8-15.
inline Float16 loadu_pair(const float* lo, const float* hi) {
  return {_mm512_insertf32x8(_mm512_castps256_ps512(_mm256_loadu_ps(lo)), _mm256_loadu_ps(hi), 1)};
}
inline Float16 broadcast16(float x) {
  return {_mm512_set1_ps(x)};
}
inline Float16 operator-(Float16 a, Float16 b) {
  return {_mm512_sub_ps(a.v, b.v)};
}
/// a * a + b * b + c * c per lane, rounded as Float8's a * a + b * b + c * c in this ISA (a
/// product, then two fused multiply-adds).
inline Float16 norm2(Float16 a, Float16 b, Float16 c) {
  return {_mm512_fmadd_ps(c.v, c.v, _mm512_fmadd_ps(b.v, b.v, _mm512_mul_ps(a.v, a.v)))};
}
// (The zero-masked forms with every lane kept: GCC 12's unmasked ones pass an undefined vector
// that -Wmaybe-uninitialized reports.)
inline Float16 min(Float16 a, Float16 b) {
  return {_mm512_maskz_min_ps(0xffff, a.v, b.v)};
}
/// The smallest lane.
inline float hmin(Float16 a) {
  return first(hmin(Float8{_mm256_min_ps(_mm512_maskz_extractf32x8_ps(0xff, a.v, 0),
                                         _mm512_maskz_extractf32x8_ps(0xff, a.v, 1))}));
}
/// Bit l set where a[l] == x.
inline unsigned equal_mask(Float16 a, float x) {
  return _mm512_cmp_ps_mask(a.v, _mm512_set1_ps(x), _CMP_EQ_OQ);
}
inline Int16 broadcast_int16(std::int32_t x) {
  return {_mm512_set1_epi32(x)};
}
inline Int16 add(Int16 a, Int16 b) {
  return {_mm512_add_epi32(a.v, b.v)};
}
inline Int16 select_less(Float16 a, Float16 limit, Int16 x, Int16 y) {
  return {_mm512_mask_blend_epi32(_mm512_cmp_ps_mask(a.v, limit.v, _CMP_LT_OQ), y.v, x.v)};
}
inline void store_int(std::int32_t* p, Int16 a) {
  _mm512_storeu_si512(p, a.v);
}
/// The least over the 16 lanes l of the key (bits of a[l]) * 2^32 + (l mod 8) * 2^29 + ((2 s[l] +
/// l / 8) mod 2^29): of the lanes at the smallest value (every a[l] +0 to +inf, so that the keys
/// order as the floats) the lowest l mod 8, then the least 2 s[l] + l / 8. One reduction, where a
/// float minimum, a compare and an index load would follow one another.
inline std::uint64_t min_lane_key(Float16 a, Int16 s) {
  constexpr int kLow = (1 << 29) - 1;
  const __m512i low = _mm512_or_si512(
      _mm512_and_si512(
          _mm512_add_epi32(_mm512_add_epi32(s.v, s.v),
                           _mm512_setr_epi32(0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1)),
          _mm512_set1_epi32(kLow)),
      _mm512_slli_epi32(_mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 0, 1, 2, 3, 4, 5, 6, 7), 29));
  const __m512i bits = _mm512_castps_si512(a.v);
  __m512i m = _mm512_maskz_min_epu64(0xff, _mm512_maskz_unpacklo_epi32(0xffff, low, bits),
                                     _mm512_maskz_unpackhi_epi32(0xffff, low, bits));
  m = _mm512_maskz_min_epu64(0xff, m, _mm512_maskz_shuffle_i64x2(0xff, m, m, 0x4e));
  m = _mm512_maskz_min_epu64(0xff, m, _mm512_maskz_shuffle_i64x2(0xff, m, m, 0xb1));
  m = _mm512_maskz_min_epu64(0xff, m, _mm512_maskz_shuffle_epi32(0xffff, m, _MM_PERM_BADC));
  return static_cast<std::uint64_t>(_mm_cvtsi128_si64(_mm512_maskz_extracti32x4_epi32(0xf, m, 0)));
}

#else

struct Float16 {
  Float8 lo, hi;
};
struct Int16 {
  Int8 lo, hi;
};

inline Float16 loadu_pair(const float* lo, const float* hi) {
  return {loadu(lo), loadu(hi)};
}
inline Float16 broadcast16(float x) {
  return {broadcast(x), broadcast(x)};
}
inline Float16 operator-(Float16 a, Float16 b) {
  return {a.lo - b.lo, a.hi - b.hi};
}
inline Float16 norm2(Float16 a, Float16 b, Float16 c) {
  return {a.lo * a.lo + b.lo * b.lo + c.lo * c.lo, a.hi * a.hi + b.hi * b.hi + c.hi * c.hi};
}
inline Float16 min(Float16 a, Float16 b) {
  return {min(a.lo, b.lo), min(a.hi, b.hi)};
}
inline float hmin(Float16 a) {
  return first(hmin(min(a.lo, a.hi)));
}
inline unsigned equal_mask(Float16 a, float x) {
  const Float8 b = broadcast(x);
  return static_cast<unsigned>(equal_mask(a.lo, b)) | static_cast<unsigned>(equal_mask(a.hi, b))
                                                          << 8;
}
inline Int16 broadcast_int16(std::int32_t x) {
  return {broadcast_int(x), broadcast_int(x)};
}
inline Int16 add(Int16 a, Int16 b) {
  return {add(a.lo, b.lo), add(a.hi, b.hi)};
}
inline Int16 select_less(Float16 a, Float16 limit, Int16 x, Int16 y) {
  return {select_less(a.lo, limit.lo, x.lo, y.lo), select_less(a.hi, limit.hi, x.hi, y.hi)};
}
/// p: 16 ints, 32-byte aligned.
inline void store_int(std::int32_t* p, Int16 a) {
  store_int(p, a.lo);
  store_int(p + 8, a.hi);
}
#if SPHEREGUARD_SIMD_ISA >= 1
// min_lane_key's steps in 4-lane 64-bit halves: the keys of one 8-lane half (l / 8 = hi), in two
// registers, and the lesser of two keys per lane (the keys stay below 2^63: a signed compare).
inline void lane_keys(Float8 a, Int8 s, int hi, __m256i& k0, __m256i& k1) {
  const __m256i low = _mm256_or_si256(
      _mm256_and_si256(_mm256_add_epi32(_mm256_add_epi32(s.v, s.v), _mm256_set1_epi32(hi)),
                       _mm256_set1_epi32((1 << 29) - 1)),
      _mm256_slli_epi32(_mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7), 29));
  const __m256i bits = _mm256_castps_si256(a.v);
  k0 = _mm256_unpacklo_epi32(low, bits);
  k1 = _mm256_unpackhi_epi32(low, bits);
}
inline __m256i min_key(__m256i x, __m256i y) {
  return _mm256_blendv_epi8(x, y, _mm256_cmpgt_epi64(x, y));
}
// min_lane_key as in the AVX-512 branch above.
inline std::uint64_t min_lane_key(Float16 a, Int16 s) {
  __m256i k0, k1, k2, k3;
  lane_keys(a.lo, s.lo, 0, k0, k1);
  lane_keys(a.hi, s.hi, 1, k2, k3);
  __m256i m = min_key(min_key(k0, k1), min_key(k2, k3));
  m = min_key(m, _mm256_permute2x128_si256(m, m, 1));
  m = min_key(m, _mm256_shuffle_epi32(m, _MM_SHUFFLE(1, 0, 3, 2)));
  return static_cast<std::uint64_t>(_mm_cvtsi128_si64(_mm256_castsi256_si128(m)));
}
#else
// min_lane_key as in the AVX-512 branch above.
inline std::uint64_t min_lane_key(Float16 a, Int16 s) {
  std::uint64_t least = UINT64_MAX;
  for (unsigned l = 0; l < 16; ++l) {
    const Float8& v = l < 8 ? a.lo : a.hi;
    const Int8& step = l < 8 ? s.lo : s.hi;
    std::uint32_t bits;
    std::memcpy(&bits, &v.v[l % 8], sizeof bits);
    const std::uint64_t key =
        std::uint64_t{bits} << 32 | std::uint64_t{l % 8} << 29 |
        ((2 * static_cast<std::uint32_t>(step.v[l % 8]) + l / 8) & ((1u << 29) - 1));
    least = std::min(least, key);
  }
  return least;
}
#endif

#endif

}  // namespace SPHEREGUARD_ISA_NS
}  // namespace sphereguard::simd
