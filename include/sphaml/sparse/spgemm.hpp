#pragma once
/// \file
/// Sparse matrix–matrix product C = A·B, row-parallel with a symbolic pass (row lengths)
/// and a numeric pass. Each output row is accumulated in the order of A's row and B's rows,
/// then sorted by column, so C is bit-identical at any thread count.

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "../core/error.hpp"
#include "csr_matrix.hpp"

namespace sphaml::sparse {

namespace detail {

/// C = A·B; with `sort_rows` false each row keeps its columns in order of first appearance —
/// deterministic, but not a valid csr_matrix for the rest of the library: only for an
/// intermediate product that is itself multiplied again (as R·A inside R·A·P), which saves
/// the sort that costs as much as the products themselves on short rows.
template <class Scalar, class Index>
csr_matrix<Scalar, Index> spgemm(const csr_matrix<Scalar, Index>& a, const csr_matrix<Scalar, Index>& b, bool sort_rows)
{
    if (a.cols() != b.rows())
        throw invalid_matrix("spgemm: shapes " + std::to_string(a.rows()) + " x " + std::to_string(a.cols()) +
                             " and " + std::to_string(b.rows()) + " x " + std::to_string(b.cols()) + " do not chain");
    const std::int64_t rows = a.rows(), cols = b.cols();
    const auto& arp = a.row_ptr();
    const auto& aci = a.col_idx();
    const auto& av = a.values();
    const auto& brp = b.row_ptr();
    const auto& bci = b.col_idx();
    const auto& bv = b.values();

    std::vector<std::int64_t> rp(static_cast<std::size_t>(rows) + 1, 0);
#pragma omp parallel
    {
        std::vector<std::int64_t> marker(static_cast<std::size_t>(cols), -1);
#pragma omp for schedule(dynamic, 256)
        for (std::int64_t i = 0; i < rows; ++i) {
            std::int64_t count = 0;
            for (auto ka = arp[i]; ka < arp[i + 1]; ++ka) {
                const auto r = aci[ka];
                for (auto kb = brp[r]; kb < brp[r + 1]; ++kb)
                    if (marker[bci[kb]] != i) {
                        marker[bci[kb]] = i;
                        ++count;
                    }
            }
            rp[i + 1] = count;
        }
    }
    for (std::int64_t i = 0; i < rows; ++i) rp[i + 1] += rp[i];

    std::vector<Index> ci(static_cast<std::size_t>(rp[rows]));
    std::vector<Scalar> v(ci.size());
#pragma omp parallel
    {
        // A dense accumulator per thread: one indirection per product instead of a lookup into
        // a (column, value) list; the row's columns are then sorted as plain integers.
        std::vector<std::int64_t> marker(static_cast<std::size_t>(cols), -1);
        std::vector<Scalar> acc(static_cast<std::size_t>(cols));
        std::vector<Index> row;
#pragma omp for schedule(dynamic, 256)
        for (std::int64_t i = 0; i < rows; ++i) {
            row.clear();
            for (auto ka = arp[i]; ka < arp[i + 1]; ++ka) {
                const auto r = aci[ka];
                const Scalar aval = av[ka];
                for (auto kb = brp[r]; kb < brp[r + 1]; ++kb) {
                    const auto c = bci[kb];
                    if (marker[c] != i) {
                        marker[c] = i;
                        row.push_back(c);
                        acc[c] = aval * bv[kb];
                    } else {
                        acc[c] += aval * bv[kb];
                    }
                }
            }
            if (sort_rows) std::sort(row.begin(), row.end());
            auto out = rp[i];
            for (const auto c : row) {
                ci[out] = c;
                v[out] = acc[c];
                ++out;
            }
        }
    }
    return csr_matrix<Scalar, Index>::from_trusted(static_cast<Index>(rows), static_cast<Index>(cols), std::move(rp),
                                                   std::move(ci), std::move(v));
}

} // namespace detail

/// C = A·B with sorted rows.
template <class Scalar, class Index>
csr_matrix<Scalar, Index> spgemm(const csr_matrix<Scalar, Index>& a, const csr_matrix<Scalar, Index>& b)
{
    return detail::spgemm(a, b, true);
}

} // namespace sphaml::sparse
