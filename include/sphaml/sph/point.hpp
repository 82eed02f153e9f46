#pragma once
/// \file
/// The point type of every dimension: Dim coordinates, and the few operations a kernel, a
/// neighbour search or a scene needs, written once with loops over the axes.

#include <array>
#include <cstddef>
#include <string>

#include "../core/scalar.hpp"

namespace sphaml::sph {

/// A position (or an offset x_i − x_j) in Dim dimensions. A plain array, so that code holding
/// its particles as `std::array<double, 3>` passes them as they are, and `p[a]` is axis a.
template <class Scalar, int Dim>
using point = std::array<Scalar, static_cast<std::size_t>(Dim)>;

/// a − b, axis by axis.
template <class Scalar, std::size_t Dim>
std::array<Scalar, Dim> difference(const std::array<Scalar, Dim>& a, const std::array<Scalar, Dim>& b)
{
    std::array<Scalar, Dim> d;
    for (std::size_t k = 0; k < Dim; ++k) d[k] = a[k] - b[k];
    return d;
}

/// a · b.
template <class Scalar, std::size_t Dim>
Scalar dot(const std::array<Scalar, Dim>& a, const std::array<Scalar, Dim>& b)
{
    Scalar s = Scalar(0);
    for (std::size_t k = 0; k < Dim; ++k) s += a[k] * b[k];
    return s;
}

/// |a|², summed in axis order (x first), as every distance in sphaml is.
template <class Scalar, std::size_t Dim>
Scalar squared_norm(const std::array<Scalar, Dim>& a)
{
    return dot(a, a);
}

/// One neighbour j of particle i: d = x_i − x_j and r = |d| (the squared distance while a
/// search reports it, |d| once a row's weights are computed).
template <class Scalar, int Dim>
struct neighbour {
    /// Index of the neighbour particle j.
    std::size_t j;
    /// x_i − x_j.
    point<Scalar, Dim> d;
    /// |x_i − x_j| (r² inside the search callbacks).
    Scalar r;
    /// Component a of x_i − x_j.
    Scalar offset(int a) const { return d[static_cast<std::size_t>(a)]; }
};

namespace detail {
/// "(x, y)" or "(x, y, z)" for messages.
template <class Point>
std::string point_text(const Point& p)
{
    std::string t = "(";
    for (std::size_t a = 0; a < p.size(); ++a) t += (a ? ", " : "") + to_text(p[a]);
    return t + ")";
}
} // namespace detail

} // namespace sphaml::sph
