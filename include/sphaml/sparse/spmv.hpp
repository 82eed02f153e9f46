#pragma once
/// \file
/// Sparse matrix–vector products and residuals on csr_matrix (row-parallel, each row
/// summed in column order, so results do not depend on the thread count).

#include <cstdint>
#include <vector>

#include "csr_matrix.hpp"

namespace sphaml::sparse {

/// y ← A x
template <class Scalar, class Index>
void spmv(const csr_matrix<Scalar, Index>& a, const std::vector<Scalar>& x, std::vector<Scalar>& y)
{
    const auto& rp = a.row_ptr();
    const auto& ci = a.col_idx();
    const auto& v = a.values();
    const std::int64_t n = a.rows();
    y.resize(static_cast<std::size_t>(n));
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < n; ++i) {
        Scalar s = Scalar(0);
        for (auto k = rp[static_cast<std::size_t>(i)]; k < rp[static_cast<std::size_t>(i) + 1]; ++k)
            s += v[static_cast<std::size_t>(k)] * x[static_cast<std::size_t>(ci[static_cast<std::size_t>(k)])];
        y[static_cast<std::size_t>(i)] = s;
    }
}

/// r ← b − A x
template <class Scalar, class Index>
void residual(const csr_matrix<Scalar, Index>& a, const std::vector<Scalar>& b, const std::vector<Scalar>& x,
              std::vector<Scalar>& r)
{
    const auto& rp = a.row_ptr();
    const auto& ci = a.col_idx();
    const auto& v = a.values();
    const std::int64_t n = a.rows();
    r.resize(static_cast<std::size_t>(n));
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < n; ++i) {
        Scalar s = b[static_cast<std::size_t>(i)];
        for (auto k = rp[static_cast<std::size_t>(i)]; k < rp[static_cast<std::size_t>(i) + 1]; ++k)
            s -= v[static_cast<std::size_t>(k)] * x[static_cast<std::size_t>(ci[static_cast<std::size_t>(k)])];
        r[static_cast<std::size_t>(i)] = s;
    }
}

} // namespace sphaml::sparse
