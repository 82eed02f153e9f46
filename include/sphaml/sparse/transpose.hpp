#pragma once
/// \file
/// CSR transpose (for R = Pᵀ and the strength graph's Sᵀ), parallel and deterministic:
/// entries of each output row keep the order of their source rows, so columns come out
/// sorted and the result is bit-identical at any thread count.

#include <omp.h>

#include <cstdint>
#include <vector>

#include "../core/prefault.hpp"
#include "csr_matrix.hpp"

namespace sphaml::sparse {

namespace detail {

/// The transpose of the `rows` × `cols` pattern (rp, ci) with sorted rows, into (tp, tc), and
/// of the values v into tv when v is not null. Thread t owns the output rows (input columns)
/// of one contiguous range and scans every input row, skipping by its first and last column
/// a row that has none in the range: for the banded matrices of a particle lattice each
/// thread reads little beyond its own part.
template <class Scalar, class Index>
void transpose_rows(std::int64_t rows, std::int64_t cols, const std::vector<std::int64_t>& rp,
                    const std::vector<Index>& ci, const Scalar* v, std::vector<std::int64_t>& tp,
                    std::vector<Index>& tc, std::vector<Scalar>* tv)
{
    const std::int64_t nnz = rp[static_cast<std::size_t>(rows)];
    tp.clear();
    sphaml::detail::resize_prefaulted(tp, static_cast<std::size_t>(cols) + 1);
    tc.clear();
    sphaml::detail::resize_prefaulted(tc, static_cast<std::size_t>(nnz));
    if (tv) {
        tv->clear();
        sphaml::detail::resize_prefaulted(*tv, static_cast<std::size_t>(nnz));
    }
    auto next = sphaml::detail::prefaulted_vector<std::int64_t>(static_cast<std::size_t>(cols));
    const int requested = nnz < (std::int64_t(1) << 16) ? 1 : omp_get_max_threads();
    std::vector<std::int64_t> thread_total(static_cast<std::size_t>(requested) + 1, 0);
#pragma omp parallel num_threads(requested)
    {
        const std::int64_t t = omp_get_thread_num(), nt = omp_get_num_threads();
        const std::int64_t lo = cols * t / nt, hi = cols * (t + 1) / nt;
        // Calls f(i, k) for the entries of row i with a column in [lo, hi), rows in order.
        auto for_own_entries = [&](auto f) {
            for (std::int64_t i = 0; i < rows; ++i) {
                const auto b = rp[i], e = rp[i + 1];
                if (b == e || ci[e - 1] < lo || ci[b] >= hi) continue;
                if (ci[b] >= lo && ci[e - 1] < hi) {
                    for (auto k = b; k < e; ++k) f(i, k);
                } else {
                    for (auto k = b; k < e; ++k)
                        if (ci[k] >= lo && ci[k] < hi) f(i, k);
                }
            }
        };
        for_own_entries([&](std::int64_t, std::int64_t k) { ++tp[ci[k] + 1]; });
        std::int64_t running = 0;
        for (std::int64_t c = lo; c < hi; ++c) {
            running += tp[c + 1];
            tp[c + 1] = running;
        }
        thread_total[t + 1] = running;
#pragma omp barrier
#pragma omp single
        for (std::int64_t u = 0; u < nt; ++u) thread_total[u + 1] += thread_total[u];
        // (the implicit barrier of single publishes the offsets)
        const std::int64_t offset = thread_total[t];
        for (std::int64_t c = lo; c < hi; ++c) {
            tp[c + 1] += offset;
            next[c] = c == lo ? offset : tp[c];
        }
        for_own_entries([&](std::int64_t i, std::int64_t k) {
            const auto pos = next[ci[k]]++;
            tc[pos] = static_cast<Index>(i);
            if (tv) (*tv)[pos] = v[k];
        });
    }
}

} // namespace detail

/// Aᵀ, with sorted columns and, when square with every a_ii stored, its diagonal index.
template <class Scalar, class Index>
csr_matrix<Scalar, Index> transpose(const csr_matrix<Scalar, Index>& a)
{
    std::vector<std::int64_t> tp;
    std::vector<Index> tc;
    std::vector<Scalar> tv;
    detail::transpose_rows(a.rows(), a.cols(), a.row_ptr(), a.col_idx(), a.values().data(), tp, tc, &tv);
    return csr_matrix<Scalar, Index>::from_trusted(static_cast<Index>(a.cols()), static_cast<Index>(a.rows()),
                                                   std::move(tp), std::move(tc), std::move(tv));
}

} // namespace sphaml::sparse
