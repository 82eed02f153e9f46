#pragma once
/// \file
/// Manufactured solutions: a scene whose source, wall values and Neumann data are computed
/// from Ψ and k by automatic differentiation (core/second_order_dual.hpp), so that no source is
/// derived by hand. f = ∇·(k ∇Ψ) = k ∇²Ψ + ∇k · ∇Ψ, g = Ψ on Dirichlet walls, g_N = ∇Ψ · n on
/// Neumann walls.

#include <array>
#include <cstddef>
#include <functional>
#include <string>
#include <utility>

#include "../core/second_order_dual.hpp"
#include "scene.hpp"

namespace sphaml::scene {

/// A scene of the manufactured solution Ψ in a medium of conductivity k.
/// \tparam Psi    a callable template: Psi(const std::array<T, Dim>& x) -> T for T = Scalar
///                and T = math::second_order_dual<Scalar, Dim> (write `using std::sin;` and call
///                sin unqualified, so that both find their function)
/// \tparam K      the same for k; a K that returns a constant gives ∇k = 0
/// \code
///   auto psi = [](const auto& x) { using std::sin; return sin(3 * x[0]) * x[1] * x[1]; };
///   auto k = [](const auto& x) { return 1 + x[0] * x[1]; };
///   scene::manufactured_solution<double, 2, decltype(psi), decltype(k)> s("mine", psi, k);
///   s.set_neumann([](const std::array<double, 2>& x) { return x[0] == 0.0; });
/// \endcode
template <class Scalar, int Dim, class Psi, class K>
class manufactured_solution {
public:
    /// Number of coordinates of a point.
    static constexpr int dimension = Dim;
    /// A point.
    using point = std::array<Scalar, static_cast<std::size_t>(Dim)>;
    /// The dual number the fields are differentiated with.
    using dual = math::second_order_dual<Scalar, Dim>;

    /// \param name          what name() returns
    /// \param psi           Ψ
    /// \param conductivity  k
    /// \param uses_k        false: the scene has no conductivity (∇²Ψ = f), whatever k says
    manufactured_solution(std::string name, Psi psi, K conductivity, bool uses_k = true)
        : name_(std::move(name)), psi_(std::move(psi)), k_(std::move(conductivity)), uses_k_(uses_k)
    {
    }

    /// Neumann walls where `is_neumann(x)` holds at a boundary particle (none by default).
    /// \param is_neumann whether the boundary particle at x carries a Neumann condition
    /// \param mean_zero  true when every wall is Neumann (solved up to the mean)
    /// \param datum      what normal_flux returns: ∂Ψ/∂n, or the heat flux −k ∂Ψ/∂n
    void set_neumann(std::function<bool(const point&)> is_neumann, bool mean_zero = false,
                     flux_datum datum = flux_datum::normal_derivative)
    {
        neumann_ = std::move(is_neumann);
        mean_zero_ = mean_zero;
        datum_ = datum;
    }

    /// The material interface as a level set φ (k jumps where φ = 0), for the interface_fit
    /// treatment; none by default.
    void set_interface(std::function<Scalar(const point&)> level_set) { level_set_ = std::move(level_set); }
    /// Whether set_interface gave a level set.
    bool has_material_interface() const { return static_cast<bool>(level_set_); }
    /// φ at x (only when has_material_interface()).
    Scalar material_level_set(const point& x) const { return level_set_(x); }

    /// f = ∇·(k ∇Ψ) (∇²Ψ without a conductivity).
    Scalar source(const point& x) const
    {
        const auto d = duals_of(x);
        const dual p = psi_(d);
        if (!uses_k_) return p.laplacian();
        const dual k = k_(d);
        Scalar grad_dot = Scalar(0);
        for (int a = 0; a < Dim; ++a) grad_dot += k.gradient[a] * p.gradient[a];
        return k.value * p.laplacian() + grad_dot;
    }
    /// g = Ψ.
    Scalar boundary_value(const point& x) const { return exact(x); }
    /// Always true.
    bool has_exact() const { return true; }
    /// Ψ.
    Scalar exact(const point& x) const { return psi_(x); }
    /// Whether the scene carries k (as constructed).
    bool has_conductivity() const { return uses_k_; }
    /// k.
    Scalar conductivity(const point& x) const { return k_(x); }
    /// Whether the wall particle at x is Neumann.
    bool is_neumann(const point& x) const { return neumann_ && neumann_(x); }
    /// ∇Ψ · n, or −k ∇Ψ · n for a heat-flux datum.
    Scalar normal_flux(const point& x, const point& n) const
    {
        const dual p = psi_(duals_of(x));
        Scalar g = Scalar(0);
        for (int a = 0; a < Dim; ++a) g += p.gradient[a] * n[static_cast<std::size_t>(a)];
        if (datum_ == flux_datum::heat_flux) g *= -(uses_k_ ? k_(x) : Scalar(1));
        return g;
    }
    /// What normal_flux returns.
    flux_datum flux_kind() const { return datum_; }
    /// Whether every wall is Neumann and ψ is fixed by its mean.
    bool mean_zero() const { return mean_zero_; }
    /// The name given at construction.
    std::string name() const { return name_; }
    /// ∇Ψ at x (for checks of interface fluxes).
    point gradient(const point& x) const
    {
        const dual p = psi_(duals_of(x));
        point g{};
        for (int a = 0; a < Dim; ++a) g[static_cast<std::size_t>(a)] = p.gradient[a];
        return g;
    }

private:
    static std::array<dual, Dim> duals_of(const point& x)
    {
        std::array<dual, Dim> d;
        for (int a = 0; a < Dim; ++a) d[static_cast<std::size_t>(a)] = math::variable<Dim>(x[static_cast<std::size_t>(a)], a);
        return d;
    }

    std::string name_;
    Psi psi_;
    K k_;
    bool uses_k_ = true;
    std::function<bool(const point&)> neumann_;
    std::function<Scalar(const point&)> level_set_;
    bool mean_zero_ = false;
    flux_datum datum_ = flux_datum::normal_derivative;
};

} // namespace sphaml::scene
