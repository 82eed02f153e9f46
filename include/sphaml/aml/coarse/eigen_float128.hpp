#pragma once
/// \file
/// Lets Eigen's dense LU run in GCC's __float128 (the paper's quadruple precision).

#include "../../core/scalar.hpp"

#ifdef SPHAML_HAS_FLOAT128
#include <Eigen/Core>

namespace Eigen {
template <>
struct NumTraits<sphaml::float128> : GenericNumTraits<sphaml::float128> {
    using Real = sphaml::float128;
    using NonInteger = sphaml::float128;
    using Literal = sphaml::float128;
    using Nested = sphaml::float128;
    enum {
        IsComplex = 0,
        IsInteger = 0,
        IsSigned = 1,
        RequireInitialization = 0,
        ReadCost = 1,
        AddCost = 4,
        MulCost = 8
    };
    static inline Real epsilon() { return sphaml::math::epsilon<sphaml::float128>(); }
    static inline Real dummy_precision() { return epsilon() * Real(1000); }
    static inline Real highest() { return nextafterq(Real(__builtin_inf()), Real(0)); } // FLT128_MAX without its Q suffix
    static inline Real lowest() { return -highest(); }
    static inline int digits10() { return 33; }
    static inline int digits() { return 113; }
};
} // namespace Eigen
#endif
