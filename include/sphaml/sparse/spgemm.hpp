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

template <class Scalar, class Index>
csr_matrix<Scalar, Index> spgemm(const csr_matrix<Scalar, Index>& a, const csr_matrix<Scalar, Index>& b)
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
        std::vector<std::int64_t> pos(static_cast<std::size_t>(cols), -1);
        std::vector<std::pair<Index, Scalar>> row;
#pragma omp for schedule(dynamic, 256)
        for (std::int64_t i = 0; i < rows; ++i) {
            row.clear();
            for (auto ka = arp[i]; ka < arp[i + 1]; ++ka) {
                const auto r = aci[ka];
                const Scalar aval = av[ka];
                for (auto kb = brp[r]; kb < brp[r + 1]; ++kb) {
                    const auto c = bci[kb];
                    if (pos[c] < 0) {
                        pos[c] = static_cast<std::int64_t>(row.size());
                        row.emplace_back(c, aval * bv[kb]);
                    } else {
                        row[static_cast<std::size_t>(pos[c])].second += aval * bv[kb];
                    }
                }
            }
            for (const auto& e : row) pos[e.first] = -1;
            std::sort(row.begin(), row.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
            auto out = rp[i];
            for (const auto& e : row) {
                ci[out] = e.first;
                v[out] = e.second;
                ++out;
            }
        }
    }
    return csr_matrix<Scalar, Index>::from_trusted(static_cast<Index>(rows), static_cast<Index>(cols), std::move(rp),
                                                   std::move(ci), std::move(v));
}

} // namespace sphaml::sparse
