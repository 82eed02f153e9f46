#pragma once
/// \file
/// The AML hierarchy: setup phase (strength, C/F splitting, interpolation, Galerkin coarse
/// matrices, coarsest factorisation) and the recursive cycles of the solution phase.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "../core/error.hpp"
#include "../core/stopwatch.hpp"
#include "../sparse/csr_matrix.hpp"
#include "../sparse/precision_cast.hpp"
#include "../sparse/spgemm.hpp"
#include "../sparse/spmv.hpp"
#include "../sparse/transpose.hpp"
#include "../sparse/vector_ops.hpp"
#include "coarse/dense_lu.hpp"
#include "split/aggressive_split.hpp"
#include "split/cf_splitting.hpp"
#include "cycle.hpp"
#include "policies.hpp"

namespace sphaml::aml {

/// Size of one level, as the setup reports it.
struct level_info {
    /// Rows of the level's matrix.
    std::int64_t rows = 0;
    /// Stored entries of the level's matrix.
    std::int64_t nonzeros = 0;
    /// Stored entries per row, nonzeros / rows.
    double average_row = 0.0;
    /// Stored entries of the longest row.
    std::int64_t max_row = 0;
};

/// What the setup built.
struct setup_report {
    /// One entry per level, the finest first.
    std::vector<level_info> levels;
    double grid_complexity = 0.0;     ///< Σ rows / rows₀
    double operator_complexity = 0.0; ///< Σ nnz / nnz₀
    /// "dense_lu", or "smoother" when the coarsest level is too large to factor.
    std::string coarse_solver;
    /// Why coarsening stopped: "coarse_size", "max_levels" or "stalled".
    std::string stop_reason;
    /// Wall-clock seconds of the whole setup.
    double seconds = 0.0;
    /// Where the setup time went, summed over the levels.
    struct phase_seconds {
        /// Strength graph, C/F splitting and interpolation P.
        ///@{
        double strength = 0.0, split = 0.0, interpolation = 0.0;
        ///@}
        double galerkin = 0.0; ///< Pᵀ and (R·A)·P
        double smoother = 0.0; ///< smoother set-up (colouring, λ_max, …) and work vectors
        double coarse = 0.0;   ///< factorisation of the coarsest level
        /// The coarse levels cast to a narrower scalar (hierarchy::narrow_coarse_levels).
        double narrowing = 0.0;
    } phases; ///< Setup time by phase.
};

namespace detail {
// Which optional operations a smoother type has: detected, so a smoother needs only sweep().
template <class S, template <class> class Probe, class = void>
struct detects : std::false_type {};
template <class S, template <class> class Probe>
struct detects<S, Probe, std::void_t<Probe<S>>> : std::true_type {};

template <class S>
using vector_of = std::vector<typename S::matrix::scalar_type>;
template <class S>
using backward_probe = decltype(std::declval<const S&>().sweep_backward(
    std::declval<const typename S::matrix&>(), std::declval<const vector_of<S>&>(), std::declval<vector_of<S>&>()));
template <class S>
using from_zero_probe = decltype(std::declval<const S&>().sweep_from_zero(
    std::declval<const typename S::matrix&>(), std::declval<const vector_of<S>&>(), std::declval<vector_of<S>&>()));
template <class S>
using from_zero_residual_probe = decltype(std::declval<const S&>().sweep_from_zero(
    std::declval<const typename S::matrix&>(), std::declval<const vector_of<S>&>(), std::declval<vector_of<S>&>(),
    std::declval<vector_of<S>&>()));

template <class S>
using and_residual_probe = decltype(std::declval<const S&>().sweep_and_residual(
    std::declval<const typename S::matrix&>(), std::declval<const vector_of<S>&>(), std::declval<vector_of<S>&>(),
    std::declval<vector_of<S>&>()));

template <class S>
using backward_residual_probe = decltype(std::declval<const S&>().sweep_backward_and_residual(
    std::declval<const typename S::matrix&>(), std::declval<const vector_of<S>&>(), std::declval<vector_of<S>&>(),
    std::declval<vector_of<S>&>()));

// A policy bundle's aggressive_interpolation, or multipass_interpolation when it has none.
template <class P, class = void>
struct aggressive_interpolation_of {
    using type = multipass_interpolation;
};
template <class P>
struct aggressive_interpolation_of<P, std::void_t<typename P::aggressive_interpolation>> {
    using type = typename P::aggressive_interpolation;
};

/// The coarse levels of a hierarchy held in another scalar (hierarchy::narrow_coarse_levels):
/// x += P · (a cycle of `type` on R · t), R and P converting between the two scalars.
template <class Scalar>
struct coarse_part {
    virtual ~coarse_part() = default;
    virtual void correct(const cycle_params& c, cycle_type type, const std::vector<Scalar>& t,
                         std::vector<Scalar>& x) const = 0;
};

/// y = M x (Accumulate: y += M x) with M, x and y in up to three scalars, each row summed in the
/// widest of them: the restriction and prolongation between levels of different precision.
template <bool Accumulate, class M, class Index, class X, class Y>
void multiply(const sparse::csr_matrix<M, Index>& m, const std::vector<X>& x, std::vector<Y>& y)
{
    using wide = std::common_type_t<M, X, Y>;
    const auto& rp = m.row_ptr();
    const auto& ci = m.col_idx();
    const auto& v = m.values();
    const std::int64_t n = m.rows();
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < n; ++i) {
        wide s = wide(0);
        for (auto k = rp[i]; k < rp[i + 1]; ++k) s += wide(v[k]) * wide(x[ci[k]]);
        if constexpr (Accumulate)
            y[i] = static_cast<Y>(wide(y[i]) + s);
        else
            y[i] = static_cast<Y>(s);
    }
}

template <class S>
using has_sweep_backward = detects<S, backward_probe>;
template <class S>
using has_sweep_backward_and_residual = detects<S, backward_residual_probe>;
template <class S>
using has_sweep_and_residual = detects<S, and_residual_probe>;
template <class S>
using has_sweep_from_zero = detects<S, from_zero_probe>;
template <class S>
using has_sweep_from_zero_residual = detects<S, from_zero_residual_probe>;
} // namespace detail

/// Galerkin coarse operator A_H = R A_h P with R = Pᵀ (Algorithm 3, A_1 = I_0^1 A_0 I_1^0),
/// as one fused triple product: no R·A is stored.
template <class Scalar, class Index>
sparse::csr_matrix<Scalar, Index> galerkin(const sparse::csr_matrix<Scalar, Index>& r,
                                           const sparse::csr_matrix<Scalar, Index>& a,
                                           const sparse::csr_matrix<Scalar, Index>& p)
{
    return sparse::triple_product(r, a, p);
}

/// A generic classical AML hierarchy.
///
/// \tparam Scalar    value type through the whole hierarchy (double, long double, __float128)
/// \tparam Index     column index type
/// \tparam Policies  strength, split, interpolation member types and a smoother template
///
/// The finest matrix is referenced, not copied: it must outlive the hierarchy. A cycle uses
/// work vectors held by the hierarchy, so one hierarchy serves one solve at a time.
template <class Scalar = double, class Index = std::int32_t, class Policies = paper_policies>
class hierarchy {
public:
    /// The CSR matrix type of every level.
    using matrix = sparse::csr_matrix<Scalar, Index>;
    /// Builds the strength graph of a level (Policies::strength).
    using strength_policy = typename Policies::strength;
    /// Splits a level into C and F points (Policies::split).
    using split_policy = typename Policies::split;
    /// Builds the prolongation P of a level (Policies::interpolation).
    using interpolation_policy = typename Policies::interpolation;
    /// Builds P on the levels coarsened aggressively (Policies::aggressive_interpolation,
    /// multipass_interpolation when the bundle has none).
    using aggressive_interpolation_policy = typename detail::aggressive_interpolation_of<Policies>::type;
    /// The smoother of every level, Policies::smoother<Scalar, Index>.
    using smoother_type = typename Policies::template smoother<Scalar, Index>;

    /// Setup parameters: each policy's own, when coarsening stops and how the coarsest level is
    /// solved.
    struct params {
        /// Parameters of the strength policy.
        typename strength_policy::params strength{};
        /// Parameters of the splitting policy.
        typename split_policy::params split{};
        /// Parameters of the interpolation policy.
        typename interpolation_policy::params interpolation{};
        /// Parameters of the smoother, the same on every level.
        typename smoother_type::params smoother{};
        /// Parameters of the aggressive levels' interpolation.
        typename aggressive_interpolation_policy::params aggressive_interpolation{};
        /// The first this many levels are coarsened aggressively (hypre's agg_num_levels): the
        /// split policy's C points are split again on distance-two strong couplings
        /// (aggressive_second_stage) and P is the aggressive interpolation policy's. Fewer,
        /// smaller coarse levels for a cheaper setup, at the price of more iterations; it pays
        /// on wide stencils (93 entries a row in 3D). 0: off, the paper's coarsening.
        int aggressive_levels = 0;
        /// Levels including the finest (the paper's N_L sublevels + 1); 1 means no coarsening.
        int max_levels = 30;
        /// Coarsening stops once a level has at most this many rows.
        std::int64_t coarse_size = 32;
        /// The coarsest level is factored (dense LU) up to this size; beyond it, it is solved by
        /// smoother sweeps to coarse_tolerance (the few-levels end of the paper's Fig. 6).
        std::int64_t dense_limit = 3000;
        /// A coarsest level solved by smoother sweeps stops once ‖b − A x‖ ≤ coarse_tolerance · ‖b‖
        /// (checked every 8 sweeps).
        double coarse_tolerance = 1e-10;
        /// At most this many smoother sweeps on a coarsest level solved by the smoother.
        int coarse_max_sweeps = 1000000;

        /// \throws invalid_parameter when a policy's parameter or one of these is out of range
        void validate() const
        {
            strength.validate();
            split.validate();
            interpolation.validate();
            smoother.validate();
            aggressive_interpolation.validate();
            if (aggressive_levels < 0)
                throw invalid_parameter("aml: aggressive_levels = " + std::to_string(aggressive_levels) +
                                        ", expected >= 0");
            if (max_levels < 1)
                throw invalid_parameter("aml: max_levels = " + std::to_string(max_levels) + ", expected >= 1");
            if (coarse_size < 1)
                throw invalid_parameter("aml: coarse_size = " + std::to_string(coarse_size) + ", expected >= 1");
            if (dense_limit < 1)
                throw invalid_parameter("aml: dense_limit = " + std::to_string(dense_limit) + ", expected >= 1");
            if (!(coarse_tolerance > 0.0 && coarse_tolerance < 1.0))
                throw invalid_parameter("aml: coarse_tolerance = " + to_text(coarse_tolerance) +
                                        ", expected 0 < coarse_tolerance < 1");
            if (coarse_max_sweeps < 1)
                throw invalid_parameter("aml: coarse_max_sweeps = " + std::to_string(coarse_max_sweeps) +
                                        ", expected >= 1");
        }
    };

    /// Setup phase.
    /// \throws invalid_matrix when A is not square with a stored non-zero diagonal, or the
    ///         coarsest level is singular
    /// \throws invalid_parameter when a parameter is out of range
    explicit hierarchy(const matrix& a, params prm = {}) : prm_(prm)
    {
        prm_.validate();
        if (a.rows() != a.cols() || !a.has_diagonal_index())
            throw invalid_matrix("aml: expected a square matrix with a stored diagonal, got " + std::to_string(a.rows()) +
                                 " x " + std::to_string(a.cols()));
        for (Index i = 0; i < a.rows(); ++i)
            if (!(a.diagonal_value(i) != Scalar(0)))
                throw invalid_matrix("aml: diagonal a_ii of row " + std::to_string(i) + " is zero, expected non-zero");
        stopwatch clock;
        levels_.emplace_back();
        levels_.back().a = &a;
        report_.stop_reason = "coarse_size";
        while (true) {
            level& fine = levels_.back();
            const matrix& af = *fine.a;
            if (af.rows() <= prm_.coarse_size) break;
            if (static_cast<int>(levels_.size()) >= prm_.max_levels) {
                report_.stop_reason = "max_levels";
                break;
            }
            auto& ph = report_.phases;
            stopwatch phase;
            {
                // S, Sᵀ and the splitting end with this block, before Pᵀ and the Galerkin
                // product, so that these reuse their memory instead of fresh pages (on the
                // finest level at 4097² particles S and Sᵀ are gigabytes, and the first touch
                // of each fresh page is a page fault).
                const auto graph = strength_policy::build(af, prm_.strength);
                ph.strength += phase.lap();
                cf_splitting cf = split_policy::split(af, graph, prm_.split);
                const bool aggressive = static_cast<int>(levels_.size()) <= prm_.aggressive_levels;
                if (aggressive) cf = aggressive_second_stage(graph, cf);
                ph.split += phase.lap();
                const auto nc = count_coarse(cf);
                if (nc == 0 || nc >= static_cast<std::int64_t>(af.rows())) {
                    report_.stop_reason = "stalled";
                    break;
                }
                fine.aggressive = aggressive;
                fine.p = build_interpolation(fine, af, graph, cf);
                ph.interpolation += phase.lap();
                fine.cf = std::move(cf); // refresh() keeps it
            }
            fine.r = sparse::transpose(fine.p);
            level coarse;
            coarse.owned = std::make_unique<matrix>(galerkin(fine.r, af, fine.p));
            ph.galerkin += phase.lap();
            if (!coarse.owned->has_diagonal_index())
                throw invalid_matrix("aml: coarse level " + std::to_string(levels_.size()) +
                                     " has a row without diagonal entry");
            coarse.a = coarse.owned.get();
            levels_.push_back(std::move(coarse));
        }
        finish_setup(clock);
    }

    hierarchy(const hierarchy&) = delete;
    hierarchy& operator=(const hierarchy&) = delete;
    /// Move-only: the coarse matrices are owned by the hierarchy and held by pointer, so a move
    /// keeps them in place.
    hierarchy(hierarchy&&) = default;
    /// Move assignment (see the move constructor).
    hierarchy& operator=(hierarchy&&) = default;

    /// Mixed precision with the finest level kept (issue variant (a)): every level below the
    /// finest is recast to Inner (float) — its matrix, smoother, work vectors, the coarsest
    /// factorisation, and the P and R to and from the finest level — while the finest level
    /// keeps the caller's A in Scalar, its smoother and its fused residual. A cycle then reads
    /// 12 bytes per stored entry on the finest level and 8 on the coarse ones (with 32-bit
    /// indices), and gives the same splitting as the full-precision setup it was cast from.
    /// Afterwards levels(), level_matrix(), prolongation() and restriction() see only the
    /// finest level; report() still describes every level, and its phases.narrowing is the
    /// time of the cast. A hierarchy of one level, or one already narrowed, is left unchanged.
    /// \param smoother the coarse levels' smoother parameters (Inner's params type)
    template <class Inner>
    void narrow_coarse_levels(typename Policies::template smoother<Inner, Index>::params smoother = {});

    /// Whether narrow_coarse_levels() moved the coarse levels to another scalar.
    bool narrowed() const { return coarse_part_ != nullptr; }

    /// The coarse-grid correction of a finer level outside this hierarchy: x ← what a cycle of
    /// `type` on that finer level computes here from x = 0 for A₀ x = b (V: a V-cycle; W: two
    /// W-cycles; F: an F- then a V-cycle; K: two flexible-CG steps, each preconditioned by a
    /// K-cycle). This is how a narrowed hierarchy's finest level reaches its coarse levels.
    void coarse_correction(const cycle_params& c, cycle_type type, const std::vector<Scalar>& b,
                           std::vector<Scalar>& x) const
    {
        c.validate();
        check_backward_post(c);
        if (b.size() != finest_rows())
            throw invalid_parameter("aml coarse_correction: b has " + std::to_string(b.size()) +
                                    " entries, expected " + std::to_string(finest_rows()));
        x.assign(b.size(), Scalar(0));
        descend(0, c, type, b, x);
    }

    /// A new finest matrix on the same unknowns — the same particles with another operator,
    /// conductivity or coefficient, or moved so that their neighbours changed — without a new
    /// coarsening: every level keeps its C/F splitting and, by default, its P; the Galerkin
    /// products, the smoothers and the coarsest factorisation are rebuilt. The sparsity pattern
    /// may differ from the old one (rows are particles, whose identity and count stay).
    /// `refresh_interpolation` recomputes each P from the new values instead (the strength
    /// graph anew on the kept splitting): measured at Np 1024 (sphaml-bench-reuse) it costs
    /// 0.8–0.9 of a fresh setup against 0.3 for keeping P, and after a 50 % change it needs
    /// more AML-CG iterations (18 against 10 uniform, 61 against 12 disordered), the new
    /// strengths no longer matching the old splitting; keeping P costs none. `a` replaces the
    /// referenced finest matrix and must outlive the hierarchy. Refreshing with the values it
    /// was built on reproduces that setup bit for bit.
    /// \throws invalid_matrix when a's size differs from the finest level's, or a has a zero
    ///         diagonal entry
    void refresh(const matrix& a, bool refresh_interpolation = false)
    {
        if (coarse_part_)
            throw invalid_parameter("aml refresh: the coarse levels were narrowed to another scalar "
                                    "(narrow_coarse_levels); build the hierarchy anew and narrow it again");
        require_same_unknowns(a, "aml refresh");
        stopwatch clock;
        report_.phases = {};
        report_.levels.clear();
        levels_[0].a = &a;
        auto& ph = report_.phases;
        for (std::size_t k = 0; k + 1 < levels_.size(); ++k) {
            level& fine = levels_[k];
            stopwatch phase;
            if (refresh_interpolation) {
                const auto graph = strength_policy::build(*fine.a, prm_.strength);
                ph.strength += phase.lap();
                fine.p = build_interpolation(fine, *fine.a, graph, fine.cf);
                ph.interpolation += phase.lap();
                fine.r = sparse::transpose(fine.p);
            }
            level& coarse = levels_[k + 1];
            coarse.owned = std::make_unique<matrix>(galerkin(fine.r, *fine.a, fine.p));
            if (!coarse.owned->has_diagonal_index())
                throw invalid_matrix("aml refresh: coarse level " + std::to_string(k + 1) +
                                     " has a row without diagonal entry");
            coarse.a = coarse.owned.get();
            ph.galerkin += phase.lap();
        }
        finish_setup(clock);
    }

    /// A new finest matrix on the same unknowns with every coarse level kept as it is: only the
    /// finest level's smoother is set up anew on `a` (and the coarsest factorisation when the
    /// hierarchy has one level). The cycle then corrects with the old coarse operators, so it
    /// preconditions a matrix close to the one it was built on for a fraction of a refresh.
    /// `a` replaces the referenced finest matrix and must outlive the hierarchy; report()'s
    /// seconds and phases become this renewal's.
    /// \throws invalid_matrix when a's size differs from the finest level's, or a has a zero
    ///         diagonal entry
    void renew_finest(const matrix& a)
    {
        require_same_unknowns(a, "aml renew_finest");
        if (levels_.size() == 1 && !coarse_part_) {
            stopwatch clock;
            report_.phases = {};
            report_.levels.clear();
            levels_[0].a = &a;
            finish_setup(clock);
            return;
        }
        stopwatch clock;
        smoother_type smoother(a, prm_.smoother); // first: a refused matrix leaves the hierarchy as it was
        levels_[0].a = &a;
        levels_[0].smoother = std::move(smoother);
        levels_[0].t.assign(static_cast<std::size_t>(a.rows()), Scalar(0));
        const double narrowing = report_.phases.narrowing;
        report_.phases = {};
        report_.phases.smoother = clock.seconds();
        report_.phases.narrowing = narrowing;
        describe_levels();
        report_.seconds = clock.seconds();
    }

    /// What the setup built: levels, complexities, coarse solver, timings.
    const setup_report& report() const { return report_; }
    /// The parameters the hierarchy was built with.
    const params& parameters() const { return prm_; }
    /// Number of levels, the finest included.
    std::size_t levels() const { return levels_.size(); }
    /// The matrix of level l; level 0 is the caller's finest matrix.
    const matrix& level_matrix(std::size_t l) const { return *levels_[l].a; }
    /// Prolongation from level l+1 to level l.
    const matrix& prolongation(std::size_t l) const { return levels_[l].p; }
    /// Restriction R = Pᵀ from level l to level l+1.
    const matrix& restriction(std::size_t l) const { return levels_[l].r; }

    /// Whether the smoother has a backward sweep, which cycle_params::backward_post needs.
    static constexpr bool has_backward_sweep = detail::has_sweep_backward<smoother_type>::value;

    /// One cycle on the finest level: x is improved in place for A x = b.
    void cycle(const cycle_params& c, const std::vector<Scalar>& b, std::vector<Scalar>& x) const
    {
        check_cycle_call(c, b, x);
        run(0, c, c.type, b, x, false);
    }

    /// cycle(), and then r = b − A x. A smoother with sweep_and_residual (or, with backward
    /// post-smoothing, sweep_backward_and_residual) gets r from its last post-sweep's update
    /// for half a pass over A instead of a full one.
    void cycle(const cycle_params& c, const std::vector<Scalar>& b, std::vector<Scalar>& x,
               std::vector<Scalar>& r) const
    {
        check_cycle_call(c, b, x);
        r.resize(b.size());
        run(0, c, c.type, b, x, false, &r);
    }

    /// z ← one cycle applied to r from a zero guess: the AML preconditioner M⁻¹ r.
    void precondition(const cycle_params& c, const std::vector<Scalar>& r, std::vector<Scalar>& z) const
    {
        check_precondition_call(c, r);
        z.assign(r.size(), Scalar(0));
        run(0, c, c.type, r, z, true);
    }

    /// z ← one cycle of any type applied to r from a zero guess, the K-cycle included: for a
    /// flexible Krylov method (solver::gmres), which allows the preconditioner to change
    /// between applications. CG needs a fixed linear operator: it calls precondition().
    void precondition_flexible(const cycle_params& c, const std::vector<Scalar>& r, std::vector<Scalar>& z) const
    {
        check_precondition_call(c, r, true);
        z.assign(r.size(), Scalar(0));
        run(0, c, c.type, r, z, true);
    }

    /// precondition(), and then residual = r − A z (see cycle(c, b, x, r)).
    void precondition(const cycle_params& c, const std::vector<Scalar>& r, std::vector<Scalar>& z,
                      std::vector<Scalar>& residual) const
    {
        check_precondition_call(c, r);
        z.assign(r.size(), Scalar(0));
        residual.resize(r.size());
        run(0, c, c.type, r, z, true, &residual);
    }

    /// Whether a cycle with `c` gets b − A x on the finest level from its last post-sweep's own
    /// update (cycle(c, b, x, r)) for less than a pass over A, rather than from a residual.
    bool fused_residual(const cycle_params& c) const
    {
        if ((levels_.size() < 2 && !coarse_part_) || c.nu2 < 1) return false;
        if (c.backward_post) return detail::has_sweep_backward_and_residual<smoother_type>::value;
        return detail::has_sweep_and_residual<smoother_type>::value;
    }

    /// Exact (or, for a large coarsest level, iterated) solve on the coarsest level.
    void coarse_solve(const std::vector<Scalar>& b, std::vector<Scalar>& x) const
    {
        if (coarse_part_)
            throw invalid_parameter("aml coarse_solve: the coarse levels were narrowed to another scalar; "
                                    "the coarsest level is solved inside them");
        const level& l = levels_.back();
        if (report_.coarse_solver == "dense_lu") {
            coarse_lu_.solve(b, x);
            return;
        }
        const double b_norm = static_cast<double>(sparse::norm2(b));
        for (int s = 0; s < prm_.coarse_max_sweeps; ++s) {
            l.smoother.sweep(*l.a, b, x);
            if (s % 8 == 7) {
                sparse::residual(*l.a, b, x, l.t);
                const double r_norm = static_cast<double>(sparse::norm2(l.t));
                // A non-finite residual never meets the tolerance: stop sweeping and let the
                // caller's own check see it, instead of running all coarse_max_sweeps.
                if (r_norm <= prm_.coarse_tolerance * b_norm || !std::isfinite(r_norm)) return;
            }
        }
    }

private:
    struct level;

    /// P of a level by the policy its coarsening calls for.
    template <class Graph>
    matrix build_interpolation(const level& fine, const matrix& a, const Graph& graph, const cf_splitting& cf) const
    {
        if (fine.aggressive)
            return aggressive_interpolation_policy::build(a, graph, cf, prm_.aggressive_interpolation);
        return interpolation_policy::build(a, graph, cf, prm_.interpolation);
    }

    /// The part of a setup that follows the coarsening, shared with refresh(): smoothers and
    /// work vectors on every level, the coarsest factorisation, the level report.
    void finish_setup(const stopwatch& clock)
    {
        stopwatch phase;
        for (std::size_t k = 0; k < levels_.size(); ++k) {
            level& l = levels_[k];
            const auto n = static_cast<std::size_t>(l.a->rows());
            l.smoother = smoother_type(*l.a, prm_.smoother);
            if (k > 0) { // the finest level's b and x are the caller's
                l.b.assign(n, Scalar(0));
                l.x.assign(n, Scalar(0));
            }
            l.t.assign(n, Scalar(0));
        }
        report_.phases.smoother = phase.lap();
        const matrix& ac = *levels_.back().a;
        if (ac.rows() <= prm_.dense_limit) {
            coarse_lu_ = dense_lu<Scalar, Index>(ac);
            report_.coarse_solver = "dense_lu";
        } else {
            report_.coarse_solver = "smoother";
        }
        report_.phases.coarse = phase.lap();
        describe_levels();
        report_.seconds = clock.seconds();
    }

    /// The report's levels and complexities from the levels as they are.
    void describe_levels()
    {
        if (coarse_part_) { // the coarse levels are described where they were cast; renew the finest
            auto& finest = report_.levels.front();
            finest = describe(*levels_[0].a);
            std::int64_t rows = 0, nnz = 0;
            for (const auto& info : report_.levels) {
                rows += info.rows;
                nnz += info.nonzeros;
            }
            report_.grid_complexity = static_cast<double>(rows) / static_cast<double>(std::max<std::int64_t>(1, finest.rows));
            report_.operator_complexity =
                static_cast<double>(nnz) / static_cast<double>(std::max<std::int64_t>(1, finest.nonzeros));
            return;
        }
        report_.levels.clear();
        std::int64_t rows = 0, nnz = 0;
        for (const auto& l : levels_) {
            const level_info info = describe(*l.a);
            rows += info.rows;
            nnz += info.nonzeros;
            report_.levels.push_back(info);
        }
        const matrix& a = *levels_[0].a;
        report_.grid_complexity = static_cast<double>(rows) / static_cast<double>(std::max<std::int64_t>(1, a.rows()));
        report_.operator_complexity =
            static_cast<double>(nnz) / static_cast<double>(std::max<std::int64_t>(1, a.nonzeros()));
    }

    /// One level's rows, entries and row lengths.
    static level_info describe(const matrix& a)
    {
        level_info info;
        info.rows = a.rows();
        info.nonzeros = a.nonzeros();
        info.average_row = info.rows ? static_cast<double>(info.nonzeros) / static_cast<double>(info.rows) : 0.0;
        for (Index i = 0; i < a.rows(); ++i)
            info.max_row = std::max<std::int64_t>(info.max_row, a.row_ptr()[i + 1] - a.row_ptr()[i]);
        return info;
    }

    std::size_t finest_rows() const { return static_cast<std::size_t>(levels_[0].a->rows()); }

    /// A replacement finest matrix: as many unknowns, square with a non-zero stored diagonal.
    void require_same_unknowns(const matrix& a, const char* call) const
    {
        if (a.rows() != a.cols() || a.rows() != levels_[0].a->rows() || !a.has_diagonal_index())
            throw invalid_matrix(std::string(call) + ": the new matrix is " + std::to_string(a.rows()) + " x " +
                                 std::to_string(a.cols()) + (a.has_diagonal_index() ? "" : " without its diagonal index") +
                                 ", expected " + std::to_string(levels_[0].a->rows()) + " x " +
                                 std::to_string(levels_[0].a->rows()) + " with its diagonal index (the same unknowns)");
        for (Index i = 0; i < a.rows(); ++i)
            if (!(a.diagonal_value(i) != Scalar(0)))
                throw invalid_matrix(std::string(call) + ": diagonal a_ii of row " + std::to_string(i) +
                                     " is zero, expected non-zero");
    }

    void check_cycle_call(const cycle_params& c, const std::vector<Scalar>& b, const std::vector<Scalar>& x) const
    {
        c.validate();
        check_backward_post(c);
        if (b.size() != finest_rows() || x.size() != b.size())
            throw invalid_parameter("aml cycle: b has " + std::to_string(b.size()) + " and x " +
                                    std::to_string(x.size()) + " entries, expected " +
                                    std::to_string(finest_rows()));
    }

    void check_precondition_call(const cycle_params& c, const std::vector<Scalar>& r, bool flexible = false) const
    {
        c.validate();
        check_backward_post(c);
        if (c.type == cycle_type::K && !flexible)
            throw invalid_parameter("aml precondition: cycle K is not a fixed linear operator, so it cannot "
                                    "precondition CG; use flexible GMRES (precondition_flexible), the stand-alone "
                                    "AML iteration, or V, W or F");
        if (r.size() != finest_rows())
            throw invalid_parameter("aml precondition: r has " + std::to_string(r.size()) + " entries, expected " +
                                    std::to_string(finest_rows()));
    }

    static void check_backward_post(const cycle_params& c)
    {
        if (c.backward_post && !has_backward_sweep)
            throw invalid_parameter(std::string("aml cycle: backward_post = true, but smoother '") +
                                    smoother_type::name() + "' has no backward sweep");
    }

    struct level {
        const matrix* a = nullptr;
        std::unique_ptr<matrix> owned;
        matrix p, r; // to and from the next coarser level
        cf_splitting cf; // the C/F splitting that made p (kept for refresh())
        bool aggressive = false; // coarsened aggressively: p is the aggressive interpolation's
        smoother_type smoother;
        mutable std::vector<Scalar> b, x, t; // right-hand side, iterate (empty on the finest level) and residual
        /// The K-cycle's work vectors on a level (see krylov_correction()).
        struct krylov_space {
            /// v1 = A c₁, v2 = A c₂, c2 = c₂ = B r₂ and r2 = r₂ = b − α₁ A c₁, with c₁ = B b the
            /// first K-cycle's result.
            ///@{
            std::vector<Scalar> v1, v2, c2, r2;
            ///@}
        };
        mutable krylov_space krylov; // the K-cycle's, allocated on first use
    };

    /// One cycle on level l; `zero_guess` says x is zero on entry, which lets a smoother with
    /// sweep_from_zero skip the half of A that multiplies zeros in the first pre-sweep.
    /// With `residual_out`, also leaves b − A x there.
    void run(std::size_t l, const cycle_params& c, cycle_type type, const std::vector<Scalar>& b,
             std::vector<Scalar>& x, bool zero_guess, std::vector<Scalar>* residual_out = nullptr) const
    {
        const bool narrowed_here = l == 0 && coarse_part_; // the coarse levels are in another scalar
        if (!narrowed_here && l + 1 == levels_.size()) {
            coarse_solve(b, x);
            if (residual_out) sparse::residual(*levels_[l].a, b, x, *residual_out);
            return;
        }
        const level& lv = levels_[l];
        // The pre-sweeps; the last one also leaves the residual in lv.t when the smoother can
        // get it from the sweep's own update for less than a pass over A.
        bool have_residual = false;
        for (int s = 0; s < c.nu1; ++s) {
            const bool first_from_zero = s == 0 && zero_guess, last = s + 1 == c.nu1;
            if constexpr (detail::has_sweep_from_zero_residual<smoother_type>::value)
                if (first_from_zero && last) { // sweep and residual in one pass over A
                    lv.smoother.sweep_from_zero(*lv.a, b, x, lv.t);
                    have_residual = true;
                    continue;
                }
            if constexpr (detail::has_sweep_from_zero<smoother_type>::value)
                if (first_from_zero) {
                    lv.smoother.sweep_from_zero(*lv.a, b, x);
                    continue;
                }
            if constexpr (detail::has_sweep_and_residual<smoother_type>::value)
                if (last) {
                    lv.smoother.sweep_and_residual(*lv.a, b, x, lv.t);
                    have_residual = true;
                    continue;
                }
            lv.smoother.sweep(*lv.a, b, x);
        }
        if (!have_residual) sparse::residual(*lv.a, b, x, lv.t);
        if (narrowed_here) {
            coarse_part_->correct(c, type, lv.t, x);
        } else {
            const level& next = levels_[l + 1];
            sparse::spmv(lv.r, lv.t, next.b); // restriction of the residual
            descend(l + 1, c, type, next.b, next.x);
            detail::multiply<true>(lv.p, next.x, x); // x ← x + P e, the coarse correction
        }
        bool residual_done = false;
        for (int s = 0; s < c.nu2; ++s) {
            if constexpr (has_backward_sweep)
                if (c.backward_post) {
                    if constexpr (detail::has_sweep_backward_and_residual<smoother_type>::value)
                        if (residual_out && s + 1 == c.nu2) {
                            lv.smoother.sweep_backward_and_residual(*lv.a, b, x, *residual_out);
                            residual_done = true;
                            continue;
                        }
                    lv.smoother.sweep_backward(*lv.a, b, x);
                    continue;
                }
            if constexpr (detail::has_sweep_and_residual<smoother_type>::value)
                if (residual_out && s + 1 == c.nu2) {
                    lv.smoother.sweep_and_residual(*lv.a, b, x, *residual_out);
                    residual_done = true;
                    continue;
                }
            lv.smoother.sweep(*lv.a, b, x);
        }
        if (residual_out && !residual_done) sparse::residual(*lv.a, b, x, *residual_out);
    }

    /// The correction a cycle of `type` on level l − 1 takes from level l: x (zeroed here) ← the
    /// coarse cycles on A_l x = b that the type calls for.
    void descend(std::size_t l, const cycle_params& c, cycle_type type, const std::vector<Scalar>& b,
                 std::vector<Scalar>& x) const
    {
        std::fill(x.begin(), x.end(), Scalar(0));
        switch (type) {
        case cycle_type::V: run(l, c, cycle_type::V, b, x, true); break;
        case cycle_type::W:
            run(l, c, cycle_type::W, b, x, true);
            run(l, c, cycle_type::W, b, x, false);
            break;
        case cycle_type::F: // an F-cycle on the coarse level, then a V-cycle
            run(l, c, cycle_type::F, b, x, true);
            run(l, c, cycle_type::V, b, x, false);
            break;
        case cycle_type::K: krylov_correction(l, c, b, x); break;
        }
    }

    /// The K-cycle's coarse correction on level l (Notay & Vassilevski 2008, Algorithm 2.1
    /// with two inner iterations): x ← two flexible-CG steps on A_l e = b, each
    /// preconditioned by a K-cycle on level l; the coarsest level is solved directly.
    void krylov_correction(std::size_t l, const cycle_params& c, const std::vector<Scalar>& b,
                           std::vector<Scalar>& x) const
    {
        const level& lv = levels_[l];
        if (l + 1 == levels_.size()) {
            coarse_solve(b, x);
            return;
        }
        const std::size_t n = b.size();
        auto& k = lv.krylov;
        if (k.v1.size() != n) { // work space on first use: V, W and F cycles never need it
            k.v1.assign(n, Scalar(0));
            k.v2.assign(n, Scalar(0));
            k.c2.assign(n, Scalar(0));
            k.r2.assign(n, Scalar(0));
        }
        const matrix& a = *lv.a;
        run(l, c, cycle_type::K, b, x, true); // c₁ = B r in x
        sparse::spmv(a, x, k.v1);
        const Scalar rho1 = sparse::dot(x, k.v1), alpha1 = sparse::dot(x, b);
        // A cycle that is not positive on this residual (rounding at a tiny residual): keep c₁.
        if (!(rho1 > Scalar(0))) return;
        const Scalar a1 = alpha1 / rho1;
        for (std::size_t i = 0; i < n; ++i) k.r2[i] = b[i] - a1 * k.v1[i];
        const double r0 = static_cast<double>(sparse::norm2(b)), r1 = static_cast<double>(sparse::norm2(k.r2));
        if (r1 <= c.k_cycle_threshold * r0) {
            for (auto& xi : x) xi *= a1;
            return;
        }
        std::fill(k.c2.begin(), k.c2.end(), Scalar(0));
        run(l, c, cycle_type::K, k.r2, k.c2, true); // c₂ = B r₂
        sparse::spmv(a, k.c2, k.v2);
        const Scalar gamma = sparse::dot(k.c2, k.v1), beta = sparse::dot(k.c2, k.v2), alpha2 = sparse::dot(k.c2, k.r2);
        const Scalar rho2 = beta - gamma * gamma / rho1;
        if (!(rho2 > Scalar(0))) {
            for (auto& xi : x) xi *= a1;
            return;
        }
        const Scalar w1 = a1 - gamma * alpha2 / (rho1 * rho2), w2 = alpha2 / rho2;
        for (std::size_t i = 0; i < n; ++i) x[i] = w1 * x[i] + w2 * k.c2[i];
    }

    template <class, class, class>
    friend class hierarchy; // a narrowed hierarchy takes its coarse levels from one in another scalar
    template <class Inner>
    struct narrowed_part;

    /// The levels from `first` on of `source`, moved over and cast to Scalar, with `prm` (whose
    /// smoother parameters are Scalar's): the coarse part of narrow_coarse_levels().
    template <class Wide>
    hierarchy(hierarchy<Wide, Index, Policies>& source, std::size_t first, params prm) : prm_(std::move(prm))
    {
        for (std::size_t k = first; k < source.levels_.size(); ++k) {
            auto& from = source.levels_[k];
            level to;
            // Each wide matrix hands its pattern over and goes before the next level is cast.
            to.owned = std::make_unique<matrix>(sparse::precision_cast<Scalar>(std::move(*from.owned)));
            to.a = to.owned.get();
            from.owned.reset();
            from.a = nullptr;
            if (k + 1 < source.levels_.size()) {
                to.p = sparse::precision_cast<Scalar>(std::move(from.p));
                to.r = sparse::precision_cast<Scalar>(std::move(from.r));
            }
            to.cf = std::move(from.cf);
            to.aggressive = from.aggressive;
            levels_.push_back(std::move(to));
        }
        report_.stop_reason = source.report_.stop_reason;
        finish_setup(stopwatch{});
    }

    params prm_;
    std::vector<level> levels_;
    dense_lu<Scalar, Index> coarse_lu_;
    setup_report report_;
    std::unique_ptr<const detail::coarse_part<Scalar>> coarse_part_; // levels 1… in another scalar
};

/// The coarse levels of a narrowed hierarchy: P and R to and from the finest level, and the
/// levels below it as a hierarchy in Inner.
template <class Scalar, class Index, class Policies>
template <class Inner>
struct hierarchy<Scalar, Index, Policies>::narrowed_part final : detail::coarse_part<Scalar> {
    using inner_hierarchy = hierarchy<Inner, Index, Policies>;
    sparse::csr_matrix<Inner, Index> p, r; // between the finest level and the first coarse one
    inner_hierarchy coarse;
    mutable std::vector<Inner> b, x; // the first coarse level's right-hand side and correction

    narrowed_part(hierarchy& wide, typename inner_hierarchy::params prm)
        : p(sparse::precision_cast<Inner>(std::move(wide.levels_[0].p))),
          r(sparse::precision_cast<Inner>(std::move(wide.levels_[0].r))), coarse(wide, 1, std::move(prm)),
          b(static_cast<std::size_t>(p.cols())), x(b.size())
    {
    }

    void correct(const cycle_params& c, cycle_type type, const std::vector<Scalar>& t,
                 std::vector<Scalar>& x_fine) const override
    {
        detail::multiply<false>(r, t, b); // R t, summed in Scalar and rounded to Inner
        coarse.coarse_correction(c, type, b, x);
        detail::multiply<true>(p, x, x_fine); // x ← x + P e, summed in Scalar
    }
};

template <class Scalar, class Index, class Policies>
template <class Inner>
void hierarchy<Scalar, Index, Policies>::narrow_coarse_levels(
    typename Policies::template smoother<Inner, Index>::params smoother)
{
    if (coarse_part_ || levels_.size() < 2) return;
    stopwatch clock;
    typename hierarchy<Inner, Index, Policies>::params inner;
    inner.strength = prm_.strength;
    inner.split = prm_.split;
    inner.interpolation = prm_.interpolation;
    inner.smoother = smoother;
    inner.aggressive_interpolation = prm_.aggressive_interpolation;
    inner.aggressive_levels = 0; // the coarse levels are built: only their solve parameters matter
    inner.max_levels = prm_.max_levels;
    inner.coarse_size = prm_.coarse_size;
    inner.dense_limit = prm_.dense_limit;
    inner.coarse_tolerance = prm_.coarse_tolerance;
    inner.coarse_max_sweeps = prm_.coarse_max_sweeps;
    coarse_part_ = std::make_unique<const narrowed_part<Inner>>(*this, std::move(inner));
    levels_.resize(1);
    report_.phases.narrowing = clock.seconds();
    report_.seconds += report_.phases.narrowing;
}

} // namespace sphaml::aml
