#pragma once
/// \file
/// Elementary functions for every scalar sphaml supports: float, double, long double and,
/// with GCC, __float128 (the paper computed in quadruple precision). Library code calls
/// `sphaml::math::sqrt` etc. so that one template serves all of them.

#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <type_traits>

#if defined(__SIZEOF_FLOAT128__) && defined(__GNUC__) && !defined(__clang__)
#include <quadmath.h>
#define SPHAML_HAS_FLOAT128 1
#endif

namespace sphaml {

#ifdef SPHAML_HAS_FLOAT128
using float128 = __float128;
#endif

namespace math {

/// sqrt, cbrt, abs, sin, cos, exp, log and isfinite for any Scalar: std's for float, double and
/// long double (the call follows `using std::sqrt` etc., so an overload found by
/// argument-dependent lookup serves other types), libquadmath's for __float128.
///@{
template <class Scalar> inline Scalar sqrt(Scalar x) { using std::sqrt; return sqrt(x); }
template <class Scalar> inline Scalar cbrt(Scalar x) { using std::cbrt; return cbrt(x); }
template <class Scalar> inline Scalar abs(Scalar x) { using std::abs; return abs(x); }
template <class Scalar> inline Scalar sin(Scalar x) { using std::sin; return sin(x); }
template <class Scalar> inline Scalar cos(Scalar x) { using std::cos; return cos(x); }
template <class Scalar> inline Scalar exp(Scalar x) { using std::exp; return exp(x); }
template <class Scalar> inline Scalar log(Scalar x) { using std::log; return log(x); }
template <class Scalar> inline bool isfinite(Scalar x) { using std::isfinite; return isfinite(x); }
///@}

#ifdef SPHAML_HAS_FLOAT128
template <> inline float128 sqrt(float128 x) { return sqrtq(x); }
template <> inline float128 cbrt(float128 x) { return cbrtq(x); }
template <> inline float128 abs(float128 x) { return fabsq(x); }
template <> inline float128 sin(float128 x) { return sinq(x); }
template <> inline float128 cos(float128 x) { return cosq(x); }
template <> inline float128 exp(float128 x) { return expq(x); }
template <> inline float128 log(float128 x) { return logq(x); }
template <> inline bool isfinite(float128 x) { return finiteq(x) != 0; }
#endif

/// π to the precision of Scalar.
template <class Scalar> inline Scalar pi()
{
#ifdef SPHAML_HAS_FLOAT128
    if constexpr (std::is_same_v<Scalar, float128>) return acosq(float128(-1)); // M_PIq's Q suffix trips -Wpedantic
    else
#endif
        return static_cast<Scalar>(3.141592653589793238462643383279502884L);
}

/// Machine epsilon of Scalar.
template <class Scalar> inline Scalar epsilon()
{
#ifdef SPHAML_HAS_FLOAT128
    if constexpr (std::is_same_v<Scalar, float128>) return float128(1) / (float128(1ULL << 56) * float128(1ULL << 56)); // 2^-112
    else
#endif
        return std::numeric_limits<Scalar>::epsilon();
}

} // namespace math

/// Text of a scalar for error messages and reports (full precision).
template <class Scalar> inline std::string to_text(Scalar x)
{
#ifdef SPHAML_HAS_FLOAT128
    if constexpr (std::is_same_v<Scalar, float128>) {
        char buf[64];
        quadmath_snprintf(buf, sizeof buf, "%.36Qg", x);
        return buf;
    } else
#endif
    {
        std::ostringstream s;
        s.precision(std::numeric_limits<Scalar>::max_digits10);
        s << x;
        return s.str();
    }
}

} // namespace sphaml
