#pragma once
/// \file
/// One call that solves well by default: `poisson_solver` picks, from the matrix it is given,
/// the configuration the benchmarks measured fastest, keeps its hierarchy for further
/// right-hand sides, and says in the report what it ran and why. The rule and its figures are
/// in docs/benchmarks.md ("The facade's choice").

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "../aml/hierarchy.hpp"
#include "../aml/policies.hpp"
#include "../aml/selectable_policies.hpp"
#include "../core/error.hpp"
#include "../smoother/hybrid_gauss_seidel.hpp"
#include "../sph/linear_system.hpp"
#include "aml_solver.hpp"
#include "conjugate_gradient.hpp"
#include "gmres.hpp"
#include "mixed_precision.hpp"
#include "solve_report.hpp"

namespace sphaml::solver {

/// The configurations `poisson_solver` can run.
enum class configuration {
    automatic,  ///< chosen from the matrix (the default): one of the next three
    lattice_cg, ///< AML-CG on a Ruge–Stüben hierarchy with direct interpolation
    fast_cg,    ///< AML-CG on an HMIS hierarchy with extended+i interpolation (P_max 4)
    fast_gmres, ///< AML-GMRES(30) on the HMIS + extended+i hierarchy, for a non-symmetric A
    lattice_gmres, ///< AML-GMRES(30) on the Ruge–Stüben + direct hierarchy, for a non-symmetric A
    paper       ///< the paper's AML: V(2,2) cycles, Ruge–Stüben, Eqs. 27–28, serial Gauss–Seidel
};

/// The configuration's name as `sphaml-solve --solver` and the reports print it.
inline const char* to_string(configuration c)
{
    switch (c) {
    case configuration::automatic: return "auto";
    case configuration::lattice_cg: return "lattice-cg";
    case configuration::fast_cg: return "fast-cg";
    case configuration::fast_gmres: return "fast-gmres";
    case configuration::lattice_gmres: return "lattice-gmres";
    case configuration::paper: return "paper";
    }
    return "unknown";
}

/// The scalar of the hierarchy that preconditions the Krylov method.
enum class precision_mode {
    full,  ///< the system's scalar (the default)
    mixed, ///< float: a float copy of A and a float hierarchy, the Krylov method in the system's scalar
    /// the finest level on A in the system's scalar (its smoother and fused residual as in
    /// `full`), every coarser level in float: the setup runs in full precision and is then cast
    coarse_float,
};

/// "full", "mixed" or "coarse-float".
inline const char* to_string(precision_mode p)
{
    switch (p) {
    case precision_mode::full: return "full";
    case precision_mode::mixed: return "mixed";
    case precision_mode::coarse_float: return "coarse-float";
    }
    return "unknown";
}

/// What `poisson_solver::refresh` keeps of its hierarchy for a new matrix on the same unknowns,
/// from the most to the least work.
enum class hierarchy_reuse {
    none,          ///< nothing: the traits measured and the configuration chosen anew, a fresh setup
    splitting,     ///< every level's C/F splitting; strength, P, Galerkin products and smoothers anew
    interpolation, ///< every level's splitting and P (AMGCL's rebuild); Galerkin products and smoothers anew
    hierarchy,     ///< every coarse level as it is; only the finest level's smoother anew
};

/// "none", "splitting", "interpolation" or "hierarchy".
inline const char* to_string(hierarchy_reuse r)
{
    switch (r) {
    case hierarchy_reuse::none: return "none";
    case hierarchy_reuse::splitting: return "splitting";
    case hierarchy_reuse::interpolation: return "interpolation";
    case hierarchy_reuse::hierarchy: return "hierarchy";
    }
    return "unknown";
}

/// The run-time choices of `poisson_solver`.
struct poisson_solver_options {
    /// `automatic`, or one configuration by name.
    configuration method = configuration::automatic;
    /// The hierarchy's scalar: the system's, or float inside the system's Krylov method
    /// (`mixed`: every level; `coarse_float`: all but the finest; neither for `paper`, whose AML
    /// iteration has no outer method in the system's scalar).
    precision_mode precision = precision_mode::full;
    /// Converged when ‖b − Aψ‖₂/‖b‖₂ falls below this. 1e-12 keeps the iteration error below
    /// 0.006 of the discretization error on every scene, operator and size measured
    /// (bench/reference/tolerance/: 2D Np ≤ 1024, 3D Np ≤ 64), for 46 % more iterations than
    /// 1e-8; the paper's 1e-8 leaves it up to 187 times the discretization error where that
    /// error is small (a harmonic field with the second-order operator), 1e-10 up to 6.9 times.
    double tolerance = 1e-12;
    /// Also converged when the normwise backward error ‖b − Aψ‖∞ / (‖A‖∞ ‖ψ‖∞ + ‖b‖∞) is at
    /// most this: ψ is then as accurate as the arithmetic allows, even where the relative
    /// residual cannot reach `tolerance` (from 2D Np ≈ 2048 on, where ‖A‖∞ ∝ Δx⁻² makes the
    /// attainable ‖b − Aψ‖/‖b‖ about 3e-11, with a backward error of 2e-16). 0: never.
    double backward_tolerance = 1e-15;
    /// The backward-error rule above may end a solve only once the true residual has fallen
    /// to at most this fraction of the initial one (‖b − Aψ‖ ≤ this · ‖b − Aψ₀‖, the report's
    /// residual_reduction): a huge ψ gives a tiny backward error without solving anything, as
    /// on a singular system.
    double attainable_reduction = 1e-8;
    int max_iterations = 1000; ///< iterations (Krylov steps or AML cycles) before `max_iterations`
    /// Called once per iteration with its number and ‖b − Aψ‖/‖b‖ (for `paper`: the measure
    /// of its stopping rule); empty: not called.
    std::function<void(int iteration, double measure)> on_iteration{};
    /// `paper` only: its stopping rule (Eq. 21 by default, as in the paper; the others use the
    /// relative residual always).
    stopping_criterion paper_criterion = stopping_criterion::update;
    /// A is taken as symmetric when |a_ij − a_ji| ≤ this · max(|a_ij|, |a_ji|) for every pair.
    double symmetry_tolerance = 1e-12;
    /// A is taken as a lattice matrix when one diagonal value (to 1e-12 relative) is shared by
    /// at least this fraction of its rows: the interior rows of a uniform particle set repeat
    /// one stencil, those of a disordered set are all different.
    double lattice_share = 0.25;

    /// \throws invalid_parameter naming the bad value
    void validate() const
    {
        if (!(tolerance > 0.0) || !std::isfinite(tolerance))
            throw invalid_parameter("poisson_solver: tolerance = " + to_text(tolerance) +
                                    ", expected a positive finite value");
        if (max_iterations < 1)
            throw invalid_parameter("poisson_solver: max_iterations = " + std::to_string(max_iterations) +
                                    ", expected >= 1");
        if (!(lattice_share > 0.0 && lattice_share <= 1.0))
            throw invalid_parameter("poisson_solver: lattice_share = " + to_text(lattice_share) +
                                    ", expected a value in (0, 1]");
        if (!(attainable_reduction > 0.0 && attainable_reduction < 1.0))
            throw invalid_parameter("poisson_solver: attainable_reduction = " + to_text(attainable_reduction) +
                                    ", expected a value in (0, 1)");
        if (!(backward_tolerance >= 0.0) || !std::isfinite(backward_tolerance))
            throw invalid_parameter("poisson_solver: backward_tolerance = " + to_text(backward_tolerance) +
                                    ", expected a finite value >= 0");
        if (!(symmetry_tolerance >= 0.0) || !std::isfinite(symmetry_tolerance))
            throw invalid_parameter("poisson_solver: symmetry_tolerance = " + to_text(symmetry_tolerance) +
                                    ", expected a finite value >= 0");
        const auto m = static_cast<int>(method);
        if (m < 0 || m > static_cast<int>(configuration::paper))
            throw invalid_parameter("poisson_solver: method = " + std::to_string(m) + ", expected a configuration");
        if (precision != precision_mode::full && precision != precision_mode::mixed &&
            precision != precision_mode::coarse_float)
            throw invalid_parameter("poisson_solver: precision = " + std::to_string(static_cast<int>(precision)) +
                                    ", expected full, mixed or coarse_float");
        if (precision != precision_mode::full && method == configuration::paper)
            throw invalid_parameter(std::string("poisson_solver: precision = ") + to_string(precision) +
                                    " with method = paper: the paper's AML iteration has no outer Krylov method to "
                                    "keep the system's precision");
    }
};

/// What `poisson_solver` measured on its matrix to make its choice.
struct matrix_traits {
    bool symmetric = false;        ///< within symmetry_tolerance
    bool positive_diagonal = true; ///< every a_ii positive and finite
    double lattice_share = 0.0;    ///< the largest fraction of rows sharing one diagonal value
    double norm_inf = 0.0;         ///< ‖A‖∞, the largest absolute row sum (for the backward error)
    std::string first_bad_pivot;   ///< the first non-positive or non-finite a_ii, when there is one
};

namespace detail {
inline std::string percent(double fraction)
{
    char text[32];
    std::snprintf(text, sizeof text, "%.1f", 100.0 * fraction);
    return text;
}

/// Symmetric within `tolerance` (the same pass conjugate_gradient makes), without throwing.
template <class Scalar, class Index>
bool is_symmetric(const sparse::csr_matrix<Scalar, Index>& a, double tolerance)
{
    try {
        require_symmetric(a, tolerance, "poisson_solver");
        return true;
    } catch (const invalid_matrix&) {
        return false;
    }
}

/// t.positive_diagonal (with the first bad pivot) and t.norm_inf = ‖A‖∞.
template <class Scalar, class Index>
void measure_diagonal_and_norm(const sparse::csr_matrix<Scalar, Index>& a, matrix_traits& t)
{
    t.positive_diagonal = true;
    t.first_bad_pivot.clear();
    for (Index i = 0; i < a.rows() && t.positive_diagonal; ++i)
        if (!(a.diagonal_value(i) > Scalar(0)) || !math::isfinite(a.diagonal_value(i))) {
            t.positive_diagonal = false;
            t.first_bad_pivot = "a(" + std::to_string(i) + ", " + std::to_string(i) + ") = " +
                                to_text(a.diagonal_value(i));
        }
    t.norm_inf = 0.0;
    for (Index i = 0; i < a.rows(); ++i) {
        double row = 0.0;
        for (auto k = a.row_ptr()[i]; k < a.row_ptr()[i + 1]; ++k) row += std::abs(static_cast<double>(a.values()[k]));
        t.norm_inf = std::max(t.norm_inf, row);
    }
}

/// The largest fraction of rows whose diagonal values agree to 1e-12 relative.
template <class Scalar, class Index>
double largest_diagonal_share(const sparse::csr_matrix<Scalar, Index>& a)
{
    const Index n = a.rows();
    if (n == 0) return 0.0;
    std::vector<double> d(static_cast<std::size_t>(n));
    for (Index i = 0; i < n; ++i) d[static_cast<std::size_t>(i)] = static_cast<double>(a.diagonal_value(i));
    std::sort(d.begin(), d.end());
    std::size_t best = 1, run = 1;
    for (std::size_t k = 1; k < d.size(); ++k) {
        run = std::abs(d[k] - d[k - 1]) <= 1e-12 * std::max(std::abs(d[k]), std::abs(d[k - 1])) ? run + 1 : 1;
        best = std::max(best, run);
    }
    return static_cast<double>(best) / static_cast<double>(n);
}
} // namespace detail

/// The traits `poisson_solver` chooses by. \throws invalid_matrix for a non-square matrix or
/// one without its diagonal index.
template <class Scalar, class Index>
matrix_traits measure_traits(const sparse::csr_matrix<Scalar, Index>& a, const poisson_solver_options& opt = {})
{
    if (a.rows() != a.cols() || !a.has_diagonal_index())
        throw invalid_matrix("poisson_solver: matrix " + std::to_string(a.rows()) + " x " + std::to_string(a.cols()) +
                             (a.has_diagonal_index() ? "" : " without its diagonal index") +
                             ", expected a square matrix with its diagonal index");
    matrix_traits t;
    detail::measure_diagonal_and_norm(a, t);
    t.symmetric = detail::is_symmetric(a, opt.symmetry_tolerance);
    t.lattice_share = detail::largest_diagonal_share(a);
    return t;
}

/// Solves A ψ = b for the matrices of SPH Poisson problems, choosing its configuration.
///
/// The rule (`configuration::automatic`), measured in docs/benchmarks.md:
/// - A symmetric with a positive diagonal, rows repeating one stencil (uniform particles):
///   `lattice_cg` — AML-CG, one V(1,1) cycle of hybrid Gauss–Seidel (backward post-sweep) on a
///   Ruge–Stüben hierarchy with direct interpolation;
/// - A symmetric with a positive diagonal otherwise (disordered particles): `fast_cg` — the
///   same cycle on HMIS + extended+i (P_max 4);
/// - anything else (the least-squares operator is not symmetric): GMRES(30) right-preconditioned
///   by that cycle with the residual taken for any A, on the Ruge–Stüben + direct hierarchy when
///   the rows repeat one stencil (`lattice_gmres`), on HMIS + extended+i otherwise (`fast_gmres`).
///
/// A non-positive or non-finite diagonal entry is refused by every AML smoother: the solver is
/// then built without a hierarchy and every solve ends in `breakdown`, naming the entry.
///
/// The stopping rule: ‖b − Aψ‖/‖b‖ ≤ `tolerance`, or a backward error within
/// `backward_tolerance` once the residual can fall no further (see poisson_solver_options).
///
/// The matrix is referenced, not copied: it must outlive the solver. The hierarchy is built
/// once, in the constructor; each `solve` costs only its iterations, and `refresh` takes new
/// values on the same pattern for a fraction of a setup. Like the hierarchy, one
/// solver serves one solve at a time.
template <class Scalar = double, class Index = std::int32_t>
class poisson_solver {
public:
    using matrix = sparse::csr_matrix<Scalar, Index>; ///< the matrix type it solves
    /// The hierarchy of the fast configurations: run-time split and interpolation, hybrid GS.
    using fast_hierarchy = aml::hierarchy<Scalar, Index, aml::selectable_policies<smoother::hybrid_gauss_seidel>>;
    /// The paper's hierarchy.
    using paper_hierarchy = aml::hierarchy<Scalar, Index, aml::paper_policies>;
    /// The fast hierarchy in float, for precision_mode::mixed.
    using mixed_hierarchy = aml::hierarchy<float, Index, aml::selectable_policies<smoother::hybrid_gauss_seidel>>;

    /// Measures A, chooses the configuration and builds its hierarchy.
    /// \throws invalid_parameter for bad options, invalid_matrix for a matrix no solver takes
    explicit poisson_solver(const matrix& a, poisson_solver_options opt = {}) : a_(&a), opt_(std::move(opt))
    {
        opt_.validate();
        traits_ = measure_traits(a, opt_);
        choose();
        if (!traits_.positive_diagonal) return; // every smoother divides by a_ii
        build();
    }

    /// A new matrix on the same unknowns — the same particles with another conductivity,
    /// smoothing length or coefficient, or moved so that their neighbours changed — for the next
    /// solves, keeping what `reuse` says of the hierarchy (the configuration is kept unless
    /// `reuse` is none). The default keeps every level's C/F splitting and P and rebuilds the
    /// Galerkin products, the smoothers and the coarsest factorisation (aml::hierarchy::refresh,
    /// measured by sphaml-bench-reuse at 0.27–0.37 of a fresh setup, with no extra iteration
    /// after value changes of up to 50 %). With `coarse_float` precision, whose float levels
    /// keep nothing to refresh from, `splitting` and `interpolation` build the hierarchy anew.
    /// `a` replaces the referenced matrix and must outlive the solver; the report's
    /// setup_seconds is then the refresh's. Returns what was kept (none where a coarse_float
    /// hierarchy was built anew). traits() then has the new matrix's pivots and ‖A‖∞, and its
    /// symmetry where the configuration runs CG; the stencil share (and, for GMRES, the
    /// symmetry) are the first matrix's. A refresh that fails after it began leaves a solver
    /// whose solves end in `breakdown`, saying so.
    /// \throws invalid_matrix when a has another number of rows than A, when a no longer suits
    ///         the configuration (conjugate gradients on a matrix that is not symmetric, a
    ///         non-positive or non-finite diagonal entry), or when the solver was built without
    ///         a hierarchy and `reuse` is not none
    hierarchy_reuse refresh(const matrix& a, hierarchy_reuse reuse = hierarchy_reuse::interpolation)
    {
        if (a.rows() != a_->rows() || a.cols() != a_->cols())
            throw invalid_matrix("poisson_solver refresh: the new matrix is " + std::to_string(a.rows()) + " x " +
                                 std::to_string(a.cols()) + ", expected " + std::to_string(a_->rows()) + " x " +
                                 std::to_string(a_->cols()) + " (the same unknowns; build a new poisson_solver)");
        if (reuse == hierarchy_reuse::none) {
            *this = poisson_solver(a, opt_); // built aside: a failure leaves this solver as it was
            return hierarchy_reuse::none;
        }
        if (!traits_.positive_diagonal)
            throw invalid_matrix("poisson_solver refresh: the solver was built without a hierarchy (diagonal entry " +
                                 traits_.first_bad_pivot + "); build a new poisson_solver");
        // What the kept configuration needs of the new matrix: its pivots and ‖A‖∞ (the backward
        // error), and its symmetry where CG runs; the rows' stencil share chose the hierarchy
        // and is kept (a pass and a sort of the diagonal saved on every refresh).
        matrix_traits t = traits_;
        detail::measure_diagonal_and_norm(a, t);
        if (runs_cg()) t.symmetric = detail::is_symmetric(a, opt_.symmetry_tolerance);
        if (!t.positive_diagonal)
            throw invalid_matrix("poisson_solver refresh: diagonal entry " + t.first_bad_pivot +
                                 ", expected a positive finite smoother pivot");
        if (runs_cg() && !t.symmetric)
            throw invalid_matrix(std::string("poisson_solver refresh: configuration ") + to_string(chosen_) +
                                 " runs conjugate gradients, and the new matrix is not symmetric; build a new "
                                 "poisson_solver");
        stopwatch clock;
        const bool keep_all = reuse == hierarchy_reuse::hierarchy;
        const bool reinterpolate = reuse == hierarchy_reuse::splitting;
        auto renew = [&](auto& h, const auto& m) {
            if (keep_all) h.renew_finest(m);
            else h.refresh(m, reinterpolate);
        };
        hierarchy_reuse done = reuse;
        try {
            if (paper_) {
                renew(*paper_, a);
            } else if (mixed_) {
                auto single = std::make_unique<sparse::csr_matrix<float, Index>>(sparse::precision_cast<float>(a));
                renew(*mixed_, *single);
                single_ = std::move(single);
            } else if (fast_->narrowed() && !keep_all) {
                a_ = &a;
                build();
                done = hierarchy_reuse::none;
            } else {
                renew(*fast_, a);
            }
        } catch (...) { // a hierarchy half renewed may reference what is gone: none is kept
            fast_.reset();
            paper_.reset();
            mixed_.reset();
            single_.reset();
            unusable_ = "the last refresh failed; build a new poisson_solver";
            throw;
        }
        a_ = &a;
        traits_ = std::move(t);
        setup_seconds_ = clock.seconds();
        return done;
    }

    /// The configuration it runs (never `automatic`).
    configuration chosen() const { return chosen_; }
    /// Why: the traits it measured and the rule they met.
    const std::string& reason() const { return reason_; }
    /// What it measured on A.
    const matrix_traits& traits() const { return traits_; }
    /// The options it was built with.
    const poisson_solver_options& options() const { return opt_; }
    /// The hierarchy's setup report (levels, complexities, phase times); empty without one.
    const aml::setup_report& setup() const
    {
        static const aml::setup_report none{};
        if (fast_) return fast_->report();
        if (mixed_) return mixed_->report();
        if (paper_) return paper_->report();
        return none;
    }

    /// Solves A ψ = b from the given ψ (resized to zeros when empty). The report's
    /// `configuration` and `configuration_reason` say what ran and why; `setup_seconds` is the
    /// constructor's hierarchy setup, paid once for every solve.
    /// \throws invalid_parameter when b's size is not A's
    solve_report solve(const std::vector<Scalar>& b, std::vector<Scalar>& psi) const
    {
        if (b.size() != static_cast<std::size_t>(a_->rows()))
            throw invalid_parameter("poisson_solver: b has " + std::to_string(b.size()) + " entries, expected " +
                                    std::to_string(a_->rows()));
        if (psi.size() != b.size()) psi.assign(b.size(), Scalar(0));
        solve_report rep;
        if (!unusable_.empty()) {
            rep.status = solve_status::breakdown;
            rep.message = unusable_;
        } else if (!traits_.positive_diagonal) {
            rep.status = solve_status::breakdown;
            rep.message = "diagonal entry " + traits_.first_bad_pivot +
                          ", expected a positive finite smoother pivot; no hierarchy was built";
            sparse::residual(*a_, b, psi, work_);
            const double bn = static_cast<double>(sparse::norm2(b));
            rep.relative_residual = static_cast<double>(sparse::norm2(work_)) / (bn > 0.0 ? bn : 1.0);
        } else if (paper_) {
            aml_solve_params sp;
            with_options(sp.stopping);
            sp.stopping.criterion = opt_.paper_criterion;
            rep = aml_solve(*paper_, b, psi, sp);
        } else if (mixed_) {
            rep = krylov(b, psi, mixed_precision_preconditioner<mixed_hierarchy>(*mixed_, fast_cycle));
        } else {
            rep = krylov(b, psi, aml_preconditioner<fast_hierarchy>{*fast_, fast_cycle});
        }
        accept_attainable(b, psi, rep);
        rep.setup_seconds = setup_seconds_;
        rep.configuration = to_string(chosen_);
        rep.configuration_reason = reason_;
        return rep;
    }

    /// The normwise backward error ‖b − Aψ‖∞ / (‖A‖∞ ‖ψ‖∞ + ‖b‖∞) of ψ.
    double backward_error(const std::vector<Scalar>& b, const std::vector<Scalar>& psi) const
    {
        sparse::residual(*a_, b, psi, work_);
        double r = 0.0, x = 0.0, f = 0.0;
        for (const auto v : work_) r = std::max(r, std::abs(static_cast<double>(v)));
        for (const auto v : psi) x = std::max(x, std::abs(static_cast<double>(v)));
        for (const auto v : b) f = std::max(f, std::abs(static_cast<double>(v)));
        const double scale = traits_.norm_inf * x + f;
        return scale > 0.0 ? r / scale : r;
    }

private:
    /// The hierarchy of the chosen configuration on *a_, in the options' precision.
    void build()
    {
        if (chosen_ == configuration::paper) {
            paper_ = std::make_unique<paper_hierarchy>(*a_);
            setup_seconds_ = paper_->report().seconds;
            return;
        }
        typename fast_hierarchy::params hp;
        if (chosen_ == configuration::lattice_cg || chosen_ == configuration::lattice_gmres) {
            hp.split.kind = aml::split_kind::ruge_stueben;
            hp.interpolation.kind = aml::interpolation_kind::direct;
        } else {
            hp.split.kind = aml::split_kind::hmis;
            hp.interpolation.kind = aml::interpolation_kind::extended_i;
            hp.interpolation.extended_i.max_elements = 4; // hypre's PMaxElmts default
        }
        // CG's symmetric A lets each sweep pass its residual on along the updated row.
        hp.smoother.symmetric_matrix = chosen_ == configuration::lattice_cg || chosen_ == configuration::fast_cg;
        if (opt_.precision == precision_mode::mixed) {
            stopwatch clock;
            single_ = std::make_unique<sparse::csr_matrix<float, Index>>(sparse::precision_cast<float>(*a_));
            typename mixed_hierarchy::params sp;
            sp.split = hp.split;
            sp.interpolation = hp.interpolation;
            sp.smoother.symmetric_matrix = hp.smoother.symmetric_matrix;
            mixed_ = std::make_unique<mixed_hierarchy>(*single_, sp);
            setup_seconds_ = clock.seconds();
            return;
        }
        fast_ = std::make_unique<fast_hierarchy>(*a_, hp);
        if (opt_.precision == precision_mode::coarse_float) {
            typename mixed_hierarchy::smoother_type::params coarse_smoother;
            coarse_smoother.symmetric_matrix = hp.smoother.symmetric_matrix;
            fast_->template narrow_coarse_levels<float>(coarse_smoother);
        }
        setup_seconds_ = fast_->report().seconds;
    }

    /// The cycle of every configuration but `paper`: V(1,1), backward post-sweep.
    static constexpr aml::cycle_params fast_cycle{aml::cycle_type::V, 1, 1, /*backward_post=*/true};

    /// Whether the chosen configuration runs conjugate gradients.
    bool runs_cg() const { return chosen_ == configuration::lattice_cg || chosen_ == configuration::fast_cg; }

    /// GMRES or CG, as chosen, with the preconditioner m.
    template <class Preconditioner>
    solve_report krylov(const std::vector<Scalar>& b, std::vector<Scalar>& psi, const Preconditioner& m) const
    {
        if (chosen_ == configuration::fast_gmres || chosen_ == configuration::lattice_gmres) {
            gmres_params gp;
            with_options(gp.stopping);
            return gmres(*a_, b, psi, m, gp);
        }
        cg_params cp;
        with_options(cp.stopping);
        cp.symmetry_tolerance = -1.0; // measured in the constructor
        return conjugate_gradient(*a_, b, psi, m, cp);
    }

    /// The solver's own stopping rule (its criterion and windows) with this solver's
    /// tolerance, iteration limit and callback.
    void with_options(stopping_params& stopping) const
    {
        stopping.tolerance = opt_.tolerance;
        stopping.max_iterations = opt_.max_iterations;
        stopping.on_iteration = opt_.on_iteration;
    }

    /// A solve that stalled on its relative residual (`stagnated`, `max_iterations`) with a
    /// backward error within backward_tolerance has converged to the attainable accuracy.
    void accept_attainable(const std::vector<Scalar>& b, const std::vector<Scalar>& psi, solve_report& rep) const
    {
        if (rep.status != solve_status::stagnated && rep.status != solve_status::max_iterations) return;
        if (!(opt_.backward_tolerance > 0.0) || !sparse::all_finite(psi)) return;
        if (!(rep.residual_reduction <= opt_.attainable_reduction)) return;
        const double eta = backward_error(b, psi);
        if (!(eta <= opt_.backward_tolerance)) return;
        rep.message = "converged to the attainable accuracy: |b - A psi|/|b| = " + to_text(rep.relative_residual) +
                      " stayed above the tolerance " + to_text(opt_.tolerance) + ", the residual fell by " +
                      to_text(rep.residual_reduction) + " <= " + to_text(opt_.attainable_reduction) +
                      " of the initial one, and the backward error |b - A psi|/(|A| |psi| + |b|) = " + to_text(eta) +
                      " <= " + to_text(opt_.backward_tolerance) + " (the solver had ended " + to_string(rep.status) +
                      ": " + rep.message + ")";
        rep.status = solve_status::converged;
    }

    void choose()
    {
        const std::string share = "one diagonal value on " + detail::percent(traits_.lattice_share) + " % of rows";
        const std::string facts = std::string(traits_.symmetric ? "symmetric" : "not symmetric") + ", " +
                                  (traits_.positive_diagonal ? "positive diagonal" : "diagonal " + traits_.first_bad_pivot) +
                                  ", " + share;
        if (opt_.method != configuration::automatic) {
            chosen_ = opt_.method;
            reason_ = std::string("asked for (") + facts + ")";
            if ((chosen_ == configuration::lattice_cg || chosen_ == configuration::fast_cg) && !traits_.symmetric)
                throw invalid_matrix("poisson_solver: configuration " + std::string(to_string(chosen_)) +
                                     " runs conjugate gradients, which needs a symmetric matrix; this one is " + facts +
                                     " (use fast-gmres or auto)");
            return;
        }
        const bool lattice = traits_.lattice_share >= opt_.lattice_share;
        const std::string rows = std::string(lattice ? " (>= " : " (< ") + detail::percent(opt_.lattice_share) +
                                 " %): " +
                                 (lattice ? "rows repeat one stencil, as on uniform particles, so Ruge-Stueben + direct"
                                          : "rows differ, as on disordered particles, so HMIS + extended+i");
        if (traits_.symmetric && traits_.positive_diagonal) {
            chosen_ = lattice ? configuration::lattice_cg : configuration::fast_cg;
            reason_ = facts + rows + ", with CG";
        } else {
            chosen_ = lattice ? configuration::lattice_gmres : configuration::fast_gmres;
            reason_ = facts + rows + ", with GMRES (not symmetric positive-diagonal)";
        }
    }

    const matrix* a_; // referenced: refresh() may point it at new values
    poisson_solver_options opt_;
    matrix_traits traits_;
    configuration chosen_ = configuration::automatic;
    std::string reason_;
    std::unique_ptr<fast_hierarchy> fast_;
    std::unique_ptr<paper_hierarchy> paper_;
    std::unique_ptr<sparse::csr_matrix<float, Index>> single_; // A in float, for mixed_
    std::unique_ptr<mixed_hierarchy> mixed_;
    double setup_seconds_ = 0.0;
    std::string unusable_; // why no solve can run (a refresh failed half-way); empty: usable
    mutable std::vector<Scalar> work_;
};

/// One call: builds a `poisson_solver` on the system's matrix and solves for its right-hand
/// side (a mean-zero system's solution comes back with its mean removed). For several
/// right-hand sides on one matrix keep a `poisson_solver` instead.
template <class Scalar, class Index>
solve_report solve(const sph::linear_system<Scalar, Index>& sys, std::vector<Scalar>& psi,
                   poisson_solver_options opt = {})
{
    const poisson_solver<Scalar, Index> s(sys.matrix, std::move(opt));
    solve_report report = s.solve(sys.rhs, psi);
    sys.remove_mean(psi);
    report.warnings = sys.warnings;
    return report;
}

} // namespace sphaml::solver

namespace sphaml {
using solver::poisson_solver;
using solver::poisson_solver_options;
using solver::solve;
} // namespace sphaml
