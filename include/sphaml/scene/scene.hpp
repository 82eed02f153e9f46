#pragma once
/// \file
/// What a scene is: a domain (the unit square or cube here), a source f with ∇²Ψ = f
/// (Eq. 1), Dirichlet values g on the boundary and, when known, the exact solution Ψ.
///
/// A 2D scene type provides
/// \code
///   Scalar source(Scalar x, Scalar y) const;          // f
///   Scalar boundary_value(Scalar x, Scalar y) const;  // g
///   bool   has_exact() const;
///   Scalar exact(Scalar x, Scalar y) const;           // Ψ, only called when has_exact()
///   std::string name() const;
/// \endcode
/// and a 3D one the same with (x, y, z). A scene with a conductivity k(x) > 0, so that the
/// equation is ∇·(k ∇Ψ) = f, also provides
/// \code
///   Scalar conductivity(Scalar x, Scalar y) const;    // k
///   bool   has_conductivity() const;                  // optional: false switches k off
/// \endcode
/// and a scene without the member assembles the constant-conductivity operator as before.
/// A scene with Neumann walls also provides, with points and normals as arrays,
/// \code
///   bool   is_neumann(const std::array<Scalar, Dim>& x) const;   // at a boundary particle
///   Scalar normal_flux(const std::array<Scalar, Dim>& x,
///                      const std::array<Scalar, Dim>& n) const;   // g_N = ∂Ψ/∂n, n outward
/// \endcode
/// (a boundary particle where is_neumann holds becomes an unknown; the others keep their
/// Dirichlet value). In a medium with a conductivity, g_N stays the normal derivative of Ψ; a
/// scene whose data are heat fluxes q = −k ∂Ψ/∂n (out of the domain through the wall) says so
/// with `flux_datum flux_kind() const { return flux_datum::heat_flux; }`, and its normal_flux
/// then returns q. A scene with Neumann data on every wall also says `bool mean_zero() const`
/// to be solved up to a constant (the data must balance: ∫ f dV = ∮ g_N dS).
/// `function_scene` builds one from lambdas; the library calls them through `source_at`,
/// `boundary_value_at`, `exact_at` and `conductivity_at`.

#include <array>
#include <concepts>
#include <cstddef>
#include <functional>
#include <string>
#include <tuple>
#include <utility>

namespace sphaml::scene {

namespace detail {
template <int Dim, class Scalar>
struct point_function;
template <class Scalar>
struct point_function<2, Scalar> {
    using type = std::function<Scalar(Scalar, Scalar)>;
};
template <class Scalar>
struct point_function<3, Scalar> {
    using type = std::function<Scalar(Scalar, Scalar, Scalar)>;
};
} // namespace detail

/// f at a point given as an array of its coordinates.
template <class Scene, class Scalar, std::size_t Dim>
Scalar source_at(const Scene& s, const std::array<Scalar, Dim>& p)
{
    return std::apply([&s](auto... c) { return s.source(c...); }, p);
}
/// g at a point.
template <class Scene, class Scalar, std::size_t Dim>
Scalar boundary_value_at(const Scene& s, const std::array<Scalar, Dim>& p)
{
    return std::apply([&s](auto... c) { return s.boundary_value(c...); }, p);
}
/// Ψ at a point (only when s.has_exact()).
template <class Scene, class Scalar, std::size_t Dim>
Scalar exact_at(const Scene& s, const std::array<Scalar, Dim>& p)
{
    return std::apply([&s](auto... c) { return s.exact(c...); }, p);
}

namespace detail {
template <class S, class Scalar>
concept conductive_2d = requires(const S& s, Scalar x) {
    { s.conductivity(x, x) } -> std::convertible_to<Scalar>;
};
template <class S, class Scalar>
concept conductive_3d = requires(const S& s, Scalar x) {
    { s.conductivity(x, x, x) } -> std::convertible_to<Scalar>;
};
template <class S>
concept switchable_conductivity = requires(const S& s) {
    { s.has_conductivity() } -> std::convertible_to<bool>;
};
} // namespace detail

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
/// `Scalar material_level_set(const std::array<Scalar, Dim>& x) const`: φ < 0 in one material,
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
inline constexpr bool has_conductivity_member =
    Dim == 2 ? detail::conductive_2d<Scene, Scalar> : detail::conductive_3d<Scene, Scalar>;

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
    return std::apply([&s](auto... c) { return s.conductivity(c...); }, p);
}

/// A scene assembled from callables of (x, y) in 2D or (x, y, z) in 3D.
template <class Scalar = double, int Dim = 2>
class function_scene {
    static_assert(Dim == 2 || Dim == 3, "function_scene: dimension must be 2 or 3");

public:
    /// Number of coordinates of a point: 2 or 3.
    static constexpr int dimension = Dim;
    /// A std::function of (x, y) in 2D or (x, y, z) in 3D.
    using function = typename detail::point_function<Dim, Scalar>::type;

    /// A scene from f, g and, when known, Ψ and k.
    /// \param name            what name() returns
    /// \param source          f
    /// \param boundary_value  g, the Dirichlet values
    /// \param exact           may be empty when Ψ is unknown
    /// \param conductivity    k; empty (the default) for ∇²Ψ = f
    function_scene(std::string name, function source, function boundary_value, function exact = {},
                   function conductivity = {})
        : name_(std::move(name)), source_(std::move(source)), boundary_(std::move(boundary_value)),
          exact_(std::move(exact)), conductivity_(std::move(conductivity))
    {
    }

    /// f at the point.
    template <class... C>
        requires(sizeof...(C) == Dim)
    Scalar source(C... c) const { return source_(c...); }
    /// g at the point.
    template <class... C>
        requires(sizeof...(C) == Dim)
    Scalar boundary_value(C... c) const { return boundary_(c...); }
    /// Whether Ψ is known (an `exact` was given).
    bool has_exact() const { return static_cast<bool>(exact_); }
    /// Ψ at the point (only when has_exact()).
    template <class... C>
        requires(sizeof...(C) == Dim)
    Scalar exact(C... c) const { return exact_(c...); }
    /// Whether a conductivity was given.
    bool has_conductivity() const { return static_cast<bool>(conductivity_); }
    /// k at the point (only when has_conductivity()).
    template <class... C>
        requires(sizeof...(C) == Dim)
    Scalar conductivity(C... c) const { return conductivity_(c...); }
    /// The name given at construction.
    std::string name() const { return name_; }

private:
    std::string name_;
    function source_, boundary_, exact_, conductivity_;
};

} // namespace sphaml::scene
