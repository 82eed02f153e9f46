#pragma once
/// \file
/// Heat-conduction scenes beyond the paper, ∇·(k ∇Ψ) = f on the unit square or cube: a
/// smooth conductivity field and two materials with a jump (Dirichlet values from Ψ), and
/// walls x = 0 and x = 1 that are insulated or heated (Neumann data ∂Ψ/∂n from Ψ; the other
/// walls Dirichlet).

#include <array>
#include <cstddef>
#include <string>

#include "../core/error.hpp"
#include "../core/scalar.hpp"
#include "../sph/point.hpp"
#include "axis_product.hpp"

namespace sphaml::scene {

/// A smooth conductivity, k = 1 + ½ Π sin(2π x_a) (between ½ and 3/2), with
/// Ψ = Π sin(π x_a) and f = k ∇²Ψ + ∇k · ∇Ψ.
template <class Scalar = double, int Dim = 2>
struct smooth_conductivity {
    /// Number of coordinates of a point.
    static constexpr int dimension = Dim;
    /// A point of the scene.
    using point_type = sph::point<Scalar, Dim>;

    /// k = 1 + ½ Π sin(2π x_a).
    Scalar conductivity(const point_type& x) const
    {
        const Scalar two_pi = Scalar(2) * math::pi<Scalar>();
        return Scalar(1) + Scalar(0.5) * axis_product(x, [two_pi](Scalar t) { return math::sin(two_pi * t); });
    }
    /// f = ∇·(k ∇Ψ) = k ∇²Ψ + ∇k · ∇Ψ.
    Scalar source(const point_type& x) const
    {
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
        return -Scalar(Dim) * pi * pi * conductivity(x) * exact(x) + grad_dot;
    }
    /// g = Ψ on the boundary.
    Scalar boundary_value(const point_type& x) const { return exact(x); }
    /// True: Ψ is known.
    bool has_exact() const { return true; }
    /// Ψ = Π sin(π x_a).
    Scalar exact(const point_type& x) const
    {
        const Scalar pi = math::pi<Scalar>();
        return axis_product(x, [pi](Scalar t) { return math::sin(pi * t); });
    }
    /// "smooth-k" in 2D, "smooth-k-3D" in 3D.
    std::string name() const { return dimension_name("smooth-k", Dim); }
};

/// Two materials: k = 1 for x < ½ and k = k₂ for x ≥ ½, with
/// Ψ = sin(2πx) Π_{a>0} sin(π x_a) / k(x), continuous (zero on the interface) with a
/// continuous normal flux k ∂Ψ/∂x = 2π cos(2πx) Π sin(π x_a); f = −(Dim + 3) π² k Ψ is the
/// same on both sides.
template <class Scalar = double, int Dim = 2>
struct two_materials {
    /// Number of coordinates of a point.
    static constexpr int dimension = Dim;
    /// A point of the scene.
    using point_type = sph::point<Scalar, Dim>;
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
    Scalar conductivity(const point_type& x) const { return x[0] < Scalar(0.5) ? Scalar(1) : k2; }
    /// f = −(Dim + 3) π² sin(2πx) Π_{a>0} sin(π x_a).
    Scalar source(const point_type& x) const
    {
        const Scalar pi = math::pi<Scalar>();
        return -Scalar(Dim + 3) * pi * pi * math::sin(Scalar(2) * pi * x[0]) * sine_product(x);
    }
    /// g = Ψ on the boundary.
    Scalar boundary_value(const point_type& x) const { return exact(x); }
    /// True: Ψ is known.
    bool has_exact() const { return true; }
    /// Ψ = sin(2πx) Π_{a>0} sin(π x_a) / k(x).
    Scalar exact(const point_type& x) const
    {
        const Scalar pi = math::pi<Scalar>();
        const Scalar k = x[0] < Scalar(0.5) ? Scalar(1) : k2;
        return math::sin(Scalar(2) * pi * x[0]) * sine_product(x) / k;
    }
    /// "two-materials" in 2D, "two-materials-3D" in 3D.
    std::string name() const { return dimension_name("two-materials", Dim); }
    /// The interface as a level set, φ = x − ½ (for the interface_fit treatment).
    Scalar material_level_set(const point_type& x) const { return x[0] - Scalar(0.5); }

private:
    static Scalar sine_product(const point_type& x) // Π_{a>0} sin(π x_a)
    {
        const Scalar pi = math::pi<Scalar>();
        return axis_product(x, [pi](Scalar t) { return math::sin(pi * t); }, 1);
    }
};

namespace detail {
/// Neumann on the walls x = 0 and x = 1 away from the other walls (whose particles, the
/// edges and corners included, keep Dirichlet values).
template <class Scalar, std::size_t Dim>
bool on_x_wall(const std::array<Scalar, Dim>& x)
{
    if (x[0] != Scalar(0) && x[0] != Scalar(1)) return false;
    for (std::size_t a = 1; a < Dim; ++a)
        if (x[a] == Scalar(0) || x[a] == Scalar(1)) return false;
    return true;
}
} // namespace detail

/// Insulated walls: Ψ = cos(πx) Π_{a>0} sin(π x_a), so ∂Ψ/∂x = 0 on x = 0 and x = 1 (Neumann,
/// g_N = 0) and Ψ = 0 on the other walls (Dirichlet); f = ∇²Ψ = −Dim π² Ψ.
template <class Scalar = double, int Dim = 2>
struct insulated_walls {
    /// Number of coordinates of a point.
    static constexpr int dimension = Dim;
    /// A point of the scene.
    using point_type = sph::point<Scalar, Dim>;

    /// f = −Dim π² Ψ.
    Scalar source(const point_type& x) const
    {
        return -Scalar(Dim) * math::pi<Scalar>() * math::pi<Scalar>() * exact(x);
    }
    /// g = Ψ on the Dirichlet walls.
    Scalar boundary_value(const point_type& x) const { return exact(x); }
    /// The walls x = 0 and x = 1 (without their edges) are Neumann.
    bool is_neumann(const point_type& x) const { return detail::on_x_wall(x); }
    /// g_N = ∇Ψ · n (zero on x = 0 and x = 1).
    Scalar normal_flux(const point_type& x, const point_type& n) const
    {
        return gradient_dot(x, n);
    }
    /// True: Ψ is known.
    bool has_exact() const { return true; }
    /// Ψ = cos(πx) Π_{a>0} sin(π x_a).
    Scalar exact(const point_type& x) const
    {
        const Scalar pi = math::pi<Scalar>();
        return math::cos(pi * x[0]) * axis_product(x, [pi](Scalar t) { return math::sin(pi * t); }, 1);
    }
    /// "insulated" in 2D, "insulated-3D" in 3D.
    std::string name() const { return dimension_name("insulated", Dim); }

private:
    static Scalar gradient_dot(const point_type& x, const point_type& n)
    {
        const Scalar pi = math::pi<Scalar>();
        Scalar sum = Scalar(0);
        for (std::size_t a = 0; a < Dim; ++a) {
            Scalar d = pi * (a == 0 ? -math::sin(pi * x[0]) : math::cos(pi * x[a]));
            for (std::size_t b = 0; b < Dim; ++b)
                if (b != a) d *= b == 0 ? math::cos(pi * x[0]) : math::sin(pi * x[b]);
            sum += d * n[a];
        }
        return sum;
    }
};

/// Every wall insulated: Ψ = Π cos(π x_a), ∂Ψ/∂n = 0 on the whole boundary, f = −Dim π² Ψ
/// (∫ f dV = 0, so the data balance); Ψ is fixed only up to a constant, so the scene asks
/// for the mean-zero normalisation.
template <class Scalar = double, int Dim = 2>
struct insulated_box {
    /// Number of coordinates of a point.
    static constexpr int dimension = Dim;
    /// A point of the scene.
    using point_type = sph::point<Scalar, Dim>;

    /// f = −Dim π² Ψ.
    Scalar source(const point_type& x) const
    {
        return -Scalar(Dim) * math::pi<Scalar>() * math::pi<Scalar>() * exact(x);
    }
    /// No Dirichlet wall: never called by the assembly.
    Scalar boundary_value(const point_type& x) const { return exact(x); }
    /// Every boundary particle is Neumann.
    bool is_neumann(const point_type&) const { return true; }
    /// g_N = 0.
    Scalar normal_flux(const point_type&, const point_type&) const { return Scalar(0); }
    /// True: solved up to a constant, with the mean removed.
    bool mean_zero() const { return true; }
    /// True: Ψ is known (up to the constant the comparison removes).
    bool has_exact() const { return true; }
    /// Ψ = Π cos(π x_a).
    Scalar exact(const point_type& x) const
    {
        const Scalar pi = math::pi<Scalar>();
        return axis_product(x, [pi](Scalar t) { return math::cos(pi * t); });
    }
    /// "insulated-box" in 2D, "insulated-box-3D" in 3D.
    std::string name() const { return dimension_name("insulated-box", Dim); }
};

/// A heated wall: Ψ = eˣ Π_{a>0} sin(x_a), with the flux ∂Ψ/∂n = ∓Ψ prescribed on x = 0 and
/// x = 1 (Neumann, non-zero) and Ψ on the other walls (Dirichlet);
/// f = ∇²Ψ = (2 − Dim) Ψ (harmonic in 2D).
template <class Scalar = double, int Dim = 2>
struct heated_wall {
    /// Number of coordinates of a point.
    static constexpr int dimension = Dim;
    /// A point of the scene.
    using point_type = sph::point<Scalar, Dim>;

    /// f = (2 − Dim) Ψ.
    Scalar source(const point_type& x) const { return Scalar(2 - Dim) * exact(x); }
    /// g = Ψ on the Dirichlet walls.
    Scalar boundary_value(const point_type& x) const { return exact(x); }
    /// The walls x = 0 and x = 1 (without their edges) are Neumann.
    bool is_neumann(const point_type& x) const { return detail::on_x_wall(x); }
    /// g_N = ∇Ψ · n.
    Scalar normal_flux(const point_type& x, const point_type& n) const
    {
        Scalar sum = Scalar(0);
        for (std::size_t a = 0; a < Dim; ++a) {
            Scalar d = math::exp(x[0]);
            for (std::size_t b = 1; b < Dim; ++b) d *= b == a ? math::cos(x[b]) : math::sin(x[b]);
            sum += d * n[a];
        }
        return sum;
    }
    /// True: Ψ is known.
    bool has_exact() const { return true; }
    /// Ψ = eˣ Π_{a>0} sin(x_a).
    Scalar exact(const point_type& x) const
    {
        return math::exp(x[0]) * axis_product(x, [](Scalar t) { return math::sin(t); }, 1);
    }
    /// "heated-wall" in 2D, "heated-wall-3D" in 3D.
    std::string name() const { return dimension_name("heated-wall", Dim); }
};

} // namespace sphaml::scene
