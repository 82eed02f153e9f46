#pragma once
/// \file
/// The paper's two scenes on the unit square with homogeneous Dirichlet boundaries.

#include <string>

#include "../core/scalar.hpp"

namespace sphaml::scene {

/// C1-2Ds, Eq. (2): polynomial source, Ψ = (x² − x⁴)(y⁴ − y²).
template <class Scalar = double>
struct c1_polynomial {
    Scalar source(Scalar x, Scalar y) const
    {
        const Scalar x2 = x * x, y2 = y * y;
        return Scalar(-2) * ((Scalar(1) - Scalar(6) * x2) * y2 * (Scalar(1) - y2) +
                             (Scalar(1) - Scalar(6) * y2) * x2 * (Scalar(1) - x2));
    }
    Scalar boundary_value(Scalar x, Scalar y) const { return exact(x, y); }
    bool has_exact() const { return true; }
    Scalar exact(Scalar x, Scalar y) const
    {
        const Scalar x2 = x * x, y2 = y * y;
        return (x2 - x2 * x2) * (y2 * y2 - y2);
    }
    std::string name() const { return "C1"; }
};

/// C2-2Ds, Eq. (3): trigonometric source, Ψ = −sin(πx) sin(πy) / (2π²).
template <class Scalar = double>
struct c2_trigonometric {
    Scalar source(Scalar x, Scalar y) const
    {
        const Scalar pi = math::pi<Scalar>();
        return math::sin(pi * x) * math::sin(pi * y);
    }
    /// Ψ = 0 on the boundary (the paper's value; sin(π) rounds to 1.2e-16, not 0).
    Scalar boundary_value(Scalar, Scalar) const { return Scalar(0); }
    bool has_exact() const { return true; }
    Scalar exact(Scalar x, Scalar y) const
    {
        const Scalar pi = math::pi<Scalar>();
        return -math::sin(pi * x) * math::sin(pi * y) / (Scalar(2) * pi * pi);
    }
    std::string name() const { return "C2"; }
};

} // namespace sphaml::scene
