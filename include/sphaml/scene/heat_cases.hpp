#pragma once
/// \file
/// Heat-conduction scenes beyond the paper, ∇·(k ∇Ψ) = f on the unit square or cube with
/// Dirichlet values from Ψ: a smooth conductivity field and two materials with a jump.

#include <string>

#include "../core/error.hpp"
#include "../core/scalar.hpp"

namespace sphaml::scene {

/// A smooth conductivity, k = 1 + ½ Π sin(2π x_a) (between ½ and 3/2), with
/// Ψ = Π sin(π x_a) and f = k ∇²Ψ + ∇k · ∇Ψ.
template <class Scalar = double, int Dim = 2>
struct smooth_conductivity {
    static_assert(Dim == 2 || Dim == 3, "smooth_conductivity: dimension must be 2 or 3");
    /// Number of coordinates of a point: 2 or 3.
    static constexpr int dimension = Dim;

    /// k = 1 + ½ Π sin(2π x_a).
    template <class... C>
        requires(sizeof...(C) == Dim)
    Scalar conductivity(C... c) const
    {
        const Scalar two_pi = Scalar(2) * math::pi<Scalar>();
        return Scalar(1) + Scalar(0.5) * (math::sin(two_pi * static_cast<Scalar>(c)) * ...);
    }
    /// f = ∇·(k ∇Ψ) = k ∇²Ψ + ∇k · ∇Ψ.
    template <class... C>
        requires(sizeof...(C) == Dim)
    Scalar source(C... c) const
    {
        const Scalar x[] = {static_cast<Scalar>(c)...};
        const Scalar pi = math::pi<Scalar>();
        Scalar grad_dot = Scalar(0);
        for (int a = 0; a < Dim; ++a) {
            // ∂_a k = π cos(2π x_a) Π_{b≠a} sin(2π x_b), ∂_a Ψ = π cos(π x_a) Π_{b≠a} sin(π x_b)
            Scalar dk = pi * math::cos(Scalar(2) * pi * x[a]), dpsi = pi * math::cos(pi * x[a]);
            for (int b = 0; b < Dim; ++b)
                if (b != a) {
                    dk *= math::sin(Scalar(2) * pi * x[b]);
                    dpsi *= math::sin(pi * x[b]);
                }
            grad_dot += dk * dpsi;
        }
        return -Scalar(Dim) * pi * pi * conductivity(c...) * exact(c...) + grad_dot;
    }
    /// g = Ψ on the boundary.
    template <class... C>
    Scalar boundary_value(C... c) const { return exact(c...); }
    /// True: Ψ is known.
    bool has_exact() const { return true; }
    /// Ψ = Π sin(π x_a).
    template <class... C>
        requires(sizeof...(C) == Dim)
    Scalar exact(C... c) const
    {
        const Scalar pi = math::pi<Scalar>();
        return (math::sin(pi * static_cast<Scalar>(c)) * ...);
    }
    /// "smooth-k" in 2D, "smooth-k-3D" in 3D.
    std::string name() const { return Dim == 2 ? "smooth-k" : "smooth-k-3D"; }
};

/// Two materials: k = 1 for x < ½ and k = k₂ for x ≥ ½, with
/// Ψ = sin(2πx) Π_{a>0} sin(π x_a) / k(x), continuous (zero on the interface) with a
/// continuous normal flux k ∂Ψ/∂x = 2π cos(2πx) Π sin(π x_a); f = −(Dim + 3) π² k Ψ is the
/// same on both sides.
template <class Scalar = double, int Dim = 2>
struct two_materials {
    static_assert(Dim == 2 || Dim == 3, "two_materials: dimension must be 2 or 3");
    /// Number of coordinates of a point: 2 or 3.
    static constexpr int dimension = Dim;
    /// The conductivity of the right half.
    Scalar k2 = Scalar(1000);

    /// The scene with right-half conductivity `right`.
    /// \throws invalid_parameter when `right` is not positive and finite
    explicit two_materials(Scalar right = Scalar(1000)) : k2(right)
    {
        if (!(right > Scalar(0)) || !math::isfinite(right))
            throw invalid_parameter("two_materials: k2 = " + to_text(right) + ", expected a positive finite conductivity");
    }

    /// k = 1 left of x = ½, k₂ from x = ½ on.
    template <class... C>
        requires(sizeof...(C) == Dim - 1)
    Scalar conductivity(Scalar x, C...) const { return x < Scalar(0.5) ? Scalar(1) : k2; }
    /// f = −(Dim + 3) π² sin(2πx) Π_{a>0} sin(π x_a).
    template <class... C>
        requires(sizeof...(C) == Dim - 1)
    Scalar source(Scalar x, C... c) const
    {
        const Scalar pi = math::pi<Scalar>();
        return -Scalar(Dim + 3) * pi * pi * math::sin(Scalar(2) * pi * x) * (math::sin(pi * static_cast<Scalar>(c)) * ...);
    }
    /// g = Ψ on the boundary.
    template <class... C>
    Scalar boundary_value(C... c) const { return exact(c...); }
    /// True: Ψ is known.
    bool has_exact() const { return true; }
    /// Ψ = sin(2πx) Π_{a>0} sin(π x_a) / k(x).
    template <class... C>
        requires(sizeof...(C) == Dim - 1)
    Scalar exact(Scalar x, C... c) const
    {
        const Scalar pi = math::pi<Scalar>();
        const Scalar k = x < Scalar(0.5) ? Scalar(1) : k2;
        return math::sin(Scalar(2) * pi * x) * (math::sin(pi * static_cast<Scalar>(c)) * ...) / k;
    }
    /// "two-materials" in 2D, "two-materials-3D" in 3D.
    std::string name() const { return Dim == 2 ? "two-materials" : "two-materials-3D"; }
};

} // namespace sphaml::scene
