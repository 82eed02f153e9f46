#pragma once
/// \file
/// What a scene is: a domain (the unit square here), a source f with ∇²Ψ = f (Eq. 1),
/// Dirichlet values g on the boundary and, when known, the exact solution Ψ.
///
/// A scene type provides
/// \code
///   Scalar source(Scalar x, Scalar y) const;          // f
///   Scalar boundary_value(Scalar x, Scalar y) const;  // g
///   bool   has_exact() const;
///   Scalar exact(Scalar x, Scalar y) const;           // Ψ, only called when has_exact()
///   std::string name() const;
/// \endcode
/// `function_scene` builds one from lambdas.

#include <functional>
#include <string>
#include <utility>

namespace sphaml::scene {

/// A scene assembled from callables.
template <class Scalar = double>
class function_scene {
public:
    using function = std::function<Scalar(Scalar, Scalar)>;

    /// \param exact  may be empty when Ψ is unknown
    function_scene(std::string name, function source, function boundary_value, function exact = {})
        : name_(std::move(name)), source_(std::move(source)), boundary_(std::move(boundary_value)),
          exact_(std::move(exact))
    {
    }

    Scalar source(Scalar x, Scalar y) const { return source_(x, y); }
    Scalar boundary_value(Scalar x, Scalar y) const { return boundary_(x, y); }
    bool has_exact() const { return static_cast<bool>(exact_); }
    Scalar exact(Scalar x, Scalar y) const { return exact_(x, y); }
    std::string name() const { return name_; }

private:
    std::string name_;
    function source_, boundary_, exact_;
};

} // namespace sphaml::scene
