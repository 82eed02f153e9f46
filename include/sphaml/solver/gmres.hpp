#pragma once
/// \file
/// Restarted flexible GMRES(m) with right preconditioning: the residual it monitors is the
/// residual of A x = b itself, and the preconditioner may change between applications
/// (the timing-dependent parallel G-S-S smoother makes an AML cycle non-linear).

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "../aml/cycle.hpp"
#include "../core/error.hpp"
#include "../core/stopwatch.hpp"
#include "../sparse/spmv.hpp"
#include "../sparse/vector_ops.hpp"
#include "convergence_monitor.hpp"
#include "solve_report.hpp"

namespace sphaml::solver {

/// The run-time choices of gmres.
struct gmres_params {
    /// Relative residual, confirmed on the true residual before `converged`; stagnated after
    /// 100 iterations without a new minimum (GMRES's residual never rises: that is a stall).
    stopping_params stopping{1e-8, 1000, stopping_criterion::relative_residual, 1e8, 100};
    int restart = 30; ///< Krylov vectors kept before a restart (2·restart vectors of memory)

    /// \throws invalid_parameter naming the first value out of range
    void validate() const
    {
        stopping.validate();
        if (restart < 1)
            throw invalid_parameter("gmres: restart = " + std::to_string(restart) + ", expected >= 1");
    }
};

/// One AML cycle of any type from a zero guess, the K-cycle included (Notay's K-cycle inside
/// flexible GMRES, as in AGMG): GMRES keeps every preconditioned vector, so the preconditioner
/// need not be a fixed linear operator. For V, W and F cycles it equals aml_preconditioner.
template <class Hierarchy>
struct flexible_aml_preconditioner {
    const Hierarchy& h;        ///< the hierarchy whose cycle preconditions (referenced)
    aml::cycle_params cycle{}; ///< the cycle applied once per preconditioning
    /// z = one cycle on A z = r from z = 0.
    template <class Scalar>
    void apply(const std::vector<Scalar>& r, std::vector<Scalar>& z) const { h.precondition_flexible(cycle, r, z); }
};

/// Solves A x = b from the given x; works for non-symmetric A. Each iteration is one
/// preconditioner application and one SpMV; `breakdown` when the Krylov space stops growing
/// before convergence.
template <class Scalar, class Index, class Preconditioner>
solve_report gmres(const sparse::csr_matrix<Scalar, Index>& a, const std::vector<Scalar>& b, std::vector<Scalar>& x,
                   const Preconditioner& m, gmres_params prm = {})
{
    prm.validate();
    if (a.rows() != a.cols() || b.size() != static_cast<std::size_t>(a.rows()))
        throw invalid_matrix("gmres: matrix " + std::to_string(a.rows()) + " x " + std::to_string(a.cols()) +
                             " and right-hand side of " + std::to_string(b.size()));
    prm.stopping.criterion = stopping_criterion::relative_residual;
    x.resize(b.size(), Scalar(0));
    const std::size_t n = b.size();
    const int mr = prm.restart;
    solve_report rep;
    stopwatch clock;
    convergence_monitor monitor(prm.stopping);
    const double b_norm = static_cast<double>(sparse::norm2(b));
    const double scale = b_norm > 0.0 ? b_norm : 1.0;
    std::vector<std::vector<Scalar>> v(static_cast<std::size_t>(mr) + 1, std::vector<Scalar>(n)),
        z(static_cast<std::size_t>(mr), std::vector<Scalar>(n));
    std::vector<std::vector<Scalar>> h(static_cast<std::size_t>(mr) + 1, std::vector<Scalar>(static_cast<std::size_t>(mr)));
    std::vector<Scalar> cs(static_cast<std::size_t>(mr)), sn(static_cast<std::size_t>(mr)),
        g(static_cast<std::size_t>(mr) + 1), r;
    std::optional<solve_status> status;
    double r0 = -1.0;
    std::optional<true_residual_check> check_true;
    while (!status) {
        sparse::residual(a, b, x, r);
        const Scalar beta = sparse::norm2(r);
        if (r0 < 0.0) {
            r0 = static_cast<double>(beta);
            check_true.emplace(r0);
        }
        if (beta == Scalar(0)) {
            status = solve_status::converged;
            break;
        }
        for (std::size_t i = 0; i < n; ++i) v[0][i] = r[i] / beta;
        std::fill(g.begin(), g.end(), Scalar(0));
        g[0] = beta;
        int j = 0;
        for (; j < mr && !status; ++j) {
            m.apply(v[static_cast<std::size_t>(j)], z[static_cast<std::size_t>(j)]);
            auto& w = v[static_cast<std::size_t>(j) + 1];
            sparse::spmv(a, z[static_cast<std::size_t>(j)], w);
            for (int k = 0; k <= j; ++k) { // modified Gram-Schmidt
                const Scalar hk = sparse::dot(w, v[static_cast<std::size_t>(k)]);
                h[static_cast<std::size_t>(k)][static_cast<std::size_t>(j)] = hk;
                sparse::axpy(-hk, v[static_cast<std::size_t>(k)], w);
            }
            const Scalar hn = sparse::norm2(w);
            h[static_cast<std::size_t>(j) + 1][static_cast<std::size_t>(j)] = hn;
            if (hn != Scalar(0))
                for (auto& e : w) e /= hn;
            for (int k = 0; k < j; ++k) { // apply the previous rotations
                auto& a1 = h[static_cast<std::size_t>(k)][static_cast<std::size_t>(j)];
                auto& a2 = h[static_cast<std::size_t>(k) + 1][static_cast<std::size_t>(j)];
                const Scalar t = cs[static_cast<std::size_t>(k)] * a1 + sn[static_cast<std::size_t>(k)] * a2;
                a2 = -sn[static_cast<std::size_t>(k)] * a1 + cs[static_cast<std::size_t>(k)] * a2;
                a1 = t;
            }
            auto& d = h[static_cast<std::size_t>(j)][static_cast<std::size_t>(j)];
            const Scalar rad = math::sqrt(d * d + hn * hn);
            if (!(rad > Scalar(0)) || !math::isfinite(rad)) {
                status = math::isfinite(rad) ? solve_status::breakdown : solve_status::non_finite;
                rep.message = "Arnoldi step " + std::to_string(j + 1) + " produced a zero or non-finite column";
                break;
            }
            cs[static_cast<std::size_t>(j)] = d / rad;
            sn[static_cast<std::size_t>(j)] = hn / rad;
            d = rad;
            g[static_cast<std::size_t>(j) + 1] = -sn[static_cast<std::size_t>(j)] * g[static_cast<std::size_t>(j)];
            g[static_cast<std::size_t>(j)] = cs[static_cast<std::size_t>(j)] * g[static_cast<std::size_t>(j)];
            const double res = static_cast<double>(math::abs(g[static_cast<std::size_t>(j) + 1]));
            rep.residual_history.push_back(res / scale);
            status = monitor.record(res, scale);
            if (!status && hn == Scalar(0)) { // happy breakdown would have converged
                status = solve_status::breakdown;
                rep.message = "Krylov space exhausted at step " + std::to_string(j + 1);
            }
        }
        // x ← x + Z y with H y = g (upper triangular, j columns)
        std::vector<Scalar> y(static_cast<std::size_t>(j));
        for (int k = j - 1; k >= 0; --k) {
            Scalar s = g[static_cast<std::size_t>(k)];
            for (int l = k + 1; l < j; ++l) s -= h[static_cast<std::size_t>(k)][static_cast<std::size_t>(l)] * y[static_cast<std::size_t>(l)];
            y[static_cast<std::size_t>(k)] = s / h[static_cast<std::size_t>(k)][static_cast<std::size_t>(k)];
        }
        bool finite = true;
        for (const auto& e : y) finite = finite && math::isfinite(e);
        if (!finite) { // an overflowing back substitution is not applied: x keeps the last finite iterate
            status = solve_status::non_finite;
            rep.message = "the least-squares update after Arnoldi step " + std::to_string(j) + " is not finite";
            break;
        }
        for (int k = 0; k < j; ++k) sparse::axpy(y[static_cast<std::size_t>(k)], z[static_cast<std::size_t>(k)], x);
        if (status == solve_status::converged) { // |g| estimates the residual: check the true one
            status = check_true->confirm(monitor, a, b, x, r, scale, rep);
            // nullopt: the next cycle restarts from the true residual
        }
    }
    rep.status = *status;
    rep.iterations = monitor.iterations();
    rep.final_measure = monitor.last();
    if (rep.message.empty()) rep.message = monitor.message();
    rep.history = monitor.take_history();
    rep.solve_seconds = clock.seconds();
    sparse::residual(a, b, x, r);
    confirm_converged(rep, r0, static_cast<double>(sparse::norm2(r)), b_norm, prm.stopping);
    if (!rep.residual_history.empty() && r0 > 0.0)
        rep.convergence_factor = std::pow(rep.residual_history.back() * scale / r0,
                                          1.0 / static_cast<double>(rep.residual_history.size()));
    return rep;
}

} // namespace sphaml::solver
