#pragma once
/// \file
/// The strong-connection graph S (row i lists S_i, Eq. 24) and its transpose Sᵀ (Eq. 25).

#include <cstdint>
#include <vector>

#include "../../sparse/transpose.hpp"

namespace sphaml::aml {

/// Row i of `s` lists the j ∈ S_i (the points that strongly influence i), in increasing
/// order; row i of `st` lists S_i^T (the points that depend strongly on i).
template <class Index>
struct strength_graph {
    /// Row pointers of s and st, as in CSR: n + 1 entries each.
    ///@{
    std::vector<std::int64_t> s_ptr, st_ptr;
    ///@}
    /// The points of each row of S and of Sᵀ, row after row.
    ///@{
    std::vector<Index> s, st;
    ///@}

    /// Number of points n.
    Index size() const { return static_cast<Index>(s_ptr.size() - 1); }
    /// First position of row i in s.
    std::int64_t s_begin(Index i) const { return s_ptr[i]; }
    /// One past the last position of row i in s.
    std::int64_t s_end(Index i) const { return s_ptr[i + 1]; }

    /// Builds st from s (in parallel, stable: every Sᵀ row is sorted).
    void build_transpose()
    {
        sparse::detail::transpose_rows<char>(size(), size(), s_ptr, s, nullptr, st_ptr, st, nullptr);
    }
};

} // namespace sphaml::aml
