#pragma once
/// \file
/// The stopping rule shared by the iterative solvers (Section 3.3, Eqs. 21, 22) plus the
/// failure checks: non-finite values, divergence and stagnation.

#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "../core/error.hpp"
#include "../core/scalar.hpp"
#include "../sparse/csr_matrix.hpp"
#include "../sparse/spmv.hpp"
#include "../sparse/vector_ops.hpp"
#include "solve_report.hpp"

namespace sphaml::solver {

/// What is compared with the tolerance after each iteration.
enum class stopping_criterion {
    /// Eq. (21): ‖ψ^l − ψ^{l−1}‖₂ / ‖ψ^1 − ψ^0‖₂ (the paper's rule and Algorithm 2's).
    update,
    /// Eq. (22) as printed: ‖r^l − r^{l−1}‖₂ / ‖r^1 − r^0‖₂.
    residual_change,
    /// ‖b − Aψ^l‖₂ / ‖b‖₂, the true relative residual.
    relative_residual
};

/// The criterion's name as the tools print it.
inline const char* to_string(stopping_criterion c)
{
    switch (c) {
    case stopping_criterion::update: return "update";
    case stopping_criterion::residual_change: return "residual_change";
    case stopping_criterion::relative_residual: return "relative_residual";
    }
    return "unknown";
}

/// The stopping rule and failure checks of one solve.
struct stopping_params {
    double tolerance = 1e-8;  ///< Table 4
    int max_iterations = 1000000; ///< the solve ends `max_iterations` after this many iterations
    stopping_criterion criterion = stopping_criterion::update; ///< what is compared with the tolerance
    /// Diverged when the measure exceeds this multiple of its first value.
    double divergence_factor = 1e8;
    /// Stagnated when the best measure has not improved for this many iterations (0: never).
    int stagnation_window = 0;
    /// Called once per iteration with its number (1, 2, …) and its stopping measure, for
    /// progress or logging; empty: not called. It runs on the solving thread, between
    /// iterations, so it may print but must not touch the solve's vectors.
    std::function<void(int iteration, double measure)> on_iteration{};

    /// \throws invalid_parameter naming the first value out of range
    void validate() const
    {
        if (!(tolerance > 0.0) || !std::isfinite(tolerance))
            throw invalid_parameter("stopping: tolerance = " + sphaml::to_text(tolerance) + ", expected a positive finite value");
        if (max_iterations < 1)
            throw invalid_parameter("stopping: max_iterations = " + std::to_string(max_iterations) + ", expected >= 1");
        if (!(divergence_factor > 1.0))
            throw invalid_parameter("stopping: divergence_factor = " + sphaml::to_text(divergence_factor) + ", expected > 1");
        if (stagnation_window < 0)
            throw invalid_parameter("stopping: stagnation_window = " + std::to_string(stagnation_window) +
                                    ", expected >= 0");
    }
};

/// Tracks the measure of one solve and says when to stop.
class convergence_monitor {
public:
    /// \throws invalid_parameter when `prm` does not validate
    explicit convergence_monitor(stopping_params prm) : prm_(prm) { prm_.validate(); }

    /// Records the measure of iteration `history().size()+1`, given its raw (unnormalised)
    /// value and the normaliser (first update for Eqs. 21–22, ‖b‖ for the residual).
    /// Returns a status when the solve must stop.
    std::optional<solve_status> record(double raw, double normaliser) { return record(raw, normaliser, true); }

    /// Replaces the measure of the last iteration and re-applies the rule: a solver whose
    /// recursively updated residual met the tolerance records the true residual instead.
    /// The iteration callback is not called again.
    std::optional<solve_status> amend_last(double raw, double normaliser)
    {
        if (!history_.empty()) {
            history_.pop_back();
            best_ = previous_best_;
            best_iteration_ = previous_best_iteration_;
        }
        return record(raw, normaliser, false);
    }

    /// The measure after each iteration so far.
    const std::vector<double>& history() const { return history_; }
    /// Moves the history out (the monitor is done).
    std::vector<double> take_history() { return std::move(history_); }
    /// Why the solve stopped, for anything but convergence.
    const std::string& message() const { return message_; }
    /// Iterations recorded so far.
    int iterations() const { return static_cast<int>(history_.size()); }
    /// The last measure recorded (0 before the first).
    double last() const { return history_.empty() ? 0.0 : history_.back(); }
    /// The rule this monitor applies.
    const stopping_params& parameters() const { return prm_; }

private:
    std::optional<solve_status> record(double raw, double normaliser, bool notify)
    {
        previous_best_ = best_;
        previous_best_iteration_ = best_iteration_;
        if (!std::isfinite(raw)) {
            history_.push_back(raw);
            if (notify && prm_.on_iteration) prm_.on_iteration(static_cast<int>(history_.size()), raw);
            message_ = "non-finite stopping measure at iteration " + std::to_string(history_.size());
            return solve_status::non_finite;
        }
        const double m = normaliser > 0.0 ? raw / normaliser : (raw == 0.0 ? 0.0 : raw);
        history_.push_back(m);
        const int it = static_cast<int>(history_.size());
        if (notify && prm_.on_iteration) prm_.on_iteration(it, m);
        if (it == 1) first_ = m;
        if (m < best_) {
            best_ = m;
            best_iteration_ = it;
        }
        if (m < prm_.tolerance) return solve_status::converged;
        if (it > 1 && m > prm_.divergence_factor * std::max(first_, std::numeric_limits<double>::min())) {
            message_ = "measure " + sphaml::to_text(m) + " at iteration " + std::to_string(it) + " exceeds " +
                       sphaml::to_text(prm_.divergence_factor) + " x its first value " + sphaml::to_text(first_);
            return solve_status::diverged;
        }
        if (prm_.stagnation_window > 0 && it - best_iteration_ >= prm_.stagnation_window) {
            message_ = "no new minimum of the measure since iteration " + std::to_string(best_iteration_) + " (" +
                       sphaml::to_text(best_) + "), window " + std::to_string(prm_.stagnation_window);
            return solve_status::stagnated;
        }
        if (it >= prm_.max_iterations) {
            message_ = "iteration limit " + std::to_string(prm_.max_iterations) + " reached at measure " + sphaml::to_text(m);
            return solve_status::max_iterations;
        }
        return std::nullopt;
    }

    stopping_params prm_;
    std::vector<double> history_;
    double first_ = 0.0, best_ = std::numeric_limits<double>::infinity();
    int best_iteration_ = 0;
    double previous_best_ = std::numeric_limits<double>::infinity(); // before the last record
    int previous_best_iteration_ = 0;
    std::string message_;
};

/// The last word on every solve, once the true residual ‖b − Ax‖ of the returned x has been
/// recomputed: fills `relative_residual` and `residual_reduction`, and takes `converged` back
/// (to `stagnated`, saying why) unless the true residual fell below the initial guess's and,
/// under the relative-residual rule, below the tolerance. The update rules (Eqs. 21, 22)
/// measure how x moves, not how well it solves the system: a singular or inconsistent system
/// can stop moving far from any solution.
/// \param rep      the report, its status, iterations and message as the iteration left them
/// \param initial  ‖b − A x₀‖
/// \param final    ‖b − A x‖ of the returned x
/// \param b_norm   ‖b‖
/// \param prm      the stopping rule the solver ran
inline void confirm_converged(solve_report& rep, double initial, double final, double b_norm,
                              const stopping_params& prm)
{
    rep.relative_residual = b_norm > 0.0 ? final / b_norm : final;
    rep.residual_reduction = initial > 0.0 ? final / initial : 0.0;
    if (rep.status != solve_status::converged || initial == 0.0) return;
    const bool fell = final < initial;
    const bool within = prm.criterion != stopping_criterion::relative_residual || rep.relative_residual < prm.tolerance;
    if (fell && within) return;
    rep.status = solve_status::stagnated;
    rep.message = std::string("the stopping rule (") + to_string(prm.criterion) + ", tolerance " +
                  sphaml::to_text(prm.tolerance) + ") held after " + std::to_string(rep.iterations) +
                  " iterations, but the recomputed residual |b - Ax| = " + sphaml::to_text(final) +
                  (fell ? " is above the tolerance: |b - Ax|/|b| = " + sphaml::to_text(rep.relative_residual)
                        : " did not fall below the initial " + sphaml::to_text(initial)) +
                  " (a singular or inconsistent system?)";
}

/// The check a solver with a recursively updated residual (CG, BiCGStab, GMRES's estimate)
/// makes when the monitor says `converged`: the recursion drifts from b − Ax by round-off,
/// so a tolerance below the attainable accuracy would otherwise "converge" on a residual
/// that is not there. The true residual replaces the recursive one in the history; the solver
/// restarts from it once per apparent convergence, and a restart that did not at least halve
/// the true residual ends the solve as `stagnated`.
class true_residual_check {
public:
    /// \param initial  ‖b − A x₀‖, the reference of the first restart
    explicit true_residual_check(double initial) : previous_(initial) {}

    /// Returns the status to stop with, or nullopt: restart from the true residual.
    std::optional<solve_status> operator()(convergence_monitor& monitor, double true_norm, double scale,
                                           std::string& message)
    {
        const double tol = monitor.parameters().tolerance;
        if (true_norm / scale < tol) return solve_status::converged;
        const int it = monitor.iterations();
        const auto status = monitor.amend_last(true_norm, scale);
        if (!(true_norm < 0.5 * previous_) || !std::isfinite(true_norm)) {
            message = "the recursive residual met the tolerance " + sphaml::to_text(tol) + " at iteration " +
                      std::to_string(it) + " but the true residual |b - Ax|/|b| is " +
                      sphaml::to_text(true_norm / scale) + ", no better than " + sphaml::to_text(previous_ / scale) +
                      " before: the tolerance is below the attainable accuracy";
            return std::isfinite(true_norm) ? solve_status::stagnated : solve_status::non_finite;
        }
        previous_ = true_norm;
        if (status) message = monitor.message();
        return status;
    }

    /// What every Krylov solver does when its recursive residual says `converged`: computes
    /// the true residual into `work`, lets it decide, and puts it in the history in place of
    /// the recursive one. nullopt: restart from `work`.
    template <class Scalar, class Index>
    std::optional<solve_status> confirm(convergence_monitor& monitor, const sparse::csr_matrix<Scalar, Index>& a,
                                        const std::vector<Scalar>& b, const std::vector<Scalar>& x,
                                        std::vector<Scalar>& work, double scale, solve_report& rep)
    {
        sparse::residual(a, b, x, work);
        const auto status = (*this)(monitor, static_cast<double>(sparse::norm2(work)), scale, rep.message);
        rep.residual_history.back() = monitor.last();
        return status;
    }

private:
    double previous_;
};

} // namespace sphaml::solver
