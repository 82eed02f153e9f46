#pragma once
/// \file
/// What a transient heat scene is, and the steady scene it is at one instant.
///
/// The equation along a particle's path (the Lagrangian form: the temperature travels with the
/// particle, diffusion is implicit) is dΨ/dt = ∇·(k ∇Ψ) + q. A transient scene provides, with
/// `point = sph::point<Scalar, Dim>`,
/// \code
///   Scalar source(const point& x, Scalar t) const;          // q, the heat source
///   Scalar boundary_value(const point& x, Scalar t) const;  // g on Dirichlet walls
///   Scalar initial_value(const point& x) const;             // Ψ(x, 0)
///   bool   has_exact() const;
///   Scalar exact(const point& x, Scalar t) const;           // Ψ, only called when has_exact()
///   std::string name() const;
/// \endcode
/// and optionally, as a steady scene does (sph/scene_concept.hpp), `conductivity(x)` (and
/// `has_conductivity()`), `is_neumann(x)` with `normal_flux(x, n, t)` (g_N = ∂Ψ/∂n, or the heat
/// flux −k ∂Ψ/∂n with `flux_kind()`), and `material_level_set(x)`. The walls do not move.

#include <array>
#include <concepts>
#include <cstddef>
#include <string>

#include "../sph/scene_concept.hpp"

namespace sphaml::transient {

/// Whether S is a transient heat scene in Dim dimensions.
template <class S, class Scalar, std::size_t Dim>
concept heat_scene = requires(const S& s, const std::array<Scalar, Dim>& x, Scalar t) {
    { s.source(x, t) } -> std::convertible_to<Scalar>;
    { s.boundary_value(x, t) } -> std::convertible_to<Scalar>;
    { s.initial_value(x) } -> std::convertible_to<Scalar>;
    { s.has_exact() } -> std::convertible_to<bool>;
    { s.exact(x, t) } -> std::convertible_to<Scalar>;
    { s.name() } -> std::convertible_to<std::string>;
};

/// The steady scene of a step ending at time t, as the assembly reads it: ∇·(k ∇ψ) = f with
/// f = −q(·, t) (the time term is added to the assembled rows), g and g_N at t, Ψ(·, t) as its
/// exact solution. It references the transient scene, which must outlive it.
template <class Scene, class Scalar, int Dim>
class frozen_scene {
public:
    /// Number of coordinates of a point.
    static constexpr int dimension = Dim;
    /// A point.
    using point = std::array<Scalar, static_cast<std::size_t>(Dim)>;

    /// The scene s at time t.
    frozen_scene(const Scene& s, Scalar t) : s_(&s), t_(t) {}

    /// f = −q(x, t).
    Scalar source(const point& x) const { return -static_cast<Scalar>(s_->source(x, t_)); }
    /// g(x, t).
    Scalar boundary_value(const point& x) const { return static_cast<Scalar>(s_->boundary_value(x, t_)); }
    /// Whether Ψ is known.
    bool has_exact() const { return s_->has_exact(); }
    /// Ψ(x, t).
    Scalar exact(const point& x) const { return static_cast<Scalar>(s_->exact(x, t_)); }
    /// The transient scene's name.
    std::string name() const { return s_->name(); }

    /// k(x), where the scene has one.
    Scalar conductivity(const point& x) const
        requires scene::has_conductivity_member<Scene, Scalar, static_cast<std::size_t>(Dim)>
    {
        return scene::conductivity_at(*s_, x);
    }
    /// Whether k is switched on, where the scene can switch it.
    bool has_conductivity() const
        requires requires(const Scene& s) { s.has_conductivity(); }
    {
        return s_->has_conductivity();
    }
    /// Whether the wall particle at x is Neumann.
    bool is_neumann(const point& x) const
        requires requires(const Scene& s, const point& p, Scalar t) {
            { s.is_neumann(p) } -> std::convertible_to<bool>;
            { s.normal_flux(p, p, t) } -> std::convertible_to<Scalar>;
        }
    {
        return s_->is_neumann(x);
    }
    /// The scene's Neumann datum at (x, t).
    Scalar normal_flux(const point& x, const point& n) const
        requires requires(const Scene& s, const point& p, Scalar t) {
            { s.normal_flux(p, p, t) } -> std::convertible_to<Scalar>;
        }
    {
        return static_cast<Scalar>(s_->normal_flux(x, n, t_));
    }
    /// What normal_flux returns (∂Ψ/∂n unless the scene says heat flux).
    scene::flux_datum flux_kind() const { return scene::flux_kind_of(*s_); }
    /// The material interface's level set, where the scene has one.
    Scalar material_level_set(const point& x) const
        requires scene::has_material_level_set<Scene, Scalar, static_cast<std::size_t>(Dim)>
    {
        return static_cast<Scalar>(s_->material_level_set(x));
    }
    /// Whether the level set is given, where the scene can say.
    bool has_material_interface() const
        requires requires(const Scene& s) { s.has_material_interface(); }
    {
        return s_->has_material_interface();
    }

private:
    const Scene* s_;
    Scalar t_;
};

} // namespace sphaml::transient
