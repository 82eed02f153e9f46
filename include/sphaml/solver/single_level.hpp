#pragma once
/// \file
/// The single-level (SL) iteration: repeat a smoother's sweep until the stopping rule holds.

#include <cstdint>
#include <string>
#include <vector>

#include "../core/error.hpp"
#include "../core/stopwatch.hpp"
#include "../sparse/spmv.hpp"
#include "../sparse/vector_ops.hpp"
#include "convergence_monitor.hpp"
#include "solve_report.hpp"

namespace sphaml::solver {

/// The run-time choices of single_level_solve.
struct single_level_params {
    /// Eq. (21) to 1e-8; a run whose measure has made no new minimum for 1000 sweeps has
    /// stagnated (measured: at most 6 sweeps between minima on the paper's scenes, Np ≤ 128).
    stopping_params stopping{1e-8, 1000000, stopping_criterion::update, 1e8, 1000};
    /// The iterate is copied every this many iterations, so a solve that diverges or meets a
    /// non-finite value returns the last finite snapshot instead of garbage.
    int snapshot_interval = 16;
};

/// Solves A x = b by repeated sweeps of Smoother from the given x.
/// \tparam Smoother  a smoother class template (gauss_seidel, gauss_seidel_silva, ...)
/// \throws invalid_matrix when A is not square, has no diagonal index, or sizes differ
template <template <class, class> class Smoother, class Scalar, class Index>
solve_report single_level_solve(const sparse::csr_matrix<Scalar, Index>& a, const std::vector<Scalar>& b,
                                std::vector<Scalar>& x, single_level_params prm = {},
                                typename Smoother<Scalar, Index>::params smoother_prm = {})
{
    if (a.rows() != a.cols() || !a.has_diagonal_index())
        throw invalid_matrix("single_level_solve: expected a square matrix with a diagonal index, got " +
                             std::to_string(a.rows()) + " x " + std::to_string(a.cols()));
    if (b.size() != static_cast<std::size_t>(a.rows()))
        throw invalid_matrix("single_level_solve: b has " + std::to_string(b.size()) + " entries, expected " +
                             std::to_string(a.rows()));
    if (prm.snapshot_interval < 1)
        throw invalid_parameter("single_level_solve: snapshot_interval = " + std::to_string(prm.snapshot_interval) +
                                ", expected >= 1");
    x.resize(b.size(), Scalar(0));

    solve_report rep;
    stopwatch clock;
    const Smoother<Scalar, Index> smoother(a, smoother_prm);
    rep.setup_seconds = clock.seconds();
    clock.restart();

    convergence_monitor monitor(prm.stopping);
    const auto criterion = prm.stopping.criterion;
    const double b_norm = static_cast<double>(sparse::norm2(b));
    std::vector<Scalar> r, r_prev, snapshot(x);
    int snapshot_iteration = 0;
    sparse::residual(a, b, x, r_prev);
    const double r0 = static_cast<double>(sparse::norm2(r_prev));

    // Every sweep divides by a_ii: a zero, negative or non-finite pivot is a breakdown before
    // the first sweep (the SPH matrices A = −L have a positive diagonal).
    std::string pivot;
    for (Index i = 0; i < a.rows() && pivot.empty(); ++i)
        if (!(a.diagonal_value(i) > Scalar(0)) || !math::isfinite(a.diagonal_value(i)))
            pivot = "diagonal a_ii of row " + std::to_string(i) + " is " + to_text(a.diagonal_value(i)) +
                    ", expected a positive finite pivot";
    if (!pivot.empty()) rep.status = solve_status::breakdown;

    double first = 0.0;
    while (pivot.empty()) {
        const Scalar change2 = smoother.sweep(a, b, x);
        double raw = 0.0, normaliser = 0.0;
        switch (criterion) {
        case stopping_criterion::update:
            raw = static_cast<double>(math::sqrt(change2));
            break;
        case stopping_criterion::residual_change:
            sparse::residual(a, b, x, r);
            raw = static_cast<double>(sparse::distance2(r, r_prev));
            r.swap(r_prev);
            break;
        case stopping_criterion::relative_residual:
            sparse::residual(a, b, x, r);
            raw = static_cast<double>(sparse::norm2(r));
            break;
        }
        if (criterion == stopping_criterion::relative_residual) normaliser = b_norm;
        else {
            if (monitor.iterations() == 0) first = raw;
            normaliser = first;
        }
        const auto status = monitor.record(raw, normaliser);
        if (status) {
            rep.status = *status;
            break;
        }
        if (monitor.iterations() % prm.snapshot_interval == 0) {
            snapshot = x;
            snapshot_iteration = monitor.iterations();
        }
    }
    rep.iterations = monitor.iterations();
    rep.final_measure = monitor.last();
    rep.message = pivot.empty() ? monitor.message() : pivot;
    if ((rep.status == solve_status::non_finite || rep.status == solve_status::diverged) &&
        !sparse::all_finite(x)) {
        x = snapshot;
        rep.message += "; returned the finite iterate of iteration " + std::to_string(snapshot_iteration);
    }
    rep.history = monitor.take_history();
    rep.solve_seconds = clock.seconds();
    sparse::residual(a, b, x, r);
    confirm_converged(rep, r0, static_cast<double>(sparse::norm2(r)), b_norm, prm.stopping);
    return rep;
}

} // namespace sphaml::solver
