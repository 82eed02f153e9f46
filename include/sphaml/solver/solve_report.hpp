#pragma once
/// \file
/// How a solve ended, with its history.

#include <string>
#include <vector>

namespace sphaml::solver {

/// Every way a solve can end.
enum class solve_status {
    converged,      ///< the stopping measure fell below the tolerance
    max_iterations, ///< the iteration limit came first
    diverged,       ///< the measure grew past divergence_factor × its initial value
    stagnated,      ///< no new minimum of the measure over the stagnation window, or a true
                    ///< residual that stays above the tolerance its recursive update met
    breakdown,      ///< a zero or negative pivot / curvature (e.g. CG on a non-SPD operator)
    non_finite      ///< NaN or ∞ appeared; the returned iterate is the last finite one
};

/// The status's name as the reports and tools print it.
inline const char* to_string(solve_status s)
{
    switch (s) {
    case solve_status::converged: return "converged";
    case solve_status::max_iterations: return "max_iterations";
    case solve_status::diverged: return "diverged";
    case solve_status::stagnated: return "stagnated";
    case solve_status::breakdown: return "breakdown";
    case solve_status::non_finite: return "non_finite";
    }
    return "unknown";
}

/// The report every sphaml solver returns.
struct [[nodiscard]] solve_report {
    solve_status status = solve_status::max_iterations; ///< how the solve ended
    int iterations = 0;                                 ///< iterations (sweeps, cycles or Krylov steps) run
    /// Final value of the stopping measure (relative, as compared with the tolerance).
    double final_measure = 0.0;
    /// ‖b − Aψ‖ / ‖b‖ of the returned ψ, computed after the iteration.
    double relative_residual = 0.0;
    /// ‖b − Aψ‖ / ‖b − Aψ₀‖: how far the true residual of the returned ψ fell from the initial
    /// guess's, recomputed after the iteration (a solve is `converged` only when it fell; 0 when
    /// ψ₀ was exact).
    double residual_reduction = 0.0;
    /// What the caller should know about a result that converged: a discretization used where
    /// its order is known to drop (see docs/verification.md), passed on from the assembly.
    std::vector<std::string> warnings;
    /// The stopping measure after each iteration (history[k] after iteration k+1).
    std::vector<double> history;
    /// ‖b − Aψ‖/‖b‖ after each iteration, when the solver tracks it (AML and Krylov solvers).
    std::vector<double> residual_history;
    /// Geometric mean of the per-iteration residual reduction, (‖r_k‖/‖r_0‖)^(1/k); 0 if untracked.
    double convergence_factor = 0.0;
    double setup_seconds = 0.0; ///< wall-clock seconds of the hierarchy's setup (0 without one)
    double solve_seconds = 0.0; ///< wall-clock seconds of the iteration
    /// Human-readable detail for anything but convergence (and, from poisson_solver, for a
    /// convergence to the attainable accuracy).
    std::string message;
    /// Set by poisson_solver: the configuration it ran (`lattice-cg`, `fast-cg`, `lattice-gmres`,
    /// `fast-gmres` or `paper`); empty from the other solvers.
    std::string configuration;
    /// Set by poisson_solver: why it chose that configuration (what it measured on A).
    std::string configuration_reason;

    /// status == converged.
    bool converged() const { return status == solve_status::converged; }
};

} // namespace sphaml::solver
