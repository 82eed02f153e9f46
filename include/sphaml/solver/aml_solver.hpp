#pragma once
/// \file
/// The stand-alone AML iteration (the paper's solver): cycles until the stopping rule holds.

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "../aml/hierarchy.hpp"
#include "../core/stopwatch.hpp"
#include "../sparse/spmv.hpp"
#include "../sparse/vector_ops.hpp"
#include "convergence_monitor.hpp"
#include "solve_report.hpp"

namespace sphaml::solver {

/// The run-time choices of aml_solve: its stopping rule and its cycle.
struct aml_solve_params {
    /// The paper's rule by default: ‖ψ^l − ψ^{l−1}‖ / ‖ψ^1 − ψ^0‖ < 1e-8 (Table 8). Stagnated
    /// after 50 cycles without a new minimum (on the paper's scenes every cycle makes one).
    stopping_params stopping{1e-8, 500, stopping_criterion::update, 1e8, 50};
    aml::cycle_params cycle{}; ///< V(2,2) by default (Table 4)
};

namespace detail {
inline double geometric_mean_factor(const std::vector<double>& residuals)
{
    // residuals[k] = ‖r_{k+1}‖/‖r_0‖
    if (residuals.empty() || !(residuals.back() > 0.0) || !std::isfinite(residuals.back())) return 0.0;
    return std::pow(residuals.back(), 1.0 / static_cast<double>(residuals.size()));
}
} // namespace detail

/// Cycles of `h` on A x = b from the given x (the hierarchy's finest matrix is A).
template <class Scalar, class Index, class Policies>
solve_report aml_solve(const aml::hierarchy<Scalar, Index, Policies>& h, const std::vector<Scalar>& b,
                       std::vector<Scalar>& x, aml_solve_params prm = {})
{
    prm.cycle.validate();
    const auto& a = h.level_matrix(0);
    if (b.size() != static_cast<std::size_t>(a.rows()))
        throw invalid_parameter("aml_solve: b has " + std::to_string(b.size()) + " entries, expected " +
                                std::to_string(a.rows()));
    x.resize(b.size(), Scalar(0));
    solve_report rep;
    rep.setup_seconds = h.report().seconds;
    stopwatch clock;
    convergence_monitor monitor(prm.stopping);
    const double b_norm = static_cast<double>(sparse::norm2(b));
    std::vector<Scalar> r, r_prev, x_prev(x); // x_prev: the last finite iterate, too
    sparse::residual(a, b, x, r_prev);
    const double r0 = static_cast<double>(sparse::norm2(r_prev));

    // The smoothers divide by a_ii on every level they run on (all but a factored coarsest):
    // a zero, negative or non-finite pivot there — say a Galerkin product of a matrix that is
    // not an M-matrix — is a breakdown before the first cycle.
    std::string pivot;
    const std::size_t smoothed = h.report().coarse_solver == "dense_lu" ? h.levels() - 1 : h.levels();
    for (std::size_t l = 0; l < smoothed && pivot.empty(); ++l) {
        const auto& al = h.level_matrix(l);
        for (Index i = 0; i < al.rows() && pivot.empty(); ++i)
            if (!(al.diagonal_value(i) > Scalar(0)) || !math::isfinite(al.diagonal_value(i)))
                pivot = "diagonal a_ii of row " + std::to_string(i) + " on level " + std::to_string(l) + " is " +
                        to_text(al.diagonal_value(i)) + ", expected a positive finite smoother pivot";
    }
    if (!pivot.empty()) rep.status = solve_status::breakdown;

    double first = 0.0;
    true_residual_check check_true(r0);
    bool r_is_true = false; // r holds b − A x of the final x already (a confirmed stop)
    bool x_overflowed = false; // x went non-finite while its residual stayed finite
    while (pivot.empty()) {
        h.cycle(prm.cycle, b, x, r); // r = b − A x, from the last post-sweep where the smoother can
        const double r_norm = static_cast<double>(sparse::norm2(r));
        rep.residual_history.push_back(b_norm > 0.0 ? r_norm / b_norm : r_norm);
        double raw = 0.0, normaliser = 0.0;
        switch (prm.stopping.criterion) {
        case stopping_criterion::update: raw = static_cast<double>(sparse::distance2(x, x_prev)); break;
        case stopping_criterion::residual_change: raw = static_cast<double>(sparse::distance2(r, r_prev)); break;
        case stopping_criterion::relative_residual: raw = r_norm; break;
        }
        if (prm.stopping.criterion == stopping_criterion::relative_residual) normaliser = b_norm;
        else {
            if (monitor.iterations() == 0) first = raw;
            normaliser = first;
        }
        // A NaN in x shows in the residual first, but not always: a residual taken from the
        // sweep's update reads no entry of a row with only its diagonal, whose x_i may overflow
        // alone. So x is checked too (n reads, against the cycle's passes over A), and x_prev
        // stays the last finite iterate.
        if (!std::isfinite(r_norm)) raw = r_norm;
        else if (!sparse::all_finite(x)) {
            raw = std::numeric_limits<double>::infinity();
            x_overflowed = true;
        }
        auto status = monitor.record(raw, normaliser);
        // A residual taken from the last sweep's update is b − A x up to rounding; where A's
        // entries span hundreds of orders of magnitude that rounding is all there is, so a
        // convergence on it is confirmed on b − A x itself (as the Krylov solvers do).
        if (status == solve_status::converged && prm.stopping.criterion == stopping_criterion::relative_residual &&
            h.fused_residual(prm.cycle)) {
            // nullopt: the true residual is above the tolerance but still falling, go on.
            status = check_true.confirm(monitor, a, b, x, r, b_norm > 0.0 ? b_norm : 1.0, rep);
            r_is_true = status.has_value();
        }
        if (status) {
            rep.status = *status;
            break;
        }
        x_prev = x;
        r.swap(r_prev);
    }
    rep.iterations = monitor.iterations();
    rep.final_measure = monitor.last();
    if (rep.message.empty()) rep.message = pivot.empty() ? monitor.message() : pivot;
    if (x_overflowed)
        rep.message = "x has a non-finite entry after cycle " + std::to_string(rep.iterations) +
                      " while its residual is finite (a row the residual does not read overflowed)";
    if (!sparse::all_finite(x)) {
        x = x_prev;
        r_is_true = false;
        rep.message += "; returned the last finite iterate";
    }
    rep.history = monitor.take_history();
    rep.solve_seconds = clock.seconds();
    if (!r_is_true) sparse::residual(a, b, x, r);
    const bool rule_held = rep.converged();
    confirm_converged(rep, r0, static_cast<double>(sparse::norm2(r)), b_norm, prm.stopping);
    if (rule_held && !std::isfinite(rep.relative_residual)) {
        // The stopping rule on the update or its residual change held, but b − A x overflows.
        rep.status = solve_status::non_finite;
        rep.message = "the stopping rule held after " + std::to_string(rep.iterations) +
                      " cycles, but the true residual |b - Ax|/|b| is " + to_text(rep.relative_residual) +
                      " (the matrix's entries span more than the scalar type can multiply out)";
    }
    std::vector<double> reductions;
    for (double v : rep.residual_history) reductions.push_back(r0 > 0.0 ? v * (b_norm > 0.0 ? b_norm : 1.0) / r0 : 0.0);
    rep.convergence_factor = detail::geometric_mean_factor(reductions);
    return rep;
}

} // namespace sphaml::solver
