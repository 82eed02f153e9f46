#pragma once
/// \file
/// Preconditioned conjugate gradients, with AML (a symmetric cycle) as the usual preconditioner.

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "../aml/hierarchy.hpp"
#include "../core/stopwatch.hpp"
#include "../sparse/spmv.hpp"
#include "../sparse/vector_ops.hpp"
#include "convergence_monitor.hpp"
#include "solve_report.hpp"

namespace sphaml::solver {

/// z = r (plain CG).
struct identity_preconditioner {
    /// z = r.
    template <class Scalar>
    void apply(const std::vector<Scalar>& r, std::vector<Scalar>& z) const { z = r; }
};

/// One AML cycle from a zero guess. Symmetric — as CG needs — when A is symmetric and the
/// smoother is symmetric (symmetric Gauss–Seidel, damped Jacobi) with ν1 = ν2.
template <class Hierarchy>
struct aml_preconditioner {
    const Hierarchy& h;        ///< the hierarchy whose cycle preconditions (referenced)
    aml::cycle_params cycle{}; ///< the cycle applied once per preconditioning
    /// z = one cycle on A z = r from z = 0.
    template <class Scalar>
    void apply(const std::vector<Scalar>& r, std::vector<Scalar>& z) const { h.precondition(cycle, r, z); }

    /// Whether apply_with_residual gets r − A z for less than an SpMV: from the cycle's last
    /// finest-level post-sweep, whose smoother takes it from its own update.
    bool gives_residual() const { return h.fused_residual(cycle); }

    /// apply(), and s = r − A z, the cycle's finest-level residual.
    template <class Scalar>
    void apply_with_residual(const std::vector<Scalar>& r, std::vector<Scalar>& z, std::vector<Scalar>& s) const
    {
        h.precondition(cycle, r, z, s);
    }
};

namespace detail {
template <class M, class = void>
struct has_apply_with_residual : std::false_type {};
template <class M>
struct has_apply_with_residual<M, std::void_t<decltype(std::declval<const M&>().gives_residual())>> : std::true_type {};
} // namespace detail

/// The run-time choices of conjugate_gradient.
struct cg_params {
    /// CG stops on the relative residual ‖b − Ax‖/‖b‖: recursively updated, confirmed on the
    /// true residual before `converged`. Stagnated after 100 iterations without a new minimum
    /// (measured: at most 14 between minima for plain CG at Np = 128, 0 with AML).
    stopping_params stopping{1e-8, 1000, stopping_criterion::relative_residual, 1e8, 100};
    /// Refuse a matrix with |a_ij − a_ji| > symmetry_tolerance · max(|a_ij|, |a_ji|) (an
    /// O(nnz) check; negative: skip it).
    double symmetry_tolerance = 1e-12;
    /// With a preconditioner that gives r − A z with z (aml_preconditioner whose smoother takes
    /// the residual from its last sweep), A p is updated as A z + β A p_old instead of an SpMV
    /// per iteration (the recurrence of Chronopoulos & Gear's CG); false: the SpMV every time.
    bool fused_product = true;
};

/// \throws invalid_matrix naming the first pair (i, j), i < j, whose a_ij and a_ji differ,
/// an entry stored on one side only counting as a zero on the other.
///
/// One streaming pass over A instead of a search per entry: a thread owns the pairs whose
/// smaller index is one of its rows [i0, i1), and keeps a cursor into the lower part of
/// every row j it meets. Taking its rows in order, row i's upper entry (i, j) finds a_ji at
/// row j's cursor (the columns of row j's lower part arrive in increasing order); lower
/// entries the cursor passes over, and those left behind it at the end, have no partner.
/// Pairs are owned by their smaller index, so the first pair is the same at any thread count.
template <class Scalar, class Index>
void require_symmetric(const sparse::csr_matrix<Scalar, Index>& a, double tolerance, const char* who)
{
    const auto tol = static_cast<Scalar>(tolerance);
    const auto& rp = a.row_ptr();
    const auto& ci = a.col_idx();
    const auto& v = a.values();
    const std::int64_t n = a.rows();
    auto differ = [&](Scalar x, Scalar y) { return !(math::abs(x - y) <= tol * std::max(math::abs(x), math::abs(y))); };
    using pair = std::pair<std::int64_t, std::int64_t>;
    // How far any row reaches left or right of its index: the rows j whose pairs a thread
    // owns lie within that of its own rows.
    std::int64_t bandwidth = 0;
#pragma omp parallel for schedule(static) reduction(max : bandwidth)
    for (std::int64_t i = 0; i < n; ++i)
        if (rp[i + 1] > rp[i])
            bandwidth = std::max({bandwidth, static_cast<std::int64_t>(ci[rp[i + 1] - 1]) - i,
                                  i - static_cast<std::int64_t>(ci[rp[i]])});
    pair first{n, n}; // smallest (i, j) with a_ij ≠ a_ji, i < j
    // Row i's entries right of the diagonal (columns are sorted): after the diagonal index
    // when A has one, else by binary search.
    const auto& d = a.diagonal();
    auto upper_begin = [&](std::int64_t i) -> std::int64_t {
        if (!d.empty()) return d[i] + 1;
        return std::upper_bound(ci.begin() + rp[i], ci.begin() + rp[i + 1], static_cast<Index>(i)) - ci.begin();
    };
#pragma omp parallel
    {
        const std::int64_t t = omp_get_thread_num(), nt = omp_get_num_threads();
        const std::int64_t i0 = n * t / nt, i1 = n * (t + 1) / nt;
        const std::int64_t reach = std::min(n, i1 + bandwidth + 1); // rows j that pair with [i0, i1)
        std::vector<std::int64_t> cursor(static_cast<std::size_t>(std::max<std::int64_t>(0, reach - i0)));
        for (std::int64_t j = i0; j < reach; ++j) cursor[static_cast<std::size_t>(j - i0)] = rp[j];
        pair mine{n, n};
        auto note = [&](std::int64_t i, std::int64_t j) { mine = std::min(mine, pair{i, j}); };
        for (std::int64_t i = i0; i < i1 && i <= mine.first; ++i)
            for (auto k = upper_begin(i); k < rp[i + 1]; ++k) {
                const std::int64_t j = ci[k];
                auto& c = cursor[static_cast<std::size_t>(j - i0)];
                for (; c < rp[j + 1] && ci[c] < i; ++c) // passed over: a_j,col stored, a_col,j not
                    if (ci[c] >= i0 && v[c] != Scalar(0)) note(ci[c], j);
                Scalar aji = Scalar(0);
                if (c < rp[j + 1] && ci[c] == i) aji = v[c++];
                if (differ(v[k], aji)) note(i, j);
            }
        for (std::int64_t j = i0 + 1; j < reach; ++j) // lower entries of columns [i0, i1) left unmatched
            for (auto c = cursor[static_cast<std::size_t>(j - i0)]; c < rp[j + 1] && ci[c] < std::min(i1, j); ++c)
                if (ci[c] >= i0 && v[c] != Scalar(0)) note(ci[c], j);
#pragma omp critical(sphaml_require_symmetric)
        first = std::min(first, mine);
    }
    if (first.first == n) return;
    const auto i = static_cast<Index>(first.first), j = static_cast<Index>(first.second);
    throw invalid_matrix(std::string(who) + ": the matrix is not symmetric: a(" + std::to_string(i) + ", " +
                         std::to_string(j) + ") = " + to_text(a.coeff(i, j)) + " but a(" + std::to_string(j) + ", " +
                         std::to_string(i) + ") = " + to_text(a.coeff(j, i)) +
                         "; conjugate gradients needs a symmetric matrix (use GMRES or BiCGStab)");
}

/// Solves A x = b (A symmetric positive definite) from the given x.
/// Ends in `breakdown` when a curvature pᵀAp or rᵀz is not positive — the matrix or the
/// preconditioner is not SPD — with the last iterate.
template <class Scalar, class Index, class Preconditioner>
solve_report conjugate_gradient(const sparse::csr_matrix<Scalar, Index>& a, const std::vector<Scalar>& b,
                                std::vector<Scalar>& x, const Preconditioner& m, cg_params prm = {})
{
    if (a.rows() != a.cols() || b.size() != static_cast<std::size_t>(a.rows()))
        throw invalid_matrix("conjugate_gradient: matrix " + std::to_string(a.rows()) + " x " +
                             std::to_string(a.cols()) + " and right-hand side of " + std::to_string(b.size()));
    if (prm.symmetry_tolerance >= 0.0) require_symmetric(a, prm.symmetry_tolerance, "conjugate_gradient");
    prm.stopping.criterion = stopping_criterion::relative_residual;
    x.resize(b.size(), Scalar(0));
    solve_report rep;
    stopwatch clock;
    convergence_monitor monitor(prm.stopping);
    const double b_norm = static_cast<double>(sparse::norm2(b));
    std::vector<Scalar> r, z, p, ap;
    sparse::residual(a, b, x, r);
    const double r0 = static_cast<double>(sparse::norm2(r));
    if (r0 == 0.0) { // x is exact already (r'z would be 0: not a breakdown)
        rep.status = solve_status::converged;
        rep.solve_seconds = clock.seconds();
        return rep;
    }
    const double scale = b_norm > 0.0 ? b_norm : 1.0;
    true_residual_check check_true(r0);
    std::vector<Scalar> res, s;
    bool fused = false;
    if constexpr (detail::has_apply_with_residual<Preconditioner>::value)
        fused = prm.fused_product && m.gives_residual();
    // z = M⁻¹ r, and with `fused` also s = r − A z
    auto precondition = [&] {
        if constexpr (detail::has_apply_with_residual<Preconditioner>::value)
            if (fused) {
                m.apply_with_residual(r, z, s);
                return;
            }
        m.apply(r, z);
    };
    const std::int64_t n = static_cast<std::int64_t>(b.size());
    // p = z + β p, and with `fused` A p = (r − s) + β A p, in one pass; `restart`: p = z
    auto update_direction = [&](Scalar beta, bool restart) {
        p.resize(b.size());
        ap.resize(b.size());
        if (fused) {
#pragma omp parallel for schedule(static)
            for (std::int64_t i = 0; i < n; ++i) {
                p[i] = restart ? z[i] : z[i] + beta * p[i];
                ap[i] = restart ? r[i] - s[i] : (r[i] - s[i]) + beta * ap[i];
            }
        } else {
#pragma omp parallel for schedule(static)
            for (std::int64_t i = 0; i < n; ++i) p[i] = restart ? z[i] : z[i] + beta * p[i];
        }
    };
    precondition();
    update_direction(Scalar(0), true);
    Scalar rz = sparse::dot(r, z);
    for (;;) {
        // Both tests come before x moves, so a breakdown or a non-finite value leaves the last
        // finite iterate in x.
        if (!(rz > Scalar(0)) || !math::isfinite(rz)) {
            rep.status = math::isfinite(rz) ? solve_status::breakdown : solve_status::non_finite;
            rep.message = "r'z = " + to_text(static_cast<double>(rz)) + " at iteration " +
                          std::to_string(monitor.iterations() + 1) +
                          (math::isfinite(rz) ? ": the preconditioner is not positive definite"
                                              : ": a non-finite value in the residual or the preconditioner");
            break;
        }
        if (!fused) sparse::spmv(a, p, ap);
        const Scalar curvature = sparse::dot(p, ap);
        if (!(curvature > Scalar(0)) || !math::isfinite(curvature)) {
            rep.status = math::isfinite(curvature) ? solve_status::breakdown : solve_status::non_finite;
            rep.message = "p'Ap = " + to_text(static_cast<double>(curvature)) + " at iteration " +
                          std::to_string(monitor.iterations() + 1) +
                          (math::isfinite(curvature) ? ": the matrix is not positive definite"
                                                     : ": a non-finite value in the search direction");
            break;
        }
        const Scalar alpha = rz / curvature;
        sparse::axpy(alpha, p, x);
        sparse::axpy(-alpha, ap, r);
        const double r_norm = static_cast<double>(sparse::norm2(r));
        rep.residual_history.push_back(r_norm / scale);
        auto status = monitor.record(r_norm, scale);
        if (status == solve_status::converged) {
            status = check_true.confirm(monitor, a, b, x, res, scale, rep);
            if (!status) { // restart from the true residual
                r.swap(res);
                precondition();
                update_direction(Scalar(0), true);
                rz = sparse::dot(r, z);
                continue;
            }
        }
        if (status) {
            rep.status = *status;
            break;
        }
        precondition();
        const Scalar rz_new = sparse::dot(r, z);
        const Scalar beta = rz_new / rz;
        rz = rz_new;
        update_direction(beta, false);
    }
    rep.iterations = monitor.iterations();
    rep.final_measure = monitor.last();
    if (rep.message.empty()) rep.message = monitor.message();
    rep.history = monitor.take_history();
    rep.solve_seconds = clock.seconds();
    sparse::residual(a, b, x, res);
    confirm_converged(rep, r0, static_cast<double>(sparse::norm2(res)), b_norm, prm.stopping);
    if (!rep.residual_history.empty() && r0 > 0.0)
        rep.convergence_factor = std::pow(rep.residual_history.back() * (b_norm > 0.0 ? b_norm : 1.0) / r0,
                                          1.0 / static_cast<double>(rep.residual_history.size()));
    return rep;
}

} // namespace sphaml::solver
