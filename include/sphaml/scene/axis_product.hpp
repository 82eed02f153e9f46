#pragma once
/// \file
/// What the closed-form scenes are made of: Π_a f(x_a) over the axes of a point, and their
/// names per dimension.

#include <cstddef>
#include <string>

namespace sphaml::scene {

/// f(x_first) · (f(x_first+1) · ( … · f(x_last))), multiplied from the last axis inwards (the
/// order a fold `(f(c) * ...)` over the coordinates gives); 1 when first is past the last axis.
template <class Point, class F>
auto axis_product(const Point& x, F f, std::size_t first = 0)
{
    using Scalar = typename Point::value_type;
    if (first >= x.size()) return Scalar(1);
    Scalar product = f(x[x.size() - 1]);
    for (std::size_t a = x.size() - 1; a-- > first;) product = f(x[a]) * product;
    return product;
}

/// The scene name for dimension Dim: the paper's 2D name as it is, "-3D" appended otherwise.
inline std::string dimension_name(const std::string& base, int dim)
{
    return dim == 2 ? base : base + "-" + std::to_string(dim) + "D";
}

} // namespace sphaml::scene
