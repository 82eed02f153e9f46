#pragma once
/// \file
/// hypre's PCG preconditioned by BoomerAMG, configured from sphaml's AML parameters, ending
/// with a solve_report like every sphaml solver's.

#include <mpi.h>

#include <HYPRE_krylov.h>
#include <HYPRE_parcsr_ls.h>

#include <cmath>
#include <string>
#include <vector>

#include "../aml/cycle.hpp"
#include "../aml/selectable_policies.hpp"
#include "../core/stopwatch.hpp"
#include "../solver/solve_report.hpp"
#include "hypre_system.hpp"

namespace sphaml::mpi {

/// The smoothers the distributed solve offers, each symmetric over a V-cycle (CG needs that).
enum class boomeramg_smoother {
    hybrid_gauss_seidel,   ///< hybrid Gauss–Seidel: forward down, backward up (hypre relax types 3 / 4)
    l1_gauss_seidel        ///< ℓ1 hybrid Gauss–Seidel, forward down, backward up (13 / 14; hypre's default)
};

/// BoomerAMG's settings in sphaml's terms. The defaults are the paper's (Table 4: θ = 0.25,
/// Ruge–Stüben splitting, classical interpolation, V(2,2) with Gauss–Seidel), as sphaml-solve's;
/// on 3D matrices HMIS with extended+i interpolation, p_max = 4 and aggressive_levels = 1 keep
/// the operator complexity low (hypre's own defaults but for the aggressive level).
struct boomeramg_params {
    double theta = 0.25;                                          ///< strength threshold θ (Eq. 24)
    aml::split_kind split = aml::split_kind::ruge_stueben;        ///< RS → Falgout (6), PMIS (8), HMIS (10)
    aml::interpolation_kind interpolation = aml::interpolation_kind::standard; ///< classical (0), direct (3), extended+i (6)
    int p_max = 0;                                                ///< interpolation weights a row keeps (0: all)
    boomeramg_smoother smoother = boomeramg_smoother::hybrid_gauss_seidel; ///< the smoother of every level but the coarsest
    aml::cycle_type cycle = aml::cycle_type::V;                   ///< V (1) or W (2)
    int nu1 = 2;                                                  ///< pre-smoothing sweeps
    int nu2 = 2;                                                  ///< post-smoothing sweeps
    int aggressive_levels = 0;                                    ///< hypre's AggNumLevels (multipass interpolation there)
    int max_levels = 30;  ///< levels including the finest
    int coarse_size = 32; ///< coarsest level at most this many rows (then Gaussian elimination)

    /// \throws invalid_parameter naming the first value out of range
    void validate() const
    {
        if (!(theta > 0.0 && theta < 1.0))
            throw invalid_parameter("boomeramg: theta = " + to_text(theta) + ", expected 0 < theta < 1");
        if (p_max < 0) throw invalid_parameter("boomeramg: p_max = " + std::to_string(p_max) + ", expected >= 0");
        if (cycle != aml::cycle_type::V && cycle != aml::cycle_type::W)
            throw invalid_parameter(std::string("boomeramg: cycle = ") + aml::to_string(cycle) + ", expected V or W");
        if (nu1 < 1 || nu2 < 1)
            throw invalid_parameter("boomeramg: nu1 = " + std::to_string(nu1) + ", nu2 = " + std::to_string(nu2) +
                                    ", expected both >= 1 (a symmetric cycle for CG)");
        if (aggressive_levels < 0)
            throw invalid_parameter("boomeramg: aggressive_levels = " + std::to_string(aggressive_levels) +
                                    ", expected >= 0");
        if (max_levels < 1)
            throw invalid_parameter("boomeramg: max_levels = " + std::to_string(max_levels) + ", expected >= 1");
        if (coarse_size < 1)
            throw invalid_parameter("boomeramg: coarse_size = " + std::to_string(coarse_size) + ", expected >= 1");
    }
};

/// When PCG stops: ‖r_k‖₂ / ‖b‖₂ ≤ tolerance (hypre's two-norm criterion, the recursive
/// residual), or max_iterations.
struct pcg_stopping {
    double tolerance = 1e-8;   ///< on ‖r_k‖₂ / ‖b‖₂
    int max_iterations = 1000; ///< PCG iterations at most

    /// \throws invalid_parameter naming the first value out of range
    void validate() const
    {
        if (!(tolerance > 0.0 && tolerance < 1.0))
            throw invalid_parameter("pcg: tolerance = " + to_text(tolerance) + ", expected 0 < tolerance < 1");
        if (max_iterations < 1)
            throw invalid_parameter("pcg: max_iterations = " + std::to_string(max_iterations) + ", expected >= 1");
    }
};

/// When FlexGMRES stops: ‖r_k‖₂ / ‖b‖₂ ≤ tolerance (its own residual estimate), or
/// max_iterations; it restarts every `restart` iterations.
struct gmres_stopping {
    double tolerance = 1e-8;   ///< on ‖r_k‖₂ / ‖b‖₂
    int max_iterations = 1000; ///< FlexGMRES iterations at most
    int restart = 30;          ///< Krylov vectors kept before a restart (hypre's KDim)

    /// \throws invalid_parameter naming the first value out of range
    void validate() const
    {
        if (!(tolerance > 0.0 && tolerance < 1.0))
            throw invalid_parameter("flexgmres: tolerance = " + to_text(tolerance) + ", expected 0 < tolerance < 1");
        if (max_iterations < 1)
            throw invalid_parameter("flexgmres: max_iterations = " + std::to_string(max_iterations) +
                                    ", expected >= 1");
        if (restart < 1)
            throw invalid_parameter("flexgmres: restart = " + std::to_string(restart) + ", expected >= 1");
    }
};

namespace detail {
/// The preconditioner hypre's PCG calls: one BoomerAMG cycle, after recording ‖r‖ of the
/// residual PCG hands it (that is the iteration's residual history).
struct recording_amg {
    HYPRE_Solver amg = nullptr;
    std::vector<double> norms;
};

inline HYPRE_Int recording_setup(HYPRE_Solver self, HYPRE_ParCSRMatrix a, HYPRE_ParVector b, HYPRE_ParVector x)
{
    auto* r = reinterpret_cast<recording_amg*>(self);
    return HYPRE_BoomerAMGSetup(r->amg, a, b, x);
}

inline HYPRE_Int recording_solve(HYPRE_Solver self, HYPRE_ParCSRMatrix a, HYPRE_ParVector residual,
                                 HYPRE_ParVector z)
{
    auto* r = reinterpret_cast<recording_amg*>(self);
    double rr = 0.0;
    HYPRE_ParVectorInnerProd(residual, residual, &rr);
    r->norms.push_back(std::sqrt(rr));
    return HYPRE_BoomerAMGSolve(r->amg, a, residual, z);
}

/// One BoomerAMG cycle and nothing else (FlexGMRES applies it to Krylov vectors, not residuals).
inline HYPRE_Int forwarding_solve(HYPRE_Solver self, HYPRE_ParCSRMatrix a, HYPRE_ParVector b, HYPRE_ParVector x)
{
    return HYPRE_BoomerAMGSolve(reinterpret_cast<recording_amg*>(self)->amg, a, b, x);
}

/// FlexGMRES's per-iteration hook: it hands over its relative residual estimate.
inline HYPRE_Int recording_modify(HYPRE_Solver self, HYPRE_Int /*iteration*/, HYPRE_Real relative_residual)
{
    reinterpret_cast<recording_amg*>(self)->norms.push_back(relative_residual);
    return 0;
}

inline int coarsen_type(aml::split_kind s)
{
    switch (s) {
    case aml::split_kind::ruge_stueben: return 6; // Falgout: Ruge–Stüben inside a rank, CLJP across ranks
    case aml::split_kind::pmis: return 8;
    case aml::split_kind::hmis: return 10;
    }
    return 10;
}

inline int interp_type(aml::interpolation_kind k)
{
    switch (k) {
    case aml::interpolation_kind::standard: return 0; // classical (modified) interpolation, Eq. 27
    case aml::interpolation_kind::direct: return 3;
    case aml::interpolation_kind::extended_i: return 6;
    }
    return 6;
}
} // namespace detail

namespace detail {
/// Creates pre.amg with the settings of `prm`: one cycle per application.
inline void make_boomeramg(recording_amg& pre, const boomeramg_params& prm)
{
    hypre_check(HYPRE_BoomerAMGCreate(&pre.amg), "BoomerAMGCreate");
    HYPRE_Solver amg = pre.amg;
    hypre_check(HYPRE_BoomerAMGSetStrongThreshold(amg, prm.theta), "BoomerAMGSetStrongThreshold");
    hypre_check(HYPRE_BoomerAMGSetMaxRowSum(amg, 1.0), "BoomerAMGSetMaxRowSum"); // off: Eq. 24 as it stands
    hypre_check(HYPRE_BoomerAMGSetCoarsenType(amg, detail::coarsen_type(prm.split)), "BoomerAMGSetCoarsenType");
    hypre_check(HYPRE_BoomerAMGSetInterpType(amg, detail::interp_type(prm.interpolation)), "BoomerAMGSetInterpType");
    hypre_check(HYPRE_BoomerAMGSetPMaxElmts(amg, prm.p_max), "BoomerAMGSetPMaxElmts");
    hypre_check(HYPRE_BoomerAMGSetAggNumLevels(amg, prm.aggressive_levels), "BoomerAMGSetAggNumLevels");
    const bool l1 = prm.smoother == boomeramg_smoother::l1_gauss_seidel;
    hypre_check(HYPRE_BoomerAMGSetCycleRelaxType(amg, l1 ? 13 : 3, 1), "BoomerAMGSetCycleRelaxType(down)");
    hypre_check(HYPRE_BoomerAMGSetCycleRelaxType(amg, l1 ? 14 : 4, 2), "BoomerAMGSetCycleRelaxType(up)");
    hypre_check(HYPRE_BoomerAMGSetCycleRelaxType(amg, 9, 3), "BoomerAMGSetCycleRelaxType(coarsest)");
    hypre_check(HYPRE_BoomerAMGSetCycleNumSweeps(amg, prm.nu1, 1), "BoomerAMGSetCycleNumSweeps(down)");
    hypre_check(HYPRE_BoomerAMGSetCycleNumSweeps(amg, prm.nu2, 2), "BoomerAMGSetCycleNumSweeps(up)");
    hypre_check(HYPRE_BoomerAMGSetCycleNumSweeps(amg, 1, 3), "BoomerAMGSetCycleNumSweeps(coarsest)");
    hypre_check(HYPRE_BoomerAMGSetCycleType(amg, prm.cycle == aml::cycle_type::W ? 2 : 1), "BoomerAMGSetCycleType");
    hypre_check(HYPRE_BoomerAMGSetMaxLevels(amg, prm.max_levels), "BoomerAMGSetMaxLevels");
    hypre_check(HYPRE_BoomerAMGSetMaxCoarseSize(amg, prm.coarse_size), "BoomerAMGSetMaxCoarseSize");
    hypre_check(HYPRE_BoomerAMGSetTol(amg, 0.0), "BoomerAMGSetTol"); // one cycle per application
    hypre_check(HYPRE_BoomerAMGSetMaxIter(amg, 1), "BoomerAMGSetMaxIter");
    hypre_check(HYPRE_BoomerAMGSetPrintLevel(amg, 0), "BoomerAMGSetPrintLevel");

}

/// The status of a Krylov solve from hypre's verdict and our true residual.
inline void finish_report(solver::solve_report& rep, const char* method, bool converged, double final_norm,
                          double tolerance, double true_residual)
{
    rep.final_measure = final_norm;
    rep.relative_residual = true_residual;
    if (!std::isfinite(true_residual) || !std::isfinite(final_norm)) {
        rep.status = solver::solve_status::non_finite;
        rep.message = std::string(method) + ": the residual is not finite (" + to_text(true_residual) + ")";
    } else if (converged && true_residual <= tolerance) {
        rep.status = solver::solve_status::converged;
    } else if (converged) {
        rep.status = solver::solve_status::stagnated;
        rep.message = std::string(method) + ": recursive residual " + to_text(final_norm) + " met the tolerance " +
                      to_text(tolerance) + ", the true residual " + to_text(true_residual) + " did not";
    } else {
        rep.status = solver::solve_status::max_iterations;
        rep.message = std::string(method) + ": " + std::to_string(rep.iterations) + " iterations, residual " +
                      to_text(final_norm) + " above the tolerance " + to_text(tolerance);
    }
}

/// Destroys a Krylov solver and its BoomerAMG on every way out.
struct krylov_guard {
    HYPRE_Solver& amg;
    HYPRE_Solver& krylov;
    HYPRE_Int (*destroy)(HYPRE_Solver);
    ~krylov_guard()
    {
        if (krylov) destroy(krylov);
        if (amg) HYPRE_BoomerAMGDestroy(amg);
    }
};

/// Runs a Krylov solver's setup and solve, timing both into `rep`. A solve that stops at its
/// iteration limit sets hypre's convergence error bit: that is a status here, not a failure.
template <class Setup, class Solve>
void timed_setup_and_solve(solver::solve_report& rep, Setup&& setup, Solve&& solve, const char* solve_name)
{
    stopwatch clock;
    setup();
    rep.setup_seconds = clock.seconds();
    clock.restart();
    const HYPRE_Int code = solve();
    rep.solve_seconds = clock.seconds();
    if (code != 0 && !HYPRE_CheckError(code, HYPRE_ERROR_CONV)) hypre_check(code, solve_name);
    HYPRE_ClearAllErrors();
}
} // namespace detail

/// Solves the system of `sys` by hypre's PCG with one BoomerAMG cycle as preconditioner,
/// starting from the solution vector's current values. Collective over sys.comm().
/// The report's history is the recursive ‖r_k‖/‖b‖ (history[k] after iteration k+1), its
/// relative_residual the true ‖b − Aψ‖/‖b‖ computed afterwards; a converged recursive residual
/// whose true residual stays above the tolerance is reported as stagnated.
/// \throws invalid_parameter when a parameter is out of range
/// \throws hypre_failure when a hypre call fails
inline solver::solve_report boomeramg_pcg(hypre_system& sys, const boomeramg_params& prm = {},
                                          const pcg_stopping& stop = {})
{
    prm.validate();
    stop.validate();
    detail::recording_amg pre;
    HYPRE_Solver pcg = nullptr;
    const detail::krylov_guard guard{pre.amg, pcg, HYPRE_ParCSRPCGDestroy};

    detail::make_boomeramg(pre, prm);
    hypre_check(HYPRE_ParCSRPCGCreate(sys.comm(), &pcg), "ParCSRPCGCreate");
    hypre_check(HYPRE_ParCSRPCGSetTol(pcg, stop.tolerance), "ParCSRPCGSetTol");
    hypre_check(HYPRE_ParCSRPCGSetTwoNorm(pcg, 1), "ParCSRPCGSetTwoNorm");
    hypre_check(HYPRE_ParCSRPCGSetMaxIter(pcg, stop.max_iterations), "ParCSRPCGSetMaxIter");
    hypre_check(HYPRE_ParCSRPCGSetPrintLevel(pcg, 0), "ParCSRPCGSetPrintLevel");
    hypre_check(HYPRE_ParCSRPCGSetPrecond(pcg, detail::recording_solve, detail::recording_setup,
                                          reinterpret_cast<HYPRE_Solver>(&pre)),
                "ParCSRPCGSetPrecond");

    solver::solve_report rep;
    detail::timed_setup_and_solve(
        rep,
        [&] { hypre_check(HYPRE_ParCSRPCGSetup(pcg, sys.matrix(), sys.rhs(), sys.solution()), "ParCSRPCGSetup"); },
        [&] { return HYPRE_ParCSRPCGSolve(pcg, sys.matrix(), sys.rhs(), sys.solution()); }, "ParCSRPCGSolve");

    HYPRE_Int iterations = 0, converged = 0;
    double final_norm = 0.0;
    hypre_check(HYPRE_ParCSRPCGGetNumIterations(pcg, &iterations), "ParCSRPCGGetNumIterations");
    hypre_check(HYPRE_ParCSRPCGGetFinalRelativeResidualNorm(pcg, &final_norm),
                "ParCSRPCGGetFinalRelativeResidualNorm");
    hypre_check(HYPRE_PCGGetConverged(pcg, &converged), "PCGGetConverged");
    rep.iterations = static_cast<int>(iterations);

    double bb = 0.0;
    hypre_check(HYPRE_ParVectorInnerProd(sys.rhs(), sys.rhs(), &bb), "ParVectorInnerProd");
    const double b_norm = bb > 0.0 ? std::sqrt(bb) : 1.0;
    // norms[0] is the initial residual (PCG's first preconditioner call), norms[k] the one
    // after iteration k.
    for (std::size_t k = 1; k < pre.norms.size(); ++k) rep.history.push_back(pre.norms[k] / b_norm);
    rep.residual_history = rep.history;
    if (rep.iterations > 0 && !pre.norms.empty() && pre.norms[0] > 0.0)
        rep.convergence_factor = std::pow(final_norm * b_norm / pre.norms[0], 1.0 / rep.iterations);
    detail::finish_report(rep, "hypre PCG", converged != 0, final_norm, stop.tolerance, sys.relative_residual());
    return rep;
}


/// Solves the system of `sys` by hypre's flexible GMRES with one BoomerAMG cycle as
/// preconditioner (for the non-symmetric least-squares operator), starting from the solution
/// vector's current values. Collective over sys.comm(). The history is FlexGMRES's own
/// ‖r_k‖/‖b‖ estimate at each iteration, relative_residual the true one computed afterwards.
/// \throws invalid_parameter when a parameter is out of range
/// \throws hypre_failure when a hypre call fails
inline solver::solve_report boomeramg_flexgmres(hypre_system& sys, const boomeramg_params& prm = {},
                                                const gmres_stopping& stop = {})
{
    prm.validate();
    stop.validate();
    detail::recording_amg pre;
    HYPRE_Solver gmres = nullptr;
    const detail::krylov_guard guard{pre.amg, gmres, HYPRE_ParCSRFlexGMRESDestroy};
    detail::make_boomeramg(pre, prm);
    hypre_check(HYPRE_ParCSRFlexGMRESCreate(sys.comm(), &gmres), "ParCSRFlexGMRESCreate");
    hypre_check(HYPRE_ParCSRFlexGMRESSetKDim(gmres, stop.restart), "ParCSRFlexGMRESSetKDim");
    hypre_check(HYPRE_ParCSRFlexGMRESSetTol(gmres, stop.tolerance), "ParCSRFlexGMRESSetTol");
    hypre_check(HYPRE_ParCSRFlexGMRESSetMaxIter(gmres, stop.max_iterations), "ParCSRFlexGMRESSetMaxIter");
    hypre_check(HYPRE_ParCSRFlexGMRESSetPrintLevel(gmres, 0), "ParCSRFlexGMRESSetPrintLevel");
    // The history comes from the per-iteration hook, which gets the preconditioner's data.
    hypre_check(HYPRE_ParCSRFlexGMRESSetPrecond(gmres, detail::forwarding_solve, detail::recording_setup,
                                                reinterpret_cast<HYPRE_Solver>(&pre)),
                "ParCSRFlexGMRESSetPrecond");
    hypre_check(HYPRE_FlexGMRESSetModifyPC(gmres, detail::recording_modify), "FlexGMRESSetModifyPC");

    solver::solve_report rep;
    detail::timed_setup_and_solve(
        rep,
        [&] {
            hypre_check(HYPRE_ParCSRFlexGMRESSetup(gmres, sys.matrix(), sys.rhs(), sys.solution()),
                        "ParCSRFlexGMRESSetup");
        },
        [&] { return HYPRE_ParCSRFlexGMRESSolve(gmres, sys.matrix(), sys.rhs(), sys.solution()); },
        "ParCSRFlexGMRESSolve");

    HYPRE_Int iterations = 0, converged = 0;
    double final_norm = 0.0;
    hypre_check(HYPRE_ParCSRFlexGMRESGetNumIterations(gmres, &iterations), "ParCSRFlexGMRESGetNumIterations");
    hypre_check(HYPRE_ParCSRFlexGMRESGetFinalRelativeResidualNorm(gmres, &final_norm),
                "ParCSRFlexGMRESGetFinalRelativeResidualNorm");
    hypre_check(HYPRE_FlexGMRESGetConverged(gmres, &converged), "FlexGMRESGetConverged");
    rep.iterations = static_cast<int>(iterations);
    rep.history = pre.norms;
    rep.residual_history = rep.history;
    if (rep.iterations > 0 && final_norm > 0.0) rep.convergence_factor = std::pow(final_norm, 1.0 / rep.iterations);
    detail::finish_report(rep, "hypre FlexGMRES", converged != 0, final_norm, stop.tolerance, sys.relative_residual());
    return rep;
}

} // namespace sphaml::mpi
