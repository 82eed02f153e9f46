#pragma once
/// \file
/// Scenes built from callables. What a scene is (its members, and how the library reads them
/// through `source_at`, `boundary_value_at`, `exact_at`, `conductivity_at`) is in
/// sph/scene_concept.hpp, below the assembly.

#include <cstddef>
#include <functional>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>

#include "../sph/point.hpp"
#include "../sph/scene_concept.hpp"

namespace sphaml::scene {

/// A scene assembled from callables of a point, `f(const point&)`, or of its coordinates,
/// `f(x, y)` / `f(x, y, z)` (the form of earlier releases).
template <class Scalar = double, int Dim = 2>
class function_scene {
public:
    /// Number of coordinates of a point.
    static constexpr int dimension = Dim;
    /// A point of the scene.
    using point_type = sph::point<Scalar, Dim>;

    /// A function of a point, made from a callable of the point or of its Dim coordinates;
    /// empty when default-constructed.
    class function {
    public:
        function() = default;
        /// From a callable of the point or of its coordinates.
        template <class F>
            requires(!std::is_same_v<std::decay_t<F>, function> &&
                     (detail::invocable_with_coordinates<F, Scalar>(std::make_index_sequence<std::size_t(Dim)>{}) ||
                      std::is_invocable_v<const F&, const point_type&>))
        function(F f) // NOLINT: implicit, so that a lambda passes where a function is expected
        {
            // the coordinates first: a variadic `[](auto... c)` may only seem to take a point
            if constexpr (detail::invocable_with_coordinates<F, Scalar>(std::make_index_sequence<std::size_t(Dim)>{}))
                call_ = [f = std::move(f)](const point_type& p) { return static_cast<Scalar>(std::apply(f, p)); };
            else
                call_ = [f = std::move(f)](const point_type& p) { return static_cast<Scalar>(f(p)); };
        }
        /// The value at p.
        Scalar operator()(const point_type& p) const { return call_(p); }
        /// Whether a callable was given.
        explicit operator bool() const { return static_cast<bool>(call_); }

    private:
        std::function<Scalar(const point_type&)> call_;
    };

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
    Scalar source(const point_type& p) const { return source_(p); }
    /// g at the point.
    Scalar boundary_value(const point_type& p) const { return boundary_(p); }
    /// Whether Ψ is known (an `exact` was given).
    bool has_exact() const { return static_cast<bool>(exact_); }
    /// Ψ at the point (only when has_exact()).
    Scalar exact(const point_type& p) const { return exact_(p); }
    /// Whether a conductivity was given.
    bool has_conductivity() const { return static_cast<bool>(conductivity_); }
    /// k at the point (only when has_conductivity()).
    Scalar conductivity(const point_type& p) const { return conductivity_(p); }
    /// The name given at construction.
    std::string name() const { return name_; }

private:
    std::string name_;
    function source_, boundary_, exact_, conductivity_;
};

} // namespace sphaml::scene
