#pragma once
/// \file
/// What a scene is, as the assembly reads it: a source f with ∇²Ψ = f (Eq. 1), Dirichlet
/// values g on the boundary and, when known, the exact solution Ψ, all at points.
///
/// A scene type provides, with `point = sph::point<Scalar, Dim>` (a `std::array`),
/// \code
///   Scalar source(const point& x) const;          // f
///   Scalar boundary_value(const point& x) const;  // g
///   bool   has_exact() const;
///   Scalar exact(const point& x) const;           // Ψ, only called when has_exact()
///   std::string name() const;
/// \endcode
/// (the form of earlier releases, with the coordinates as separate arguments,
/// `source(Scalar x, Scalar y)`, is still accepted: the `*_at` functions below call either).
/// A scene with a conductivity k(x) > 0, so that the equation is ∇·(k ∇Ψ) = f, also provides
/// \code
///   Scalar conductivity(const point& x) const;    // k
///   bool   has_conductivity() const;              // optional: false switches k off
/// \endcode
/// and a scene without the member assembles the constant-conductivity operator as before.
/// A scene with Neumann walls also provides
/// \code
///   bool   is_neumann(const point& x) const;                   // at a boundary particle
///   Scalar normal_flux(const point& x, const point& n) const;  // g_N = ∂Ψ/∂n, n outward
/// \endcode
/// (a boundary particle where is_neumann holds becomes an unknown; the others keep their
/// Dirichlet value). In a medium with a conductivity, g_N stays the normal derivative of Ψ; a
/// scene whose data are heat fluxes q = −k ∂Ψ/∂n (out of the domain through the wall) says so
/// with `flux_datum flux_kind() const { return flux_datum::heat_flux; }`, and its normal_flux
/// then returns q. A scene with Neumann data on every wall also says `bool mean_zero() const`
/// to be solved up to a constant (the data must balance: ∫ f dV = ∮ g_N dS).
///
/// This header is below the assembly (sph/ reads scenes through it); the scenes themselves,
/// `function_scene` and the paper's cases, are in scene/.

#include <array>
#include <concepts>
#include <cstddef>
#include <tuple>
#include <type_traits>
#include <utility>

namespace sphaml::scene {

namespace detail {
/// T, once per axis in a pack expansion.
template <std::size_t, class T>
using per_axis = T;
/// Whether F can be called with Dim coordinates of type Scalar.
template <class F, class Scalar, std::size_t... Axis>
constexpr bool invocable_with_coordinates(std::index_sequence<Axis...>)
{
    return std::is_invocable_v<const F&, per_axis<Axis, Scalar>...>;
}
/// by_coordinates(x, y[, z]) where it takes the coordinates (the form of earlier releases, which
/// an unconstrained `template <class... C> source(C... c)` may only seem to share with the point
/// form), by_point(p) otherwise; both return types are SFINAE-friendly.
template <class Scalar, class Point, class ByCoordinates, class ByPoint>
Scalar call_at(const Point& p, ByCoordinates by_coordinates, ByPoint by_point)
{
    if constexpr (invocable_with_coordinates<ByCoordinates, Scalar>(std::make_index_sequence<std::tuple_size_v<Point>>{}))
        return static_cast<Scalar>(std::apply(by_coordinates, p));
    else return static_cast<Scalar>(by_point(p));
}
/// Whether S has conductivity(point) or conductivity(x, y[, z]).
template <class S, class Scalar, std::size_t Dim, std::size_t... Axis>
constexpr bool conductive_scene(std::index_sequence<Axis...>)
{
    return requires(const S& s, const std::array<Scalar, Dim>& p) {
        { s.conductivity(p) } -> std::convertible_to<Scalar>;
    } || requires(const S& s, per_axis<Axis, Scalar>... c) {
        { s.conductivity(c...) } -> std::convertible_to<Scalar>;
    };
}
template <class S, class Scalar, std::size_t Dim>
concept conductive = conductive_scene<S, Scalar, Dim>(std::make_index_sequence<Dim>{});
template <class S>
concept switchable_conductivity = requires(const S& s) {
    { s.has_conductivity() } -> std::convertible_to<bool>;
};
} // namespace detail

/// f at a point.
template <class Scene, class Scalar, std::size_t Dim>
Scalar source_at(const Scene& s, const std::array<Scalar, Dim>& p)
{
    return detail::call_at<Scalar>(
        p, [&s](auto... c) -> decltype(s.source(c...)) { return s.source(c...); },
        [&s](const auto& x) -> decltype(s.source(x)) { return s.source(x); });
}
/// g at a point.
template <class Scene, class Scalar, std::size_t Dim>
Scalar boundary_value_at(const Scene& s, const std::array<Scalar, Dim>& p)
{
    return detail::call_at<Scalar>(
        p, [&s](auto... c) -> decltype(s.boundary_value(c...)) { return s.boundary_value(c...); },
        [&s](const auto& x) -> decltype(s.boundary_value(x)) { return s.boundary_value(x); });
}
/// Ψ at a point (only when s.has_exact()).
template <class Scene, class Scalar, std::size_t Dim>
Scalar exact_at(const Scene& s, const std::array<Scalar, Dim>& p)
{
    return detail::call_at<Scalar>(
        p, [&s](auto... c) -> decltype(s.exact(c...)) { return s.exact(c...); },
        [&s](const auto& x) -> decltype(s.exact(x)) { return s.exact(x); });
}

/// Whether Scene has Neumann walls (is_neumann and normal_flux on points of Dim coordinates).
template <class Scene, class Scalar, std::size_t Dim>
inline constexpr bool has_neumann_walls = requires(const Scene& s, const std::array<Scalar, Dim>& x) {
    { s.is_neumann(x) } -> std::convertible_to<bool>;
    { s.normal_flux(x, x) } -> std::convertible_to<Scalar>;
};

/// Whether the boundary particle at x carries a Neumann condition (false for a scene without
/// Neumann walls).
template <class Scene, class Scalar, std::size_t Dim>
bool is_neumann_at(const Scene& s, const std::array<Scalar, Dim>& x)
{
    if constexpr (has_neumann_walls<Scene, Scalar, Dim>) return s.is_neumann(x);
    else return false;
}

/// What a scene's normal_flux returns at a Neumann wall.
enum class flux_datum {
    normal_derivative, ///< g_N = ∂Ψ/∂n, n the outward normal (the default)
    heat_flux,         ///< q = −k ∂Ψ/∂n, the heat flowing out through the wall (k = 1 without a conductivity)
};

/// The scene's flux_kind(), or normal_derivative for a scene without the member.
template <class Scene>
flux_datum flux_kind_of(const Scene& s)
{
    if constexpr (requires { { s.flux_kind() } -> std::convertible_to<flux_datum>; }) return s.flux_kind();
    else return flux_datum::normal_derivative;
}

/// g_N = ∂Ψ/∂n at the wall point x with outward normal n, where the conductivity is k: the
/// scene's datum itself, or −q/k for a heat-flux scene.
template <class Scene, class Scalar, std::size_t Dim>
Scalar normal_derivative_at(const Scene& s, const std::array<Scalar, Dim>& x, const std::array<Scalar, Dim>& n,
                            Scalar k)
{
    const Scalar datum = static_cast<Scalar>(s.normal_flux(x, n));
    return flux_kind_of(s) == flux_datum::heat_flux ? -datum / k : datum;
}

/// Whether the scene asks for the mean-zero normalisation (a member mean_zero() that says
/// true): a problem with Neumann data on every wall is then solved up to its mean instead of
/// refused as singular.
template <class Scene>
bool asks_mean_zero(const Scene& s)
{
    if constexpr (requires { { s.mean_zero() } -> std::convertible_to<bool>; }) return s.mean_zero();
    else return false;
}

/// Whether Scene gives its material interface as a level set,
/// `Scalar material_level_set(const point& x) const`: φ < 0 in one material,
/// φ > 0 in the other, |∇φ| > 0 where k jumps (the interface_fit treatment needs it).
template <class Scene, class Scalar, std::size_t Dim>
inline constexpr bool has_material_level_set = requires(const Scene& s, const std::array<Scalar, Dim>& x) {
    { s.material_level_set(x) } -> std::convertible_to<Scalar>;
};

/// Whether the scene's material_level_set is there and, where it has `has_material_interface()`,
/// that says true.
template <class Scalar, std::size_t Dim, class Scene>
bool gives_material_level_set(const Scene& s)
{
    if constexpr (!has_material_level_set<Scene, Scalar, Dim>) return false;
    else if constexpr (requires { { s.has_material_interface() } -> std::convertible_to<bool>; })
        return s.has_material_interface();
    else return true;
}

/// Whether Scene has a conductivity member for points of Dim coordinates.
template <class Scene, class Scalar, std::size_t Dim>
inline constexpr bool has_conductivity_member = detail::conductive<Scene, Scalar, Dim>;

/// Whether the scene's equation carries a conductivity: it has the member, and its
/// has_conductivity(), where it has one, says true.
template <class Scalar, std::size_t Dim, class Scene>
bool uses_conductivity(const Scene& s)
{
    if constexpr (!has_conductivity_member<Scene, Scalar, Dim>) return false;
    else if constexpr (detail::switchable_conductivity<Scene>) return s.has_conductivity();
    else return true;
}

/// k at a point (only for a scene with the member).
template <class Scene, class Scalar, std::size_t Dim>
Scalar conductivity_at(const Scene& s, const std::array<Scalar, Dim>& p)
{
    return detail::call_at<Scalar>(
        p, [&s](auto... c) -> decltype(s.conductivity(c...)) { return s.conductivity(c...); },
        [&s](const auto& x) -> decltype(s.conductivity(x)) { return s.conductivity(x); });
}

} // namespace sphaml::scene
