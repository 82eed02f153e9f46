#pragma once
/// \file
/// The strong-connection graph S (row i lists S_i, Eq. 24) and its transpose Sᵀ (Eq. 25).

#include <cstdint>
#include <vector>

#include "../../core/prefault.hpp"

namespace sphaml::aml {

/// Row i of `s` lists the j ∈ S_i (the points that strongly influence i), in increasing
/// order; row i of `st` lists S_i^T (the points that depend strongly on i).
template <class Index>
struct strength_graph {
    std::vector<std::int64_t> s_ptr, st_ptr;
    std::vector<Index> s, st;

    Index size() const { return static_cast<Index>(s_ptr.size() - 1); }
    std::int64_t s_begin(Index i) const { return s_ptr[i]; }
    std::int64_t s_end(Index i) const { return s_ptr[i + 1]; }

    /// Builds st from s (stable, so every Sᵀ row is sorted).
    void build_transpose()
    {
        const std::int64_t n = size();
        st_ptr.clear();
        sphaml::detail::resize_prefaulted(st_ptr, static_cast<std::size_t>(n) + 1);
        for (auto j : s) ++st_ptr[j + 1];
        for (std::int64_t i = 0; i < n; ++i) st_ptr[i + 1] += st_ptr[i];
        sphaml::detail::resize_prefaulted(st, s.size());
        std::vector<std::int64_t> fill(st_ptr.begin(), st_ptr.end() - 1);
        for (std::int64_t i = 0; i < n; ++i)
            for (auto k = s_ptr[i]; k < s_ptr[i + 1]; ++k) st[fill[s[k]]++] = static_cast<Index>(i);
    }
};

} // namespace sphaml::aml
