#pragma once
/// \file
/// Serial Gauss–Seidel on CSR + diagonal index: the paper's serial G-S-S.

#include <algorithm>
#include <cstdint>
#include <vector>

#include "../sparse/csr_matrix.hpp"

namespace sphaml::smoother {

namespace detail {

/// Rows [lo, hi) of a forward Gauss–Seidel sweep from x = 0 on those rows: only columns in
/// [lo, i) hold new values, the rest are still zero and are not read.
template <class Scalar, class Index>
inline void forward_row_from_zero(const sparse::csr_matrix<Scalar, Index>& a, const std::vector<Scalar>& b,
                                  std::vector<Scalar>& x, std::int64_t lo, std::int64_t i)
{
    const auto& ci = a.col_idx();
    const auto& v = a.values();
    const auto d = a.diagonal()[i];
    Scalar s = b[i];
    for (auto k = a.row_ptr()[i]; k < d; ++k)
        if (ci[k] >= lo) s -= v[k] * x[ci[k]];
    x[i] = s / v[d];
}

template <class Scalar, class Index>
void forward_rows_from_zero(const sparse::csr_matrix<Scalar, Index>& a, const std::vector<Scalar>& b,
                            std::vector<Scalar>& x, std::int64_t lo, std::int64_t hi)
{
    for (std::int64_t i = lo; i < hi; ++i) forward_row_from_zero(a, b, x, lo, i);
}

/// r = b − A x on rows [begin, end) of the block [lo, hi), right after a Gauss–Seidel sweep
/// of that block that changed x by `delta` (after a sweep from zero, delta = x). Row i's
/// equation holds after its update over the new values of the block's columns already swept
/// — [lo, i] forward, [i, hi) backward — and the old values of the others, so
/// b_i − (A x_new)_i = −Σ a_ij δ_j over the entries right of the diagonal and left of lo
/// (forward), or left of the diagonal and at or right of hi (backward): half of A, no b.
template <bool Backward, class Scalar, class Index>
void residual_rows_after_sweep(const sparse::csr_matrix<Scalar, Index>& a, const std::vector<Scalar>& delta,
                               std::vector<Scalar>& r, std::int64_t lo, std::int64_t hi, std::int64_t begin,
                               std::int64_t end)
{
    const auto& rp = a.row_ptr();
    const auto& ci = a.col_idx();
    const auto& v = a.values();
    const auto& d = a.diagonal();
    for (std::int64_t i = begin; i < end; ++i) {
        Scalar s = Scalar(0);
        if constexpr (Backward) {
            for (auto k = rp[i]; k < d[i]; ++k) s -= v[k] * delta[ci[k]];
            for (auto k = rp[i + 1] - 1; k > d[i] && ci[k] >= hi; --k) s -= v[k] * delta[ci[k]]; // sorted columns
        } else {
            for (auto k = rp[i]; k < d[i] && ci[k] < lo; ++k) s -= v[k] * delta[ci[k]]; // sorted columns
            for (auto k = d[i] + 1; k < rp[i + 1]; ++k) s -= v[k] * delta[ci[k]];
        }
        r[i] = s;
    }
}

/// How far right of the diagonal A's rows reach: max_i (last column of row i − i), ≥ 0.
template <class Scalar, class Index>
std::int64_t upper_reach(const sparse::csr_matrix<Scalar, Index>& a)
{
    std::int64_t reach = 0;
    const auto& rp = a.row_ptr();
    const auto& ci = a.col_idx();
    for (std::int64_t i = 0; i < a.rows(); ++i)
        if (rp[i + 1] > rp[i]) reach = std::max<std::int64_t>(reach, ci[rp[i + 1] - 1] - i);
    return reach;
}

/// How far left of the diagonal A's rows reach: max_i (i − first column of row i), ≥ 0.
template <class Scalar, class Index>
std::int64_t lower_reach(const sparse::csr_matrix<Scalar, Index>& a)
{
    std::int64_t reach = 0;
    const auto& rp = a.row_ptr();
    const auto& ci = a.col_idx();
    for (std::int64_t i = 0; i < a.rows(); ++i)
        if (rp[i + 1] > rp[i]) reach = std::max<std::int64_t>(reach, i - ci[rp[i]]);
    return reach;
}

/// A sweep over the block [lo, hi) by `update_row(i)`, forward or backward, which leaves the
/// update of row i in delta[i], with the residual of residual_rows_after_sweep computed
/// `reach` rows behind the sweep (an upper_reach forward, a lower_reach backward): row i − reach
/// (forward) needs the δ_j of j ≤ i only, row i + reach (backward) those of j ≥ i, and its
/// entries were read `reach` rows ago, so they come from cache instead of a second pass over A
/// in memory. Rows that couple outside the block need other threads' δ: they go to `deferred`,
/// for after a barrier.
template <bool Backward, class Scalar, class Index, class UpdateRow>
void sweep_block_with_residual(const sparse::csr_matrix<Scalar, Index>& a, std::int64_t lo, std::int64_t hi,
                               std::int64_t reach, UpdateRow update_row, const std::vector<Scalar>& delta,
                               std::vector<Scalar>& r, std::vector<std::int64_t>& deferred)
{
    const auto& rp = a.row_ptr();
    const auto& ci = a.col_idx();
    auto finish = [&](std::int64_t i) {
        if (rp[i + 1] > rp[i] && (ci[rp[i]] < lo || ci[rp[i + 1] - 1] >= hi)) deferred.push_back(i);
        else residual_rows_after_sweep<Backward>(a, delta, r, lo, hi, i, i + 1);
    };
    if constexpr (Backward) {
        for (std::int64_t i = hi - 1; i >= lo; --i) {
            update_row(i);
            if (i + reach < hi) finish(i + reach);
        }
        for (std::int64_t i = std::min(hi, lo + reach) - 1; i >= lo; --i) finish(i);
    } else {
        for (std::int64_t i = lo; i < hi; ++i) {
            update_row(i);
            if (i - reach >= lo) finish(i - reach);
        }
        for (std::int64_t i = std::max(lo, hi - reach); i < hi; ++i) finish(i);
    }
}

/// The same sweep and residual for a symmetric A (a_ij = a_ji): when row i has its update
/// δ_i = update_row(i), its own entries a_ij = a_ji pass −a_ji δ_i on to the rows j of the
/// block still owed it (j < i forward, j > i backward) while row i is in L1, so the sweep and
/// its residual read A once; r_i starts at 0 when row i is updated. A forward pass reads only
/// the entries left of the diagonal, so the sweep from zero, which needs no others, reads half
/// of A. Rows that couple outside the block go to `deferred` for the other blocks' part after
/// a barrier (residual_outside_block).
template <bool Backward, class Scalar, class Index, class UpdateRow>
void sweep_block_scattering_residual(const sparse::csr_matrix<Scalar, Index>& a, std::int64_t lo, std::int64_t hi,
                                     UpdateRow update_row, std::vector<Scalar>& r, std::vector<std::int64_t>& deferred)
{
    const std::int64_t* rp = a.row_ptr().data();
    const Index* ci = a.col_idx().data();
    const Scalar* v = a.values().data();
    const std::int64_t* d = a.diagonal().data();
    Scalar* res = r.data();
    auto couples_outside = [&](std::int64_t i) {
        return rp[i + 1] > rp[i] && (ci[rp[i]] < lo || ci[rp[i + 1] - 1] >= hi);
    };
    if constexpr (Backward) {
        for (std::int64_t i = hi - 1; i >= lo; --i) {
            const Scalar delta = update_row(i);
            res[i] = Scalar(0);
            for (auto k = d[i] + 1; k < rp[i + 1] && ci[k] < hi; ++k) res[ci[k]] -= v[k] * delta; // sorted columns
            if (couples_outside(i)) deferred.push_back(i);
        }
    } else {
        for (std::int64_t i = lo; i < hi; ++i) {
            const Scalar delta = update_row(i);
            res[i] = Scalar(0);
            for (auto k = d[i] - 1; k >= rp[i] && ci[k] >= lo; --k) res[ci[k]] -= v[k] * delta; // sorted columns
            if (couples_outside(i)) deferred.push_back(i);
        }
    }
}

/// r_i −= Σ a_ij δ_j over the columns j outside the block [lo, hi): the part of a scattered
/// residual that other blocks' updates owe row i, once every block has its δ.
template <class Scalar, class Index>
void residual_outside_block(const sparse::csr_matrix<Scalar, Index>& a, const std::vector<Scalar>& delta,
                            std::vector<Scalar>& r, std::int64_t lo, std::int64_t hi, std::int64_t i)
{
    const auto& rp = a.row_ptr();
    const auto& ci = a.col_idx();
    const auto& v = a.values();
    Scalar s = Scalar(0);
    for (auto k = rp[i]; k < rp[i + 1] && ci[k] < lo; ++k) s -= v[k] * delta[ci[k]];
    for (auto k = rp[i + 1] - 1; k >= rp[i] && ci[k] >= hi; --k) s -= v[k] * delta[ci[k]];
    r[i] += s;
}

} // namespace detail

/// Forward (lexicographic) Gauss–Seidel. Deterministic; one thread.
template <class Scalar = double, class Index = std::int32_t>
class gauss_seidel {
public:
    /// Parameters of serial Gauss–Seidel.
    struct params {
        /// A is symmetric (a_ij = a_ji up to rounding, as conjugate gradients requires and
        /// R = Pᵀ keeps on every coarse level): a sweep that also gives the residual passes
        /// each row's update on along the row itself, reading A once (see
        /// detail::sweep_block_scattering_residual). On a non-symmetric A that residual is
        /// wrong, so leave it false unless A is known to be symmetric.
        bool symmetric_matrix = false;
        /// Nothing to check.
        void validate() const {}
    };
    /// The matrix type it smooths.
    using matrix = sparse::csr_matrix<Scalar, Index>;

    gauss_seidel() = default;
    /// Set-up for A: how far its rows reach left and right of the diagonal (for the sweeps that
    /// also give the residual) and a work vector.
    gauss_seidel(const matrix& a, params prm = {})
        : prm_(prm), reach_(detail::upper_reach(a)), lower_reach_(detail::lower_reach(a)),
          delta_(static_cast<std::size_t>(a.rows()))
    {
    }

    /// One sweep in place; returns Σ_i (x_i^new − x_i^old)² for the update criterion (Eq. 21).
    Scalar sweep(const matrix& a, const std::vector<Scalar>& b, std::vector<Scalar>& x) const
    {
        const auto& rp = a.row_ptr();
        const auto& ci = a.col_idx();
        const auto& v = a.values();
        const auto& d = a.diagonal();
        Scalar change = Scalar(0);
        const std::int64_t n = a.rows();
        for (std::int64_t i = 0; i < n; ++i) {
            Scalar s = b[i];
            for (auto k = rp[i]; k < rp[i + 1]; ++k) s -= v[k] * x[ci[k]];
            // s includes a_ii x_i, so x_i + s/a_ii = (b_i − Σ_{j≠i} a_ij x_j)/a_ii with no branch per entry.
            const Scalar xi = x[i] + s / v[d[i]];
            change += (xi - x[i]) * (xi - x[i]);
            x[i] = xi;
        }
        return change;
    }

    /// The first forward sweep from x = 0: only the entries left of the diagonal (columns are
    /// sorted, so they end at the diagonal index AD) can be non-zero, so half of A is read.
    /// The result equals sweep() on a zeroed x to the last bit: the skipped terms are exact zeros.
    void sweep_from_zero(const matrix& a, const std::vector<Scalar>& b, std::vector<Scalar>& x) const
    {
        detail::forward_rows_from_zero(a, b, x, 0, a.rows());
    }

    /// sweep_from_zero, then r = b − A x. Row i's equation holds after its update up to
    /// rounding (b_i − Σ_{j≤i} a_ij x_j = 0) and later rows change no x_j with j ≤ i, so
    /// r_i = −Σ_{j>i} a_ij x_j: the residual needs only the upper half of each row, and it is
    /// taken a bandwidth behind the sweep while those entries are still in cache, so the pair
    /// costs about one pass over A in memory instead of one and a half (with symmetric_matrix,
    /// scattered along the rows the sweep reads: half a pass).
    void sweep_from_zero(const matrix& a, const std::vector<Scalar>& b, std::vector<Scalar>& x,
                         std::vector<Scalar>& r) const
    {
        sweep_with_residual<false>(a, r, x, [&](std::int64_t i) { // from zero the update is x itself
            detail::forward_row_from_zero(a, b, x, 0, i);
            return x[i];
        });
    }

    /// sweep(), then r = b − A x from the sweep's update δ: r_i = −Σ_{j>i} a_ij δ_j, taken a
    /// bandwidth behind the sweep from cached rows (see the overload above).
    void sweep_and_residual(const matrix& a, const std::vector<Scalar>& b, std::vector<Scalar>& x,
                            std::vector<Scalar>& r) const
    {
        sweep_with_residual<false>(a, r, delta_, [&](std::int64_t i) { return delta_[i] = relax_row(a, b, x, i); });
    }

    /// One backward sweep (rows n−1 … 0): forward then backward is symmetric Gauss–Seidel.
    Scalar sweep_backward(const matrix& a, const std::vector<Scalar>& b, std::vector<Scalar>& x) const
    {
        const auto& rp = a.row_ptr();
        const auto& ci = a.col_idx();
        const auto& v = a.values();
        const auto& d = a.diagonal();
        Scalar change = Scalar(0);
        for (std::int64_t i = std::int64_t(a.rows()) - 1; i >= 0; --i) {
            Scalar s = b[i];
            for (auto k = rp[i]; k < rp[i + 1]; ++k) s -= v[k] * x[ci[k]];
            const Scalar xi = x[i] + s / v[d[i]];
            change += (xi - x[i]) * (xi - x[i]);
            x[i] = xi;
        }
        return change;
    }

    /// sweep_backward(), then r = b − A x from the sweep's update δ: r_i = −Σ_{j<i} a_ij δ_j,
    /// taken a bandwidth behind the sweep from cached rows. x equals sweep_backward()'s to the
    /// last bit. After the backward post-sweep this gives the cycle's A z for conjugate
    /// gradients as b − r, in place of an SpMV.
    void sweep_backward_and_residual(const matrix& a, const std::vector<Scalar>& b, std::vector<Scalar>& x,
                                     std::vector<Scalar>& r) const
    {
        sweep_with_residual<true>(a, r, delta_, [&](std::int64_t i) { return delta_[i] = relax_row(a, b, x, i); });
    }

    /// The parameters it was set up with.
    const params& parameters() const { return prm_; }
    /// Its short name in messages and tests: "gs".
    static const char* name() { return "gs"; }

private:
    /// A sweep by update_row(i), which returns δ_i and leaves it in delta[i], with r = b − A x
    /// from the updates: scattered along the updated rows on a symmetric A
    /// (detail::sweep_block_scattering_residual), else summed a bandwidth behind the sweep.
    template <bool Backward, class UpdateRow>
    void sweep_with_residual(const matrix& a, std::vector<Scalar>& r, const std::vector<Scalar>& delta,
                             UpdateRow update_row) const
    {
        std::vector<std::int64_t> none; // one block: no row couples outside it
        if (prm_.symmetric_matrix)
            detail::sweep_block_scattering_residual<Backward>(a, 0, a.rows(), update_row, r, none);
        else
            detail::sweep_block_with_residual<Backward>(a, 0, a.rows(), Backward ? lower_reach_ : reach_, update_row,
                                                        delta, r, none);
    }

    /// Row i of a sweep with the current x; returns the update, already added to x_i.
    static Scalar relax_row(const matrix& a, const std::vector<Scalar>& b, std::vector<Scalar>& x, std::int64_t i)
    {
        const auto& ci = a.col_idx();
        const auto& v = a.values();
        Scalar s = b[i];
        for (auto k = a.row_ptr()[i]; k < a.row_ptr()[i + 1]; ++k) s -= v[k] * x[ci[k]];
        const Scalar delta = s / v[a.diagonal()[i]];
        x[i] += delta;
        return delta;
    }

    params prm_{};
    std::int64_t reach_ = 0;            // detail::upper_reach of the level's matrix
    std::int64_t lower_reach_ = 0;      // detail::lower_reach of the level's matrix
    mutable std::vector<Scalar> delta_; // the last sweep's update, for sweep_and_residual
};

} // namespace sphaml::smoother
