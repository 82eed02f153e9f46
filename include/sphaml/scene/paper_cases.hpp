#pragma once
/// \file
/// The paper's two scenes on the unit square (C1-2Ds, C2-2Ds) and their extensions to the
/// unit cube (C1-3D, C2-3D), all with Dirichlet values taken from Ψ.

#include <string>

#include "../core/scalar.hpp"

namespace sphaml::scene {

/// C1, Eq. (2): polynomial source. With g(t) = t² − t⁴,
/// 2D: Ψ = (x² − x⁴)(y⁴ − y²) = −g(x) g(y);
/// 3D: Ψ = (x² − x⁴)(y⁴ − y²)(z² − z⁴) = −g(x) g(y) g(z), f = ∇²Ψ with g'' = 2 − 12 t².
template <class Scalar = double, int Dim = 2>
struct c1_polynomial {
    static_assert(Dim == 2 || Dim == 3, "c1_polynomial: dimension must be 2 or 3");
    /// Number of coordinates of a point: 2 or 3.
    static constexpr int dimension = Dim;

    /// f = ∇²Ψ at (x, y).
    Scalar source(Scalar x, Scalar y) const
        requires(Dim == 2)
    {
        const Scalar x2 = x * x, y2 = y * y;
        return Scalar(-2) * ((Scalar(1) - Scalar(6) * x2) * y2 * (Scalar(1) - y2) +
                             (Scalar(1) - Scalar(6) * y2) * x2 * (Scalar(1) - x2));
    }
    /// f = ∇²Ψ at (x, y, z).
    Scalar source(Scalar x, Scalar y, Scalar z) const
        requires(Dim == 3)
    {
        return -(g2(x) * g(y) * g(z) + g(x) * g2(y) * g(z) + g(x) * g(y) * g2(z));
    }
    /// g = Ψ on the boundary.
    template <class... C>
    Scalar boundary_value(C... c) const { return exact(c...); }
    /// True: Ψ is known.
    bool has_exact() const { return true; }
    /// Ψ(x, y) = (x² − x⁴)(y⁴ − y²).
    Scalar exact(Scalar x, Scalar y) const
        requires(Dim == 2)
    {
        const Scalar x2 = x * x, y2 = y * y;
        return (x2 - x2 * x2) * (y2 * y2 - y2);
    }
    /// Ψ(x, y, z) = (x² − x⁴)(y⁴ − y²)(z² − z⁴).
    Scalar exact(Scalar x, Scalar y, Scalar z) const
        requires(Dim == 3)
    {
        return -g(x) * g(y) * g(z);
    }
    /// "C1" in 2D, "C1-3D" in 3D.
    std::string name() const { return Dim == 2 ? "C1" : "C1-3D"; }

private:
    static Scalar g(Scalar t) { const Scalar t2 = t * t; return t2 - t2 * t2; }
    static Scalar g2(Scalar t) { return Scalar(2) - Scalar(12) * t * t; }
};

/// C2, Eq. (3): trigonometric source f = Π sin(π x_a);
/// 2D: Ψ = −sin(πx) sin(πy) / (2π²); 3D: Ψ = −sin(πx) sin(πy) sin(πz) / (3π²).
template <class Scalar = double, int Dim = 2>
struct c2_trigonometric {
    static_assert(Dim == 2 || Dim == 3, "c2_trigonometric: dimension must be 2 or 3");
    /// Number of coordinates of a point: 2 or 3.
    static constexpr int dimension = Dim;

    /// f = Π sin(π x_a) at the point.
    template <class... C>
        requires(sizeof...(C) == Dim)
    Scalar source(C... c) const
    {
        const Scalar pi = math::pi<Scalar>();
        return (math::sin(pi * static_cast<Scalar>(c)) * ...);
    }
    /// Ψ = 0 on the boundary (the paper's value; sin(π) rounds to 1.2e-16, not 0).
    template <class... C>
        requires(sizeof...(C) == Dim)
    Scalar boundary_value(C...) const { return Scalar(0); }
    /// True: Ψ is known.
    bool has_exact() const { return true; }
    /// Ψ = −f / (Dim π²) at the point.
    template <class... C>
        requires(sizeof...(C) == Dim)
    Scalar exact(C... c) const
    {
        return -source(c...) / (Scalar(Dim) * math::pi<Scalar>() * math::pi<Scalar>());
    }
    /// "C2" in 2D, "C2-3D" in 3D.
    std::string name() const { return Dim == 2 ? "C2" : "C2-3D"; }
};

} // namespace sphaml::scene
