// Transcendental functions whose results are the same bits on every x86-64
// machine. glibc's log/exp/sin/cos/tanh pick FMA or non-FMA code paths at run
// time by CPU (and change between glibc versions), so anything that feeds the
// noise, the policy or the updates must not call them. These use only + - * /,
// std::sqrt (IEEE correctly rounded), comparisons and exponent manipulation
// (frexp / ldexp / bit casts), each operation rounded once because the project
// compiles with -ffp-contract=off; hence the bits depend only on the inputs.
//
// Accuracy (checked against libm in tests/common/detmath_test.cc): relative error at
// most 1e-12 for DetLog, DetExp, DetCos and DetSin (in practice a few ulp),
// at most 2 float ulp for DetTanh. They are not correctly rounded, so they
// differ from libm in the last bits; that is fine, they only need to agree
// with themselves everywhere.
//
// Pure functions: thread-safe.
#pragma once

namespace strider::common {

// Natural logarithm. x > 0; DetLog(0) = -inf, DetLog(+inf) = +inf,
// x < 0 or NaN gives NaN. Subnormal x is handled.
double DetLog(double x);

// e^x. Overflows to +inf above ~709.78, underflows to 0 below ~-745.13,
// NaN gives NaN.
double DetExp(double x);

// cos(x) and sin(x) for |x| <= kDetTrigMaxArg (the reduction by pi/2 is fdlibm's
// medium-range Cody-Waite scheme, valid below 2^19 * pi/2). Outside it, for
// infinities and for NaN the result is NaN: callers here only need [0, 2*pi].
inline constexpr double kDetTrigMaxArg = 5.0e5;
double DetCos(double x);
double DetSin(double x);

// tanh(x) in float, computed in double from DetExp and rounded once.
// tanh(+-0) = +-0, saturates to exactly +-1 for |x| >= 9.5 (where the true
// value rounds to 1 in float anyway), NaN gives NaN.
float DetTanh(float x);

}  // namespace strider::common
