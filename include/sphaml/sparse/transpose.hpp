#pragma once
/// \file
/// CSR transpose (for R = Pᵀ), deterministic: entries of each output row keep the order of
/// their source rows, so columns come out sorted.

#include <cstdint>
#include <vector>

#include "../core/prefault.hpp"

#include "csr_matrix.hpp"

namespace sphaml::sparse {

template <class Scalar, class Index>
csr_matrix<Scalar, Index> transpose(const csr_matrix<Scalar, Index>& a)
{
    const std::int64_t rows = a.rows(), cols = a.cols();
    const auto& rp = a.row_ptr();
    const auto& ci = a.col_idx();
    const auto& v = a.values();
    auto tp = sphaml::detail::prefaulted_vector<std::int64_t>(static_cast<std::size_t>(cols) + 1);
    for (std::int64_t k = 0; k < a.nonzeros(); ++k) ++tp[ci[k] + 1];
    for (std::int64_t c = 0; c < cols; ++c) tp[c + 1] += tp[c];
    auto tc = sphaml::detail::prefaulted_vector<Index>(static_cast<std::size_t>(a.nonzeros()));
    auto tv = sphaml::detail::prefaulted_vector<Scalar>(tc.size());
    std::vector<std::int64_t> fill(tp.begin(), tp.end() - 1);
    for (std::int64_t i = 0; i < rows; ++i)
        for (auto k = rp[i]; k < rp[i + 1]; ++k) {
            const auto pos = fill[ci[k]]++;
            tc[pos] = static_cast<Index>(i);
            tv[pos] = v[k];
        }
    return csr_matrix<Scalar, Index>::from_trusted(static_cast<Index>(cols), static_cast<Index>(rows), std::move(tp),
                                                   std::move(tc), std::move(tv));
}

} // namespace sphaml::sparse
