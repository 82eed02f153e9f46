#pragma once
/// \file
/// A matrix or vector in another scalar type: the float copy that a single-precision hierarchy
/// is built from inside a double-precision Krylov method.

#include <string>
#include <utility>
#include <vector>

#include "../core/error.hpp"
#include "../core/scalar.hpp"
#include "csr_matrix.hpp"

namespace sphaml::sparse {

namespace detail {
/// A's values rounded to To. \throws invalid_matrix when one is not finite in To
template <class To, class From, class Index>
std::vector<To> values_in(const csr_matrix<From, Index>& a)
{
    std::vector<To> values(a.values().size());
    for (std::size_t k = 0; k < values.size(); ++k) {
        values[k] = static_cast<To>(a.values()[k]);
        if (!math::isfinite(values[k]))
            throw invalid_matrix("precision_cast: entry " + std::to_string(k) + " = " + to_text(a.values()[k]) +
                                 " is not finite in the narrower scalar");
    }
    return values;
}
} // namespace detail

/// A with its values rounded to To, the same pattern and diagonal index.
/// \throws invalid_matrix when a value is not finite in To (it overflows, e.g. |a_ij| > 3.4e38 for float)
template <class To, class From, class Index>
csr_matrix<To, Index> precision_cast(const csr_matrix<From, Index>& a)
{
    return csr_matrix<To, Index>(a.rows(), a.cols(), a.row_ptr(), a.col_idx(), detail::values_in<To>(a),
                                 a.rows() == a.cols() && a.has_diagonal_index());
}

/// precision_cast of a matrix whose storage may go: its row pointers and columns move over,
/// only the values are new (4 bytes an entry for float instead of 16 for a full copy), and `a`
/// is left empty.
/// \throws invalid_matrix when a value is not finite in To (`a` is then unchanged)
template <class To, class From, class Index>
csr_matrix<To, Index> precision_cast(csr_matrix<From, Index>&& a)
{
    auto values = detail::values_in<To>(a);
    const Index rows = a.rows(), cols = a.cols();
    const bool diagonal = rows == cols && a.has_diagonal_index();
    auto [row_ptr, col_idx] = std::move(a).release_pattern();
    return csr_matrix<To, Index>(rows, cols, std::move(row_ptr), std::move(col_idx), std::move(values), diagonal);
}

/// y = x rounded to To, entry by entry (y is resized).
template <class To, class From>
void precision_cast(const std::vector<From>& x, std::vector<To>& y)
{
    y.resize(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) y[i] = static_cast<To>(x[i]);
}

} // namespace sphaml::sparse
