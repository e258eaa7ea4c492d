#pragma once
/// @file
/// sin and cos in plain branch-free arithmetic, for the configuration check's filter (issue 11).
///
/// Not a libm replacement: the filter needs positions within a known distance of forward_into's,
/// and loops the compiler can vectorise (libm's calls cannot be). Error analysis, for |x| <= 1e5:
/// - reduction r = x - n pi/2 with pi/2 split in a 33-bit head and a tail: n * head is exact
///   (|n| < 2^20), x - n * head is exact (Sterbenz), so r is off by at most 2^-53 (|r| + 6.1e-11 |n|)
///   + 3.6e-27 |n|, below 1.2e-16 (|r| <= pi/4 + 1e-11);
/// - Taylor polynomials of degree 13 (sin) and 14 (cos) on |r| <= 0.8: truncation below
///   0.8^15 / 15! = 2.7e-14 (the next term; the series alternates with falling terms), and
///   Horner's rounding a few units in the last place.
/// Against a libm whose sin and cos are within 1 ulp, the results are within 3e-14; the filter
/// assumes trig_error, 30 times that (the positions need not be close, only provably close:
/// the error only widens the band of grazing configurations handed to the exact check), and
/// tests/cpp/test_collision.cpp measures the real error.
#include <cstdint>
#include <cstring>

namespace hgaplan::detail {

/// Bound on |fast_sincos - libm| that the filter assumes, for |x| <= trig_max_argument.
inline constexpr double trig_error = 0x1p-40;
inline constexpr double trig_max_argument = 1e5;

/// sin(x) and cos(x), |x| <= trig_max_argument (larger arguments give garbage, not a trap), for
/// F = double (I = std::uint64_t) or a vector of doubles (I the vector of uint64 of the same size):
/// the quadrant is selected with bit operations, so vectors need no branches.
template <class F, class I>
inline void fast_sincos_of(F x, F& s, F& c) {
    constexpr double two_over_pi = 0x1.45f306dc9c883p-1;
    constexpr double pio2_head = 0x1.921fb54400000p+0;  // 33 significant bits
    constexpr double pio2_tail = 0x1.0b4611a626331p-34;
    constexpr double round_magic = 0x1.8p52;  // adding it rounds to an integer held in the low bits
    static_assert(sizeof(F) == sizeof(I), "F and I must have the same size");
    const F t = x * two_over_pi + round_magic;
    const F n = t - round_magic;
    I quadrant;
    std::memcpy(&quadrant, &t, sizeof quadrant);
    quadrant &= 3;  // n mod 4, also for negative n (2^51 is 0 mod 4)
    const F r = (x - n * pio2_head) - n * pio2_tail;
    const F r2 = r * r;
    // Taylor coefficients 1/k!, alternating (few enough terms for the error above: speed).
    const F ps = -1.0 / 6 + r2 * (1.0 / 120 + r2 * (-1.0 / 5040 + r2 * (1.0 / 362880 + r2 * (-1.0 / 39916800 +
                 r2 * (1.0 / 6227020800.0)))));
    const F pc = 1.0 / 24 + r2 * (-1.0 / 720 + r2 * (1.0 / 40320 + r2 * (-1.0 / 3628800 + r2 * (1.0 / 479001600 +
                 r2 * (-1.0 / 87178291200.0)))));
    const F sr = r + r * r2 * ps;
    const F cr = 1.0 - 0.5 * r2 + r2 * r2 * pc;
    // Quadrant n: (cos, sin) = (cr, sr), (-sr, cr), (-cr, -sr), (sr, -cr): swap on odd n, then
    // flip the sign bits.
    I sb, cb;
    std::memcpy(&sb, &sr, sizeof sb);
    std::memcpy(&cb, &cr, sizeof cb);
    const I swap = -(quadrant & 1);  // all ones or zero
    const I cs = (sb & swap) | (cb & ~swap);
    const I ss = (cb & swap) | (sb & ~swap);
    const I c_sign = ((quadrant + 1) & 2) << 62;
    const I s_sign = (quadrant & 2) << 62;
    const I c_bits = cs ^ c_sign, s_bits = ss ^ s_sign;
    std::memcpy(&c, &c_bits, sizeof c);
    std::memcpy(&s, &s_bits, sizeof s);
}

inline void fast_sincos(double x, double& s, double& c) { fast_sincos_of<double, std::uint64_t>(x, s, c); }

#if defined(__GNUC__)  // GCC and Clang: four lanes in vector types (two SSE2 registers, one AVX)
#define HGAPLAN_FAST_TRIG_VECTORS 1
typedef double f64x4 __attribute__((vector_size(32)));
typedef std::uint64_t u64x4 __attribute__((vector_size(32)));
#endif

/// Four at once: s[l], c[l] = sin, cos of x[l].
inline void fast_sincos4(const double* x, double* s, double* c) {
#if HGAPLAN_FAST_TRIG_VECTORS
    f64x4 xv, sv, cv;
    std::memcpy(&xv, x, sizeof xv);
    fast_sincos_of<f64x4, u64x4>(xv, sv, cv);
    std::memcpy(s, &sv, sizeof sv);
    std::memcpy(c, &cv, sizeof cv);
#else
    for (int l = 0; l < 4; ++l) fast_sincos(x[l], s[l], c[l]);
#endif
}

}  // namespace hgaplan::detail
