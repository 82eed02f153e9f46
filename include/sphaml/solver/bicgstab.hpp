#pragma once
/// \file
/// Right-preconditioned BiCGStab (van der Vorst 1992) for non-symmetric systems.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "../core/error.hpp"
#include "../core/stopwatch.hpp"
#include "../sparse/spmv.hpp"
#include "../sparse/vector_ops.hpp"
#include "convergence_monitor.hpp"
#include "solve_report.hpp"

namespace sphaml::solver {

/// The run-time choices of bicgstab.
struct bicgstab_params {
    /// Relative residual, confirmed on the true residual before `converged`; stagnated after
    /// 100 iterations without a new minimum (measured: at most 27 iterations between minima for plain BiCGStab at Np = 128, 0 with AML).
    stopping_params stopping{1e-8, 1000, stopping_criterion::relative_residual, 1e8, 100};
};

/// Solves A x = b from the given x; two preconditioner applications and two SpMVs per
/// iteration. Ends in `breakdown` when ρ = (r̂, r), (r̂, v) or ω vanishes.
template <class Scalar, class Index, class Preconditioner>
solve_report bicgstab(const sparse::csr_matrix<Scalar, Index>& a, const std::vector<Scalar>& b, std::vector<Scalar>& x,
                      const Preconditioner& m, bicgstab_params prm = {})
{
    if (a.rows() != a.cols() || b.size() != static_cast<std::size_t>(a.rows()))
        throw invalid_matrix("bicgstab: matrix " + std::to_string(a.rows()) + " x " + std::to_string(a.cols()) +
                             " and right-hand side of " + std::to_string(b.size()));
    prm.stopping.criterion = stopping_criterion::relative_residual;
    x.resize(b.size(), Scalar(0));
    const std::size_t n = b.size();
    solve_report rep;
    stopwatch clock;
    convergence_monitor monitor(prm.stopping);
    const double b_norm = static_cast<double>(sparse::norm2(b));
    const double scale = b_norm > 0.0 ? b_norm : 1.0;
    std::vector<Scalar> r, rhat, p(n, Scalar(0)), v(n, Scalar(0)), phat, s(n), shat, t;
    sparse::residual(a, b, x, r);
    const double r0 = static_cast<double>(sparse::norm2(r));
    if (r0 == 0.0) {
        rep.status = solve_status::converged;
        return rep;
    }
    rhat = r;
    Scalar rho = Scalar(1), alpha = Scalar(1), omega = Scalar(1);
    true_residual_check check_true(r0);
    auto stop = [&](solve_status st, const std::string& why) {
        rep.status = st;
        rep.message = why + " at iteration " + std::to_string(monitor.iterations() + 1);
    };
    for (;;) {
        const Scalar rho_new = sparse::dot(rhat, r);
        if (rho_new == Scalar(0) || !math::isfinite(rho_new)) {
            stop(math::isfinite(rho_new) ? solve_status::breakdown : solve_status::non_finite,
                 "(r^, r) = " + to_text(static_cast<double>(rho_new)));
            break;
        }
        const Scalar beta = (rho_new / rho) * (alpha / omega);
        rho = rho_new;
        for (std::size_t i = 0; i < n; ++i) p[i] = r[i] + beta * (p[i] - omega * v[i]);
        m.apply(p, phat);
        sparse::spmv(a, phat, v);
        const Scalar rv = sparse::dot(rhat, v);
        if (rv == Scalar(0) || !math::isfinite(rv)) {
            stop(math::isfinite(rv) ? solve_status::breakdown : solve_status::non_finite,
                 "(r^, A M^-1 p) = " + to_text(static_cast<double>(rv)));
            break;
        }
        alpha = rho / rv;
        for (std::size_t i = 0; i < n; ++i) s[i] = r[i] - alpha * v[i];
        m.apply(s, shat);
        sparse::spmv(a, shat, t);
        const Scalar tt = sparse::dot(t, t);
        omega = tt > Scalar(0) ? sparse::dot(t, s) / tt : Scalar(0);
        for (std::size_t i = 0; i < n; ++i) r[i] = s[i] - omega * t[i];
        const double res = static_cast<double>(sparse::norm2(r));
        // A step whose residual is not finite is not taken: x keeps the last finite iterate.
        if (std::isfinite(res)) {
            sparse::axpy(alpha, phat, x);
            sparse::axpy(omega, shat, x);
        }
        rep.residual_history.push_back(res / scale);
        auto st = monitor.record(res, scale);
        if (st == solve_status::converged) {
            st = check_true.confirm(monitor, a, b, x, s, scale, rep);
            if (!st) { // restart from the true residual
                r.swap(s);
                rhat = r;
                rho = alpha = omega = Scalar(1);
                std::fill(p.begin(), p.end(), Scalar(0));
                std::fill(v.begin(), v.end(), Scalar(0));
                continue;
            }
        }
        if (st) {
            rep.status = *st;
            if (rep.message.empty()) rep.message = monitor.message();
            break;
        }
        if (omega == Scalar(0)) {
            stop(solve_status::breakdown, "omega = 0");
            break;
        }
    }
    rep.iterations = monitor.iterations();
    rep.final_measure = monitor.last();
    rep.history = monitor.take_history();
    rep.solve_seconds = clock.seconds();
    sparse::residual(a, b, x, r);
    confirm_converged(rep, r0, static_cast<double>(sparse::norm2(r)), b_norm, prm.stopping);
    if (!rep.residual_history.empty())
        rep.convergence_factor = std::pow(rep.residual_history.back() * scale / r0,
                                          1.0 / static_cast<double>(rep.residual_history.size()));
    return rep;
}

} // namespace sphaml::solver
