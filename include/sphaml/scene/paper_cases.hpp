#pragma once
/// \file
/// The paper's two scenes on the unit square (C1-2Ds, C2-2Ds) and their extensions to the
/// unit cube (C1-3D, C2-3D), all with Dirichlet values taken from Ψ.

#include <cstddef>
#include <string>

#include "../core/scalar.hpp"
#include "../sph/point.hpp"
#include "axis_product.hpp"

namespace sphaml::scene {

/// C1, Eq. (2): polynomial source. With g(t) = t² − t⁴, Ψ = −Π_a g(x_a)
/// (2D: Ψ = (x² − x⁴)(y⁴ − y²)), and f = ∇²Ψ = −2 Σ_a (1 − 6 x_a²) Π_{b≠a} x_b² (1 − x_b²)
/// (g'' = 2 − 12 t²), which in 2D is Eq. (2) term for term.
template <class Scalar = double, int Dim = 2>
struct c1_polynomial {
    /// Number of coordinates of a point.
    static constexpr int dimension = Dim;
    /// A point of the scene.
    using point_type = sph::point<Scalar, Dim>;

    /// f = ∇²Ψ at x.
    Scalar source(const point_type& x) const
    {
        Scalar sum = Scalar(0);
        for (std::size_t a = 0; a < x.size(); ++a) {
            Scalar term = Scalar(1) - Scalar(6) * (x[a] * x[a]);
            for (std::size_t b = 0; b < x.size(); ++b)
                if (b != a) term = term * (x[b] * x[b]) * (Scalar(1) - x[b] * x[b]);
            sum += term;
        }
        return Scalar(-2) * sum;
    }
    /// g = Ψ on the boundary.
    Scalar boundary_value(const point_type& x) const { return exact(x); }
    /// True: Ψ is known.
    bool has_exact() const { return true; }
    /// Ψ = −Π_a (x_a² − x_a⁴).
    Scalar exact(const point_type& x) const
    {
        Scalar psi = -g(x[0]);
        for (std::size_t a = 1; a < x.size(); ++a) psi *= g(x[a]);
        return psi;
    }
    /// "C1" in 2D, "C1-3D" in 3D.
    std::string name() const { return dimension_name("C1", Dim); }

private:
    static Scalar g(Scalar t) { const Scalar t2 = t * t; return t2 - t2 * t2; }
};

/// C2, Eq. (3): trigonometric source f = Π sin(π x_a);
/// 2D: Ψ = −sin(πx) sin(πy) / (2π²); 3D: Ψ = −sin(πx) sin(πy) sin(πz) / (3π²).
template <class Scalar = double, int Dim = 2>
struct c2_trigonometric {
    /// Number of coordinates of a point.
    static constexpr int dimension = Dim;
    /// A point of the scene.
    using point_type = sph::point<Scalar, Dim>;

    /// f = Π sin(π x_a) at x.
    Scalar source(const point_type& x) const
    {
        const Scalar pi = math::pi<Scalar>();
        return axis_product(x, [pi](Scalar t) { return math::sin(pi * t); });
    }
    /// Ψ = 0 on the boundary (the paper's value; sin(π) rounds to 1.2e-16, not 0).
    Scalar boundary_value(const point_type&) const { return Scalar(0); }
    /// True: Ψ is known.
    bool has_exact() const { return true; }
    /// Ψ = −f / (Dim π²) at x.
    Scalar exact(const point_type& x) const
    {
        return -source(x) / (Scalar(Dim) * math::pi<Scalar>() * math::pi<Scalar>());
    }
    /// "C2" in 2D, "C2-3D" in 3D.
    std::string name() const { return dimension_name("C2", Dim); }
};

} // namespace sphaml::scene
