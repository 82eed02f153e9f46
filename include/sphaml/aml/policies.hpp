#pragma once
/// \file
/// Policy bundles for the AML hierarchy. Override one member type by inheritance:
/// \code
///   struct my_policies : sphaml::aml::paper_policies {
///       using interpolation = sphaml::aml::direct_interpolation;
///   };
/// \endcode

#include "../smoother/gauss_seidel.hpp"
#include "interpolation/multipass_interpolation.hpp"
#include "interpolation/standard_interpolation.hpp"
#include "split/ruge_stueben_split.hpp"
#include "strength/classical_strength.hpp"

namespace sphaml::aml {

/// The paper's AML: classical strength (θ), Ruge–Stüben splitting, the interpolation of
/// Eqs. (27)–(28) (ε), serial Gauss–Seidel smoothing.
struct paper_policies {
    /// Classical strength of connection with threshold θ.
    using strength = classical_strength;
    /// Ruge–Stüben C/F splitting with its second pass.
    using split = ruge_stueben_split;
    /// Standard interpolation, Eqs. (27)–(28), with ε.
    using interpolation = standard_interpolation;
    /// The long-range interpolation of the levels coarsened aggressively
    /// (hierarchy::params::aggressive_levels; hypre's default for them).
    using aggressive_interpolation = multipass_interpolation;
    /// Serial Gauss–Seidel.
    template <class Scalar, class Index>
    using smoother = sphaml::smoother::gauss_seidel<Scalar, Index>;
};

/// paper_policies with another smoother class template.
template <template <class, class> class Smoother, class Base = paper_policies>
struct with_smoother : Base {
    /// Smoother<Scalar, Index> in place of Base's smoother.
    template <class Scalar, class Index>
    using smoother = Smoother<Scalar, Index>;
};

} // namespace sphaml::aml
