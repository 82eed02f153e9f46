#pragma once
/// \file
/// Manufactured solutions of the transient heat equation along the particles' paths:
/// the source q = ∂Ψ/∂t + u·∇Ψ − ∇·(k ∇Ψ) computed from Ψ(x, t), k(x) and the prescribed velocity
/// u(x, t) by automatic differentiation in (x, t), so that dΨ/dt = ∇·(k ∇Ψ) + q holds along every
/// path and the error is known at every step.

#include <array>
#include <cstddef>
#include <functional>
#include <string>
#include <utility>

#include "../core/second_order_dual.hpp"
#include "../sph/scene_concept.hpp"

namespace sphaml::transient {

/// A transient heat scene (heat_scene.hpp) of the manufactured solution Ψ in a medium of
/// conductivity k, on particles that move with `Motion`'s velocity.
/// \tparam Psi    a callable template: Psi(const std::array<T, Dim>& x, T t) -> T for T = Scalar
///                and T = math::second_order_dual<Scalar, Dim + 1> (write `using std::exp;` and
///                call exp unqualified, so that both find their function)
/// \tparam K      the same for k(x); a K that returns a constant gives ∇k = 0
/// \tparam Motion has `point velocity(const point& x, Scalar t) const` (prescribed_motion.hpp)
/// \code
///   auto psi = [](const auto& x, auto t) { using std::exp; return exp(-t) * (x[0] * x[0] + x[1]); };
///   auto k = [](const auto&) { return 1.0; };
///   transient::manufactured_heat<double, 2, decltype(psi), decltype(k), transient::vortex<double, 2>>
///       s("mine", psi, k, transient::vortex<double, 2>{0.5});
/// \endcode
template <class Scalar, int Dim, class Psi, class K, class Motion>
class manufactured_heat {
public:
    /// Number of coordinates of a point.
    static constexpr int dimension = Dim;
    /// A point.
    using point = std::array<Scalar, static_cast<std::size_t>(Dim)>;
    /// The dual number of (x, t): variables 0 … Dim − 1 are the axes, Dim is the time.
    using dual = math::second_order_dual<Scalar, Dim + 1>;

    /// \param name          what name() returns
    /// \param psi           Ψ(x, t)
    /// \param conductivity  k(x)
    /// \param motion        the particles' velocity u(x, t), which enters q through u·∇Ψ
    /// \param uses_k        false: the scene has no conductivity (dΨ/dt = ∇²Ψ + q)
    manufactured_heat(std::string name, Psi psi, K conductivity, Motion motion, bool uses_k = true)
        : name_(std::move(name)), psi_(std::move(psi)), k_(std::move(conductivity)), motion_(std::move(motion)),
          uses_k_(uses_k)
    {
    }

    /// Neumann walls where `is_neumann(x)` holds at a boundary particle (none by default).
    /// \param is_neumann whether the boundary particle at x carries a Neumann condition
    /// \param datum      what normal_flux returns: ∂Ψ/∂n, or the heat flux −k ∂Ψ/∂n
    void set_neumann(std::function<bool(const point&)> is_neumann,
                     scene::flux_datum datum = scene::flux_datum::normal_derivative)
    {
        neumann_ = std::move(is_neumann);
        datum_ = datum;
    }

    /// q = ∂Ψ/∂t + u·∇Ψ − ∇·(k ∇Ψ).
    Scalar source(const point& x, Scalar t) const
    {
        const auto d = duals_of(x, t);
        const dual p = psi_(spatial(d), d[Dim]);
        const point u = motion_.velocity(x, t);
        Scalar q = p.gradient[Dim];
        Scalar laplacian = Scalar(0);
        for (int a = 0; a < Dim; ++a) {
            q += u[static_cast<std::size_t>(a)] * p.gradient[a];
            laplacian += p.hessian[a][a];
        }
        if (!uses_k_) return q - laplacian;
        const dual k = k_(spatial(d));
        Scalar grad_dot = Scalar(0);
        for (int a = 0; a < Dim; ++a) grad_dot += k.gradient[a] * p.gradient[a];
        return q - (k.value * laplacian + grad_dot);
    }
    /// g = Ψ(x, t).
    Scalar boundary_value(const point& x, Scalar t) const { return exact(x, t); }
    /// Ψ(x, 0).
    Scalar initial_value(const point& x) const { return exact(x, Scalar(0)); }
    /// Always true.
    bool has_exact() const { return true; }
    /// Ψ(x, t).
    Scalar exact(const point& x, Scalar t) const { return psi_(x, t); }
    /// Whether the scene carries k (as constructed).
    bool has_conductivity() const { return uses_k_; }
    /// k(x).
    Scalar conductivity(const point& x) const { return k_(x); }
    /// Whether the wall particle at x is Neumann.
    bool is_neumann(const point& x) const { return neumann_ && neumann_(x); }
    /// ∇Ψ(x, t) · n, or −k ∇Ψ · n for a heat-flux datum.
    Scalar normal_flux(const point& x, const point& n, Scalar t) const
    {
        const auto d = duals_of(x, t);
        const dual p = psi_(spatial(d), d[Dim]);
        Scalar g = Scalar(0);
        for (int a = 0; a < Dim; ++a) g += p.gradient[a] * n[static_cast<std::size_t>(a)];
        if (datum_ == scene::flux_datum::heat_flux) g *= -(uses_k_ ? k_(x) : Scalar(1));
        return g;
    }
    /// What normal_flux returns.
    scene::flux_datum flux_kind() const { return datum_; }
    /// The name given at construction.
    std::string name() const { return name_; }
    /// The motion the source was made for.
    const Motion& motion() const { return motion_; }

private:
    static std::array<dual, Dim + 1> duals_of(const point& x, Scalar t)
    {
        std::array<dual, Dim + 1> d;
        for (int a = 0; a < Dim; ++a)
            d[static_cast<std::size_t>(a)] = math::variable<Dim + 1>(x[static_cast<std::size_t>(a)], a);
        d[Dim] = math::variable<Dim + 1>(t, Dim);
        return d;
    }
    static std::array<dual, Dim> spatial(const std::array<dual, Dim + 1>& d)
    {
        std::array<dual, Dim> x;
        for (std::size_t a = 0; a < static_cast<std::size_t>(Dim); ++a) x[a] = d[a];
        return x;
    }

    std::string name_;
    Psi psi_;
    K k_;
    Motion motion_;
    bool uses_k_ = true;
    std::function<bool(const point&)> neumann_;
    scene::flux_datum datum_ = scene::flux_datum::normal_derivative;
};

} // namespace sphaml::transient
