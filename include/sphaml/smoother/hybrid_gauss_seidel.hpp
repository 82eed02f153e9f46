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
    /// Parameters of hybrid Gauss–Seidel.
    struct params {
        bool symmetric = false; ///< a backward sweep after each forward one
        /// A is symmetric: a sweep's residual is passed on along each updated row (see
        /// gauss_seidel::params::symmetric_matrix).
        bool symmetric_matrix = false;
        /// Nothing to check.
        void validate() const {}
    };
    /// The matrix type it smooths.
    using matrix = sparse::csr_matrix<Scalar, Index>;

    hybrid_gauss_seidel() = default;
    /// Set-up for A: how far its rows reach left and right of the diagonal (for the sweeps that
    /// also give the residual) and work vectors.
    hybrid_gauss_seidel(const matrix& a, params prm = {})
        : prm_(prm), reach_(detail::upper_reach(a)), lower_reach_(detail::lower_reach(a)),
          previous_(static_cast<std::size_t>(a.rows())), change_(static_cast<std::size_t>(a.rows()))
    {
    }

    /// One forward sweep in place and, with params::symmetric, a backward one; returns
    /// Σ_i (x_i^new − x_i^old)², summed over both.
    Scalar sweep(const matrix& a, const std::vector<Scalar>& b, std::vector<Scalar>& x) const
    {
        Scalar change = relax(a, b, x, false);
        if (prm_.symmetric) change += relax(a, b, x, true);
        return change;
    }

    /// One backward sweep in place (each block's rows in reverse order); returns
    /// Σ_i (x_i^new − x_i^old)².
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
    /// diagonal and those of earlier blocks, taken a bandwidth behind the sweep from cache
    /// (rows coupled to other blocks after a barrier): about one pass over A for both.
    void sweep_from_zero(const matrix& a, const std::vector<Scalar>& b, std::vector<Scalar>& x,
                         std::vector<Scalar>& r) const
    {
        if (prm_.symmetric) { // the residual from the backward half's update
            for_each_block(a.rows(),
                           [&](std::int64_t lo, std::int64_t hi) { detail::forward_rows_from_zero(a, b, x, lo, hi); });
            sweep_backward_and_residual(a, b, x, r);
            return;
        }
        // From zero the update is x itself, here and in the other blocks.
        sweep_with_residual<false>(a, r, x, [&](std::int64_t lo, std::int64_t, std::int64_t i) {
            detail::forward_row_from_zero(a, b, x, lo, i);
            return x[i];
        });
    }

    /// sweep(), then r = b − A x. A forward sweep leaves row i's equation holding with the new
    /// values of its own block's j ≤ i and the old values elsewhere, so r_i = −Σ a_ij δ_j over
    /// the entries right of the diagonal and those of earlier blocks (as above).
    void sweep_and_residual(const matrix& a, const std::vector<Scalar>& b, std::vector<Scalar>& x,
                            std::vector<Scalar>& r) const
    {
        if (prm_.symmetric) {
            relax(a, b, x, false);
            sweep_backward_and_residual(a, b, x, r);
            return;
        }
        relax_with_residual<false>(a, b, x, r);
    }

    /// sweep_backward(), then r = b − A x: a backward sweep leaves row i's equation holding
    /// with the new values of its own block's j ≥ i and the old values elsewhere, so
    /// r_i = −Σ a_ij δ_j over the entries left of the diagonal and those of later blocks, taken
    /// a bandwidth behind the sweep (rows coupled to other blocks after a barrier). x equals
    /// sweep_backward()'s to the last bit.
    void sweep_backward_and_residual(const matrix& a, const std::vector<Scalar>& b, std::vector<Scalar>& x,
                                     std::vector<Scalar>& r) const
    {
        relax_with_residual<true>(a, b, x, r);
    }

    /// The parameters it was set up with.
    const params& parameters() const { return prm_; }
    /// Its short name in messages and tests: "hybrid-gs".
    static const char* name() { return "hybrid-gs"; }

private:
    /// One block below 2048 rows (not worth a fork), else one per thread.
    static int block_threads(std::int64_t n) { return n < 2048 ? 1 : omp_get_max_threads(); }

    /// One thread per block of rows.
    template <class Body>
    static void for_each_block(std::int64_t n, Body body)
    {
#pragma omp parallel num_threads(block_threads(n))
        {
            const std::int64_t t = omp_get_thread_num(), nt = omp_get_num_threads();
            body(n * t / nt, n * (t + 1) / nt);
        }
    }

    /// A forward or backward sweep by update_row(lo, hi, i), which returns δ_i and leaves it in
    /// delta[i], with the residual from the updates (detail::sweep_block_with_residual, or
    /// detail::sweep_block_scattering_residual on a symmetric A); rows coupled to other blocks
    /// wait for a barrier.
    template <bool Backward, class UpdateRow>
    void sweep_with_residual(const matrix& a, std::vector<Scalar>& r, const std::vector<Scalar>& delta,
                             UpdateRow update_row) const
    {
        for_each_block(a.rows(), [&](std::int64_t lo, std::int64_t hi) {
            std::vector<std::int64_t> deferred;
            auto row = [&](std::int64_t i) { return update_row(lo, hi, i); };
            if (prm_.symmetric_matrix) {
                detail::sweep_block_scattering_residual<Backward>(a, lo, hi, row, r, deferred);
#pragma omp barrier
                for (const auto i : deferred) detail::residual_outside_block(a, delta, r, lo, hi, i);
                return;
            }
            detail::sweep_block_with_residual<Backward>(a, lo, hi, Backward ? lower_reach_ : reach_, row, delta, r,
                                                        deferred);
#pragma omp barrier
            for (const auto i : deferred) detail::residual_rows_after_sweep<Backward>(a, delta, r, lo, hi, i, i + 1);
        });
    }

    /// A sweep from the current x with r = b − A x from its update (sweep_and_residual,
    /// sweep_backward_and_residual).
    template <bool Backward>
    void relax_with_residual(const matrix& a, const std::vector<Scalar>& b, std::vector<Scalar>& x,
                             std::vector<Scalar>& r) const
    {
        if (delta_.size() != x.size()) delta_.resize(x.size());
        const bool blocks = block_threads(a.rows()) > 1;
        if (blocks) previous_ = x;
        const std::vector<Scalar>& outside = blocks ? previous_ : x;
        sweep_with_residual<Backward>(a, r, delta_, [&](std::int64_t lo, std::int64_t hi, std::int64_t i) {
            return delta_[i] = relax_row(a, b, x, outside, lo, hi, i);
        });
    }

    /// Row i of a sweep of the block [lo, hi): new values inside it, `outside` elsewhere.
    /// Returns the update, already added to x_i.
    static Scalar relax_row(const matrix& a, const std::vector<Scalar>& b, std::vector<Scalar>& x,
                            const std::vector<Scalar>& outside, std::int64_t lo, std::int64_t hi, std::int64_t i)
    {
        const auto& ci = a.col_idx();
        const auto& v = a.values();
        const auto begin = a.row_ptr()[i], end = a.row_ptr()[i + 1];
        Scalar s = b[i];
        if (begin == end || (ci[begin] >= lo && ci[end - 1] < hi)) { // inside the block: no test per entry
            for (auto k = begin; k < end; ++k) s -= v[k] * x[ci[k]];
        } else {
            for (auto k = begin; k < end; ++k) {
                const auto j = static_cast<std::int64_t>(ci[k]);
                s -= v[k] * (j >= lo && j < hi ? x[j] : outside[j]);
            }
        }
        const Scalar delta = s / v[a.diagonal()[i]];
        x[i] += delta;
        return delta;
    }

    Scalar relax(const matrix& a, const std::vector<Scalar>& b, std::vector<Scalar>& x, bool backward) const
    {
        const std::int64_t n = a.rows();
        const int threads = block_threads(n);
        if (threads > 1) previous_ = x;
#pragma omp parallel num_threads(threads)
        {
            const std::int64_t t = omp_get_thread_num(), nt = omp_get_num_threads();
            const std::int64_t lo = n * t / nt, hi = n * (t + 1) / nt;
            const std::vector<Scalar>& outside = nt > 1 ? previous_ : x;
            auto row = [&](std::int64_t i) {
                const Scalar delta = relax_row(a, b, x, outside, lo, hi, i);
                change_[i] = delta * delta;
            };
            if (backward)
                for (std::int64_t i = hi - 1; i >= lo; --i) row(i);
            else
                for (std::int64_t i = lo; i < hi; ++i) row(i);
        }
        return sparse::detail::deterministic_sum<Scalar>(n, [&](std::int64_t i) { return change_[i]; });
    }

    params prm_{};
    std::int64_t reach_ = 0;       // detail::upper_reach of the level's matrix
    std::int64_t lower_reach_ = 0; // detail::lower_reach of the level's matrix
    mutable std::vector<Scalar> previous_, change_;
    mutable std::vector<Scalar> delta_; // the last update, for sweep_and_residual (on first use)
};

} // namespace sphaml::smoother
