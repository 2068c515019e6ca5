#include "common/detmath.h"

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace strider::common {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// ln 2 split so that e * kLn2Hi is exact for every binary exponent e (kLn2Hi
// has 32 significant bits): the reductions lose nothing to rounding there.
constexpr double kLn2Hi = 6.93147180369123816490e-01;
constexpr double kLn2Lo = 1.90821492927058770002e-10;
constexpr double kInvLn2 = 1.44269504088896338700e+00;
constexpr double kSqrtHalf = 7.07106781186547524401e-01;

// 1/k! in IEEE double: the same bits whether the compiler folds it or not.
constexpr double InvFactorial(int k) {
  double f = 1.0;
  for (int i = 2; i <= k; ++i) f *= i;  // exact up to 18! < 2^53
  return 1.0 / f;
}

// Biased binary exponent field of a double.
int ExponentField(double x) { return static_cast<int>((std::bit_cast<uint64_t>(x) >> 52) & 0x7ff); }

// Reduces |x| = n * pi/2 + (y0 + y1), |y0 + y1| <= ~pi/4, y0 + y1 accurate to
// ~118+ bits even when |x| lies close to a multiple of pi/2 (fdlibm's
// __ieee754_rem_pio2, medium case: pi/2 in three 33-bit pieces, so fn * piece
// is exact for n < 2^20). Requires 0 <= t <= kDetTrigMaxArg. Returns n.
int ReducePio2(double t, double& y0, double& y1) {
  constexpr double kInvPio2 = 6.36619772367581382433e-01;
  constexpr double kPio2_1 = 1.57079632673412561417e+00;   // first 33 bits of pi/2
  constexpr double kPio2_1t = 6.07710050650619224932e-11;  // pi/2 - kPio2_1
  constexpr double kPio2_2 = 6.07710050630396597660e-11;   // second 33 bits
  constexpr double kPio2_2t = 2.02226624879595063154e-21;  // pi/2 - (1 + 2)
  constexpr double kPio2_3 = 2.02226624871116645580e-21;   // third 33 bits
  constexpr double kPio2_3t = 8.47842766036889956997e-32;  // pi/2 - (1 + 2 + 3)

  const int n = static_cast<int>(t * kInvPio2 + 0.5);
  const double fn = static_cast<double>(n);
  double r = t - fn * kPio2_1;
  double w = fn * kPio2_1t;
  y0 = r - w;
  const int j = ExponentField(t);
  // Many leading bits cancelled: the next piece of pi/2 matters.
  if (j - ExponentField(y0) > 16) {
    double u = r;
    w = fn * kPio2_2;
    r = u - w;
    w = fn * kPio2_2t - ((u - r) - w);
    y0 = r - w;
    if (j - ExponentField(y0) > 49) {
      u = r;
      w = fn * kPio2_3;
      r = u - w;
      w = fn * kPio2_3t - ((u - r) - w);
      y0 = r - w;
    }
  }
  y1 = (r - y0) - w;
  return n;
}

// sum over j of (-1)^(k/2) z^j / k!, k = low + 2j up to high, by Horner's rule
// from the highest term: the sign of 1/k! is + where k/2 is even (4!, 8!, ...;
// 5!, 9!, ...), - where it is odd.
double AlternatingTaylor(double z, int low, int high) {
  auto term = [](int k) { return (k / 2) % 2 == 0 ? InvFactorial(k) : -InvFactorial(k); };
  double p = term(high);
  for (int k = high - 2; k >= low; k -= 2) p = term(k) + z * p;
  return p;
}

// Taylor polynomials on |y| <= pi/4 + tiny; the first omitted term is below
// 2e-18 (cos) and 5e-17 * |y| (sin). y1 is the reduction's tail, applied as a
// first-order correction (it is below half an ulp of y).
double KernelCos(double y, double y1) {
  const double z = y * y;
  // cos y = 1 - z/2 + z^2 * p(z).
  const double p = AlternatingTaylor(z, 4, 18);  // 1/4! - z/6! + ... - z^7/18!
  // Small terms first, then the one rounding against 1.
  return 1.0 - (0.5 * z - (z * z * p - y * y1));
}

double KernelSin(double y, double y1) {
  const double z = y * y;
  // sin y = y + y * z * q(z).
  const double q = AlternatingTaylor(z, 3, 17);  // -1/3! + z/5! - ... + z^7/17!
  return y + (y * z * q + y1);
}

// Reduces x and evaluates cos (want_sin = false) or sin of it.
double Trig(double x, bool want_sin) {
  const double t = std::fabs(x);
  if (!(t <= kDetTrigMaxArg)) return kNaN;  // also NaN and infinities
  double y0 = t;
  double y1 = 0.0;
  int n = 0;
  if (t > 7.85398163397448278999e-01) n = ReducePio2(t, y0, y1);  // pi/4
  // |x| = n pi/2 + y: cos and sin of |x| by quadrant.
  double r = 0.0;
  switch ((n + (want_sin ? 3 : 0)) & 3) {
    // sin(t) = cos(t - pi/2): the sine's quadrant is the cosine's shifted by 3.
    case 0:
      r = KernelCos(y0, y1);
      break;
    case 1:
      r = -KernelSin(y0, y1);
      break;
    case 2:
      r = -KernelCos(y0, y1);
      break;
    default:
      r = KernelSin(y0, y1);
      break;
  }
  return (want_sin && x < 0) ? -r : r;
}

}  // namespace

double DetLog(double x) {
  if (!(x > 0.0)) return x == 0.0 ? -kInf : kNaN;  // negative or NaN
  if (x == kInf) return x;
  int e = 0;
  double m = std::frexp(x, &e);  // x = m * 2^e, m in [0.5, 1), exact
  if (m < kSqrtHalf) {
    m *= 2.0;
    --e;
  }
  // m in [sqrt(1/2), sqrt(2)): f = m - 1 is exact (Sterbenz), so log(m) keeps
  // full relative accuracy near x = 1. log(m) = 2 atanh(s), s = f / (2 + f),
  // |s| <= 0.1716, series 2s (1 + z/3 + z^2/5 + ...), z = s^2 <= 0.0295; the
  // first omitted term z^10/21 is below 3e-17.
  const double f = m - 1.0;
  const double s = f / (2.0 + f);
  const double z = s * s;
  double p = 1.0 / 19.0;
  p = 1.0 / 17.0 + z * p;
  p = 1.0 / 15.0 + z * p;
  p = 1.0 / 13.0 + z * p;
  p = 1.0 / 11.0 + z * p;
  p = 1.0 / 9.0 + z * p;
  p = 1.0 / 7.0 + z * p;
  p = 1.0 / 5.0 + z * p;
  p = 1.0 / 3.0 + z * p;
  const double two_s = 2.0 * s;
  const double log_m = two_s + two_s * z * p;
  const double de = static_cast<double>(e);
  return de * kLn2Hi + (log_m + de * kLn2Lo);
}

double DetExp(double x) {
  if (x != x) return x;
  if (x > 7.09782712893383973096e+02) return kInf;  // e^x > DBL_MAX
  if (x < -7.45133219101941108420e+02) return 0.0;  // below half the least subnormal
  // x = k ln2 + r, |r| <= ln2/2 (+ rounding); k * kLn2Hi is exact.
  const double k = std::floor(x * kInvLn2 + 0.5);
  const double r = (x - k * kLn2Hi) - k * kLn2Lo;
  // Taylor to r^13: the first omitted term is below 5e-18 relative.
  constexpr std::array<double, 14> kC = {
      InvFactorial(0),  InvFactorial(1),  InvFactorial(2),  InvFactorial(3), InvFactorial(4),
      InvFactorial(5),  InvFactorial(6),  InvFactorial(7),  InvFactorial(8), InvFactorial(9),
      InvFactorial(10), InvFactorial(11), InvFactorial(12), InvFactorial(13)};
  double p = kC[13];
  for (int i = 12; i >= 0; --i) p = kC[i] + r * p;
  // p * 2^k: exact while the result is normal (p is in [0.7, 1.5]), where
  // multiplying by the power of two built from its bits is the same and
  // cheaper; ldexp for the rest (one rounding to a subnormal, or infinity).
  const int ki = static_cast<int>(k);
  if (ki >= -1021 && ki <= 1022) {
    return p * std::bit_cast<double>(static_cast<uint64_t>(ki + 1023) << 52);
  }
  return std::ldexp(p, ki);
}

double DetCos(double x) { return Trig(x, /*want_sin=*/false); }

double DetSin(double x) { return Trig(x, /*want_sin=*/true); }

float DetTanh(float x) {
  if (x != x) return x;
  const double a = std::fabs(static_cast<double>(x));
  // 1 - tanh(9.5) < 2^-25: rounds to 1 in float.
  if (a >= 9.5) return std::copysign(1.0f, x);
  double t = 0.0;
  if (a < 0x1p-12) {
    // tanh a = a - a^3/3 + O(a^5); also keeps tanh(-0) = -0 below.
    t = a - a * a * a / 3.0;
  } else {
    // tanh a = (e^2a - 1) / (e^2a + 1). The subtraction cancels at most 12
    // bits of a double here, far below float precision.
    const double em1 = DetExp(2.0 * a) - 1.0;
    t = em1 / (em1 + 2.0);
  }
  return static_cast<float>(std::copysign(t, static_cast<double>(x)));
}

}  // namespace strider::common
