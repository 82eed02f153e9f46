#pragma once
/// \file
/// Hybrid Gauss–Seidel: Gauss–Seidel inside each thread's block of rows, Jacobi across blocks.

#include <omp.h>

#include <cstdint>
#include <vector>

#include "../sparse/csr_matrix.hpp"
#include "../sparse/spmv.hpp"
#include "../sparse/vector_ops.hpp"
#include "gauss_seidel.hpp"

namespace sphaml::smoother {

/// The rows are split into as many contiguous blocks as there are threads; a row reads the
/// new values of its own block and the values of the previous iterate for other blocks (as
/// hypre's relax_type 3 / 6). Unlike the paper's G-S-S no value crosses blocks during a sweep,
/// so the result is reproducible for a given thread count — but it depends on that count,
/// and at 1 thread it is plain lexicographic Gauss–Seidel. `symmetric` adds a backward sweep.
template <class Scalar = double, class Index = std::int32_t>
class hybrid_gauss_seidel {
public:
    struct params {
        bool symmetric = false;
        void validate() const {}
    };
    using matrix = sparse::csr_matrix<Scalar, Index>;

    hybrid_gauss_seidel() = default;
    hybrid_gauss_seidel(const matrix& a, params prm = {})
        : prm_(prm), previous_(static_cast<std::size_t>(a.rows())), change_(static_cast<std::size_t>(a.rows()))
    {
    }

    Scalar sweep(const matrix& a, const std::vector<Scalar>& b, std::vector<Scalar>& x) const
    {
        Scalar change = relax(a, b, x, false);
        if (prm_.symmetric) change += relax(a, b, x, true);
        return change;
    }

    Scalar sweep_backward(const matrix& a, const std::vector<Scalar>& b, std::vector<Scalar>& x) const
    {
        return relax(a, b, x, true);
    }

    /// The first forward sweep from x = 0: only a row's own-block entries left of the diagonal
    /// are non-zero (other blocks still hold the zero iterate), so they alone are read; equal to
    /// sweep() on a zeroed x to the last bit. A symmetric sweep adds its backward half as usual.
    void sweep_from_zero(const matrix& a, const std::vector<Scalar>& b, std::vector<Scalar>& x) const
    {
        for_each_block(a.rows(), [&](std::int64_t lo, std::int64_t hi) { detail::forward_rows_from_zero(a, b, x, lo, hi); });
        if (prm_.symmetric) relax(a, b, x, true);
    }

    /// sweep_from_zero, then r = b − A x. A forward (non-symmetric) sweep leaves row i's
    /// equation holding over its own block's j ≤ i, so r_i sums only the entries right of the
    /// diagonal and those of earlier blocks: one pass over A for both instead of one and a half.
    void sweep_from_zero(const matrix& a, const std::vector<Scalar>& b, std::vector<Scalar>& x,
                         std::vector<Scalar>& r) const
    {
        sweep_from_zero(a, b, x);
        if (prm_.symmetric) { // the backward half changed x everywhere: the full residual
            sparse::residual(a, b, x, r);
            return;
        }
        for_each_block(a.rows(), [&](std::int64_t lo, std::int64_t hi) { detail::residual_rows_after_forward(a, x, r, lo, lo, hi); });
    }

    /// sweep(), then r = b − A x. A forward (non-symmetric) sweep leaves row i's equation
    /// holding with the new values of its own block's j ≤ i and the old values elsewhere, so
    /// r_i = −Σ a_ij δ_j over the entries right of the diagonal and those of earlier blocks.
    void sweep_and_residual(const matrix& a, const std::vector<Scalar>& b, std::vector<Scalar>& x,
                            std::vector<Scalar>& r) const
    {
        if (prm_.symmetric) { // the backward half changed x everywhere: the full residual
            sweep(a, b, x);
            sparse::residual(a, b, x, r);
            return;
        }
        relax(a, b, x, false, true);
        for_each_block(a.rows(), [&](std::int64_t lo, std::int64_t hi) {
            detail::residual_rows_after_forward(a, delta_, r, lo, lo, hi);
        });
    }

    const params& parameters() const { return prm_; }
    static const char* name() { return "hybrid-gs"; }

private:
    /// One thread per block of rows (one block below 2048 rows: not worth a fork).
    template <class Body>
    static void for_each_block(std::int64_t n, Body body)
    {
        const int threads = n < 2048 ? 1 : omp_get_max_threads();
#pragma omp parallel num_threads(threads)
        {
            const std::int64_t t = omp_get_thread_num(), nt = omp_get_num_threads();
            body(n * t / nt, n * (t + 1) / nt);
        }
    }

    /// One sweep; `keep_delta` stores each row's update in delta_ (and then returns 0).
    Scalar relax(const matrix& a, const std::vector<Scalar>& b, std::vector<Scalar>& x, bool backward,
                 bool keep_delta = false) const
    {
        if (keep_delta && delta_.size() != x.size()) delta_.resize(x.size());
        const auto& rp = a.row_ptr();
        const auto& ci = a.col_idx();
        const auto& v = a.values();
        const auto& d = a.diagonal();
        const std::int64_t n = a.rows();
        const int threads = n < 2048 ? 1 : omp_get_max_threads(); // small levels: not worth a fork
        if (threads > 1) previous_ = x;
#pragma omp parallel num_threads(threads)
        {
            const std::int64_t t = omp_get_thread_num(), nt = omp_get_num_threads();
            const std::int64_t lo = n * t / nt, hi = n * (t + 1) / nt;
            const std::vector<Scalar>& outside = nt > 1 ? previous_ : x;
            auto row = [&](std::int64_t i) {
                Scalar s = b[i];
                for (auto k = rp[i]; k < rp[i + 1]; ++k) {
                    const auto j = static_cast<std::int64_t>(ci[k]);
                    s -= v[k] * (j >= lo && j < hi ? x[j] : outside[j]);
                }
                const Scalar delta = s / v[d[i]];
                x[i] += delta;
                if (keep_delta)
                    delta_[i] = delta;
                else
                    change_[i] = delta * delta;
            };
            if (backward)
                for (std::int64_t i = hi - 1; i >= lo; --i) row(i);
            else
                for (std::int64_t i = lo; i < hi; ++i) row(i);
        }
        if (keep_delta) return Scalar(0);
        return sparse::detail::deterministic_sum<Scalar>(n, [&](std::int64_t i) { return change_[i]; });
    }

    params prm_{};
    mutable std::vector<Scalar> previous_, change_;
    mutable std::vector<Scalar> delta_; // the last update, for sweep_and_residual (on first use)
};

} // namespace sphaml::smoother
