// Failure detection in every solver: for each solver and each way a solve can end, a
// constructed input that provokes it. Each test checks the status, the message, that the
// history so far is returned (one entry per iteration) and that the returned iterate is finite.

#include <catch2/catch.hpp>

#include <omp.h>

#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "test_support.hpp"

using namespace sphaml;
using Catch::Matchers::Contains;
using solver::solve_status;
using matrix = sparse::csr_matrix<double, std::int32_t>;

namespace {

const double nan_value = std::numeric_limits<double>::quiet_NaN();

matrix dense(int n, const std::vector<double>& values, bool require_diagonal = true)
{
    return sparse::from_dense<double, std::int32_t>(n, n, values, require_diagonal);
}

/// tridiag(off, diagonal, off) of order n: 1D Poisson for (2, -1), indefinite for 0 < diagonal < 2.
matrix tridiagonal(int n, double diagonal, double off = -1.0)
{
    std::vector<double> d(static_cast<std::size_t>(n) * n, 0.0);
    for (int i = 0; i < n; ++i) {
        d[i * n + i] = diagonal;
        if (i > 0) d[i * n + i - 1] = off;
        if (i + 1 < n) d[i * n + i + 1] = off;
    }
    return dense(n, d);
}

/// The C1 system on 17x17 disordered particles (225 unknowns): small and realistic.
const sph::linear_system<double, std::int32_t>& sph_system()
{
    static const auto sys = test_support::brookshaw_system(16, 0.499999, scene::c1_polynomial<double>{});
    return sys;
}

/// What every ended solve must give back: its history so far and a finite iterate.
void require_history_and_finite(const solver::solve_report& rep, const std::vector<double>& x)
{
    INFO("status " << solver::to_string(rep.status) << ": " << rep.message);
    REQUIRE(rep.history.size() == static_cast<std::size_t>(rep.iterations));
    REQUIRE(sparse::all_finite(x));
    if (rep.status != solve_status::converged) REQUIRE_FALSE(rep.message.empty());
}

/// The identity preconditioner until `after` applications, then NaN / ∞ in every 7th entry:
/// a value going bad in the middle of a solve.
struct poisoned_preconditioner {
    int after;
    double value;
    mutable int calls = 0;
    void apply(const std::vector<double>& r, std::vector<double>& z) const
    {
        z = r;
        if (++calls > after)
            for (std::size_t i = 0; i < z.size(); i += 7) z[i] = value;
    }
};

/// A deliberately non-symmetric and, for omega outside (0, 2), non-convergent smoother: a
/// forward over-relaxed Gauss-Seidel sweep. As an AML smoother it makes the cycle neither
/// symmetric nor positive definite.
template <class Scalar, class Index>
class forward_sor {
public:
    struct params {
        double omega = 3.0;
        void validate() const {}
    };
    using matrix = sparse::csr_matrix<Scalar, Index>;
    forward_sor() = default;
    forward_sor(const matrix&, params prm = {}) : prm_(prm) {}
    Scalar sweep(const matrix& a, const std::vector<Scalar>& b, std::vector<Scalar>& x) const
    {
        Scalar change = 0;
        for (Index i = 0; i < a.rows(); ++i) {
            Scalar s = b[i];
            for (auto k = a.row_ptr()[i]; k < a.row_ptr()[i + 1]; ++k) s -= a.values()[k] * x[a.col_idx()[k]];
            const Scalar d = static_cast<Scalar>(prm_.omega) * s / a.diagonal_value(i);
            x[i] += d;
            change += d * d;
        }
        return change;
    }
    static const char* name() { return "forward-sor"; }

private:
    params prm_{};
};

template <class Hierarchy>
solver::aml_preconditioner<Hierarchy> cycle_of(const Hierarchy& h, int nu1 = 2, int nu2 = 2)
{
    return {h, {aml::cycle_type::V, nu1, nu2}};
}

} // namespace

// ---------------------------------------------------------------------------------------------
// Single level (the existing single-level tests cover converged, max_iterations, diverged with
// Gauss-Seidel, stagnated and a NaN right-hand side).

TEST_CASE("single level: damped Jacobi with omega = 2 diverges on the SPH matrix", "[status][single_level]")
{
    const auto& sys = sph_system();
    std::vector<double> x(sys.rhs.size(), 0.0);
    const auto rep = solver::single_level_solve<smoother::damped_jacobi>(sys.matrix, sys.rhs, x, {}, {2.0});
    CHECK(rep.status == solve_status::diverged);
    require_history_and_finite(rep, x);
    CHECK(rep.iterations < 100);
    CHECK(rep.history.back() > 1e8 * rep.history.front());
    CHECK_THAT(rep.message, Contains("exceeds 100000000 x its first value"));
    // The matrix is fine: omega = 1 converges.
    std::vector<double> y(sys.rhs.size(), 0.0);
    CHECK(solver::single_level_solve<smoother::damped_jacobi>(sys.matrix, sys.rhs, y, {}, {1.0}).converged());
}

TEST_CASE("single level: a zero, negative or non-finite pivot is a breakdown before the first sweep",
          "[status][single_level]")
{
    const auto& sys = sph_system();
    for (const double pivot : {-1.5, 0.0, nan_value}) {
        INFO("a_77 = " << pivot);
        auto a = sys.matrix;
        a.values()[static_cast<std::size_t>(a.diagonal()[7])] = pivot;
        std::vector<double> x(sys.rhs.size(), 0.25);
        const auto gs = solver::single_level_solve<smoother::gauss_seidel>(a, sys.rhs, x);
        CHECK(gs.status == solve_status::breakdown);
        CHECK(gs.iterations == 0);
        require_history_and_finite(gs, x);
        CHECK_THAT(gs.message, Contains("diagonal a_ii of row 7 is " + to_text(pivot)) &&
                                   Contains("expected a positive finite pivot"));
        CHECK(x == std::vector<double>(sys.rhs.size(), 0.25)); // untouched
        const auto gss = solver::single_level_solve<smoother::gauss_seidel_silva>(a, sys.rhs, x);
        CHECK(gss.status == solve_status::breakdown);
        const auto jac = solver::single_level_solve<smoother::damped_jacobi>(a, sys.rhs, x);
        CHECK(jac.status == solve_status::breakdown);
        require_history_and_finite(jac, x);
    }
}

TEST_CASE("single level: values overflowing mid-solve end as non_finite with a finite iterate",
          "[status][single_level]")
{
    // Gauss-Seidel on [[1, 3], [3, 1]] grows 9x per sweep; with divergence detection pushed out
    // of the way the squared update overflows after ~160 sweeps, while x is still finite.
    const auto a = dense(2, {1, 3, 3, 1});
    std::vector<double> b{1, 1}, x{0, 0};
    solver::single_level_params p;
    p.stopping.divergence_factor = 1e300;
    const auto rep = solver::single_level_solve<smoother::gauss_seidel>(a, b, x, p);
    CHECK(rep.status == solve_status::non_finite);
    require_history_and_finite(rep, x);
    CHECK(rep.iterations > 100);
    CHECK_FALSE(std::isfinite(rep.history.back()));
    CHECK_THAT(rep.message, Contains("non-finite stopping measure at iteration " + std::to_string(rep.iterations)));
    // An infinite b_i makes x_i infinite in the first sweep: the snapshot (x0) comes back.
    std::vector<double> c{1, std::numeric_limits<double>::infinity()}, y{0.5, 0.5};
    const auto inf = solver::single_level_solve<smoother::gauss_seidel>(a, c, y);
    CHECK(inf.status == solve_status::non_finite);
    require_history_and_finite(inf, y);
    CHECK(y == std::vector<double>{0.5, 0.5});
    CHECK_THAT(inf.message, Contains("returned the finite iterate of iteration 0"));
}

TEST_CASE("single level: by default a run that stops making progress ends as stagnated", "[status][single_level]")
{
    // The default window (1000 sweeps without a new minimum) ends an unreachable tolerance.
    const auto sys = test_support::brookshaw_system(8, 0.0, scene::c1_polynomial<double>{});
    solver::single_level_params p;
    p.stopping.criterion = solver::stopping_criterion::relative_residual;
    p.stopping.tolerance = 1e-30;
    std::vector<double> x(sys.rhs.size(), 0.0);
    const auto rep = solver::single_level_solve<smoother::gauss_seidel>(sys.matrix, sys.rhs, x, p);
    CHECK(rep.status == solve_status::stagnated);
    require_history_and_finite(rep, x);
    CHECK(rep.iterations < 3000);
    CHECK(rep.relative_residual < 1e-13);
    CHECK_THAT(rep.message, Contains("window 1000"));
}

// ---------------------------------------------------------------------------------------------
// Stand-alone AML (aml_solve); converged is covered by the AML tests.

TEST_CASE("aml_solve: the iteration limit ends as max_iterations with the cycles so far", "[status][aml]")
{
    const auto& sys = sph_system();
    const aml::hierarchy<double> h(sys.matrix);
    solver::aml_solve_params sp;
    sp.stopping.max_iterations = 2;
    std::vector<double> x(sys.rhs.size(), 0.0);
    const auto rep = solver::aml_solve(h, sys.rhs, x, sp);
    CHECK(rep.status == solve_status::max_iterations);
    require_history_and_finite(rep, x);
    CHECK(rep.iterations == 2);
    CHECK(rep.history[1] < rep.history[0]);
    CHECK(rep.residual_history.size() == 2);
    CHECK_THAT(rep.message, Contains("iteration limit 2 reached"));
}

TEST_CASE("aml_solve: a damped-Jacobi smoother with omega = 2 makes the cycle diverge", "[status][aml]")
{
    const auto& sys = sph_system();
    using jacobi = aml::with_smoother<smoother::damped_jacobi>;
    aml::hierarchy<double, std::int32_t, jacobi>::params hp;
    hp.smoother.omega = 2.0;
    const aml::hierarchy<double, std::int32_t, jacobi> h(sys.matrix, hp);
    std::vector<double> x(sys.rhs.size(), 0.0);
    const auto rep = solver::aml_solve(h, sys.rhs, x);
    CHECK(rep.status == solve_status::diverged);
    require_history_and_finite(rep, x);
    CHECK(rep.iterations < 50);
    CHECK(rep.history.back() > 1e8 * rep.history.front());
    CHECK_THAT(rep.message, Contains("exceeds 100000000 x its first value"));
}

TEST_CASE("aml_solve: an unreachable tolerance ends as stagnated by default", "[status][aml]")
{
    const auto& sys = sph_system();
    const aml::hierarchy<double> h(sys.matrix);
    std::vector<double> x(sys.rhs.size(), 0.0);
    const auto rep = test_support::aml_solve_to_residual(h, sys.rhs, x, 1e-30);
    CHECK(rep.status == solve_status::stagnated);
    require_history_and_finite(rep, x);
    CHECK(rep.iterations < 500); // not the cycle limit
    CHECK(rep.relative_residual < 1e-13);
    CHECK_THAT(rep.message, Contains("no new minimum") && Contains("window 50"));
}

TEST_CASE("aml_solve: a negative pivot on a smoothed level is a breakdown before the first cycle", "[status][aml]")
{
    // 1D Poisson with a_55 = -2: coarsened to 4 levels, row 5 of the finest level is smoothed.
    const int n = 20;
    auto a = tridiagonal(n, 2.0);
    a.values()[static_cast<std::size_t>(a.diagonal()[5])] = -2.0;
    aml::hierarchy<double>::params hp;
    hp.coarse_size = 4;
    const aml::hierarchy<double> h(a, hp);
    REQUIRE(h.levels() >= 2);
    std::vector<double> b(n, 1.0), x(n, 0.0);
    const auto rep = solver::aml_solve(h, b, x);
    CHECK(rep.status == solve_status::breakdown);
    CHECK(rep.iterations == 0);
    require_history_and_finite(rep, x);
    CHECK_THAT(rep.message, Contains("diagonal a_ii of row 5 on level 0 is -2") && Contains("expected a positive"));
    // With one level the dense LU (partial pivoting) solves it: no smoother, no breakdown.
    hp.max_levels = 1;
    const aml::hierarchy<double> direct(a, hp);
    std::vector<double> y(n, 0.0);
    CHECK(solver::aml_solve(direct, b, y).converged());
}

TEST_CASE("aml_solve: a NaN in the right-hand side ends as non_finite with the last finite iterate",
          "[status][aml]")
{
    const auto& sys = sph_system();
    auto b = sys.rhs;
    b[11] = nan_value;
    const aml::hierarchy<double> h(sys.matrix);
    std::vector<double> x(b.size(), 0.0);
    const auto rep = solver::aml_solve(h, b, x);
    CHECK(rep.status == solve_status::non_finite);
    require_history_and_finite(rep, x);
    CHECK(rep.iterations == 1);
    CHECK(x == std::vector<double>(b.size(), 0.0));
    CHECK_THAT(rep.message, Contains("returned the last finite iterate"));
}

TEST_CASE("aml_solve: an x that overflows where the fused residual does not look ends as non_finite, x finite",
          "[status][aml]")
{
    // The SPH matrix plus one unknown coupled to nothing, a_mm = 1e-300 and b_m = 1e10: the
    // first sweep sets x_m = b_m / a_mm = inf, but a residual taken from the sweeps' updates
    // reads no entry of row m (nor of column m), so it stays finite, and so does the residual
    // change of Eq. 22. Found by fuzz_aml (tests/fuzz/corpus/crash-x-overflows-where-the-
    // residual-does-not-look: a_mm = 4.9e-324, b_m = 1); before the fix aml_solve went on
    // cycling, kept the inf as its "last finite iterate" and handed it back.
    const auto& sys = sph_system();
    const auto& a = sys.matrix;
    const auto n = a.rows();
    auto rp = a.row_ptr();
    auto ci = a.col_idx();
    auto v = a.values();
    ci.push_back(n);
    v.push_back(1e-300);
    rp.push_back(rp.back() + 1);
    const matrix big(n + 1, n + 1, rp, ci, v);
    auto b = sys.rhs;
    b.push_back(1e10);
    const aml::hierarchy<double> h(big);
    std::vector<double> x(b.size(), 0.0);
    solver::aml_solve_params sp;
    sp.stopping.criterion = solver::stopping_criterion::residual_change;
    const auto rep = solver::aml_solve(h, b, x, sp);
    CHECK(rep.status == solve_status::non_finite);
    require_history_and_finite(rep, x);
    CHECK(rep.iterations == 1);
    CHECK(x == std::vector<double>(b.size(), 0.0));
    CHECK_THAT(rep.message, Contains("x has a non-finite entry after cycle 1"));
    CHECK_THAT(rep.message, Contains("returned the last finite iterate"));
}

TEST_CASE("aml_solve: an iterated coarsest level stops sweeping on a non-finite residual", "[status][aml]")
{
    // dense_limit = 1 makes the coarsest level (hundreds of rows, two levels) a smoother solve
    // with up to coarse_max_sweeps sweeps; a NaN must not run all 10^6 of them.
    const auto sys = test_support::brookshaw_system(32, 0.499999, scene::c1_polynomial<double>{});
    aml::hierarchy<double>::params hp;
    hp.max_levels = 2;
    hp.dense_limit = 1;
    const aml::hierarchy<double> h(sys.matrix, hp);
    REQUIRE(h.report().coarse_solver == "smoother");
    REQUIRE(h.level_matrix(1).rows() > 200);
    auto b = sys.rhs;
    b[0] = nan_value;
    std::vector<double> x(b.size(), 0.0);
    const auto rep = solver::aml_solve(h, b, x);
    CHECK(rep.status == solve_status::non_finite);
    require_history_and_finite(rep, x);
    // 10^6 sweeps of the coarse level take tens of seconds; stopping at the first check, ~ms.
    CHECK(rep.solve_seconds < 2.0);
}

// ---------------------------------------------------------------------------------------------
// Conjugate gradients, plain (identity preconditioner).

TEST_CASE("CG: converges on the SPH matrix and accepts an exact initial guess", "[status][cg]")
{
    const auto& sys = sph_system();
    std::vector<double> x(sys.rhs.size(), 0.0);
    const auto rep = solver::conjugate_gradient(sys.matrix, sys.rhs, x, solver::identity_preconditioner{});
    CHECK(rep.status == solve_status::converged);
    require_history_and_finite(rep, x);
    CHECK(rep.relative_residual < 1e-8);
    // b = A x exactly: r0 = 0, so r'z = 0 — converged, not a breakdown.
    const auto d = dense(2, {2, 0, 0, 4});
    std::vector<double> b{2, 8}, y{1, 2};
    const auto exact = solver::conjugate_gradient(d, b, y, solver::identity_preconditioner{});
    CHECK(exact.status == solve_status::converged);
    CHECK(exact.iterations == 0);
    CHECK(y == std::vector<double>{1, 2});
}

TEST_CASE("CG: a non-symmetric matrix is refused, naming the first differing pair at any thread count",
          "[status][cg][symmetry]")
{
    auto refuse = [](const matrix& a) {
        std::vector<double> b(static_cast<std::size_t>(a.rows()), 1.0), x;
        try {
            (void)solver::conjugate_gradient(a, b, x, solver::identity_preconditioner{});
        } catch (const invalid_matrix& e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    // a(1, 3) = -1 against a(3, 1) = -0.5: both stored, values differ.
    std::vector<double> values(36, 0.0);
    for (int i = 0; i < 6; ++i) values[i * 6 + i] = 4;
    values[1 * 6 + 3] = -1;
    values[3 * 6 + 1] = -0.5;
    CHECK_THAT(refuse(dense(6, values)), Contains("a(1, 3) = -1 but a(3, 1) = -0.5") && Contains("GMRES"));
    // a(4, 2) stored below the diagonal, a(2, 4) not at all: a search from the upper
    // triangle alone never sees it.
    values[3 * 6 + 1] = -1;
    values[4 * 6 + 2] = -2;
    CHECK_THAT(refuse(dense(6, values)), Contains("a(2, 4) = 0 but a(4, 2) = -2"));
    values[4 * 6 + 2] = 0;
    CHECK(refuse(dense(6, values)) == "accepted");
    // Within the tolerance (1e-12 relative): accepted.
    values[1 * 6 + 3] = -1.0 + 1e-14;
    CHECK(refuse(dense(6, values)) == "accepted");

    // The SPH matrix, symmetric, then with two entries changed far apart: the pair of the
    // smaller row is named at 1, 2 and 3 threads (rows split differently among threads).
    const auto& sys = sph_system();
    const int saved = omp_get_max_threads();
    auto a = sys.matrix;
    auto broken = [&](std::int64_t row) { // an off-diagonal entry of row `row`, scaled
        auto& v = a.values();
        const auto k = a.row_ptr()[row] + 1;
        v[k] *= 1.5;
        return std::pair<std::int64_t, std::int64_t>{row, a.col_idx()[k]};
    };
    for (int t : {1, 2, 3}) {
        omp_set_num_threads(t);
        CHECK(refuse(a) == "accepted");
    }
    const auto late = broken(a.rows() - 20), early = broken(a.rows() / 2 + 3);
    const auto lo = std::min(early.first, early.second), hi = std::max(early.first, early.second);
    (void)late;
    for (int t : {1, 2, 3}) {
        omp_set_num_threads(t);
        CHECK_THAT(refuse(a), Contains("a(" + std::to_string(lo) + ", " + std::to_string(hi) + ") = "));
    }
    omp_set_num_threads(saved);
}

TEST_CASE("CG: the iteration limit ends as max_iterations", "[status][cg]")
{
    const auto& sys = sph_system();
    solver::cg_params cp;
    cp.stopping.max_iterations = 3;
    std::vector<double> x(sys.rhs.size(), 0.0);
    const auto rep = solver::conjugate_gradient(sys.matrix, sys.rhs, x, solver::identity_preconditioner{}, cp);
    CHECK(rep.status == solve_status::max_iterations);
    require_history_and_finite(rep, x);
    CHECK(rep.iterations == 3);
    CHECK(rep.relative_residual == Approx(rep.history.back()).epsilon(1e-6));
}

TEST_CASE("CG: a residual that grows past the divergence factor ends as diverged", "[status][cg]")
{
    // diag(1, 100, 1e4), b = (1, 1, 1e-4): CG's residual goes 0.980 -> 34.8 at iteration 2
    // (the 2-norm residual of CG is not monotone); a factor of 10 calls that divergence.
    const auto a = dense(3, {1, 0, 0, 0, 100, 0, 0, 0, 1e4});
    std::vector<double> b{1, 1, 1e-4}, x(3, 0.0);
    solver::cg_params cp;
    cp.stopping.divergence_factor = 10.0;
    const auto rep = solver::conjugate_gradient(a, b, x, solver::identity_preconditioner{}, cp);
    CHECK(rep.status == solve_status::diverged);
    require_history_and_finite(rep, x);
    REQUIRE(rep.iterations == 2);
    CHECK(rep.history[0] == Approx(0.9803).epsilon(1e-3));
    CHECK(rep.history[1] == Approx(34.82).epsilon(1e-3));
    CHECK_THAT(rep.message, Contains("exceeds 10 x its first value"));
}

TEST_CASE("CG: a tolerance below round-off ends as stagnated, not as a false convergence", "[status][cg]")
{
    // The recursively updated residual keeps falling to 1e-30; the true one stops near 1e-15.
    // Without a window, the check of the true residual at the apparent convergence ends it.
    const auto& sys = sph_system();
    solver::cg_params cp;
    cp.stopping.tolerance = 1e-30;
    cp.stopping.stagnation_window = 0;
    std::vector<double> x(sys.rhs.size(), 0.0);
    const auto rep = solver::conjugate_gradient(sys.matrix, sys.rhs, x, solver::identity_preconditioner{}, cp);
    CHECK(rep.status == solve_status::stagnated);
    require_history_and_finite(rep, x);
    CHECK(rep.relative_residual < 1e-13);
    CHECK(rep.relative_residual > 1e-30);
    CHECK(rep.final_measure == Approx(rep.relative_residual).epsilon(1e-6)); // the true residual
    CHECK(rep.iterations < 1000);
    CHECK_THAT(rep.message, Contains("met the tolerance 1.0000000000000001e-30") &&
                                Contains("below the attainable accuracy"));
    // With the default window the recursion's own stall (near 1e-30) may end it first: still
    // stagnated, well before the iteration limit.
    cp = {};
    cp.stopping.tolerance = 1e-30;
    std::vector<double> y(sys.rhs.size(), 0.0);
    const auto dflt = solver::conjugate_gradient(sys.matrix, sys.rhs, y, solver::identity_preconditioner{}, cp);
    CHECK(dflt.status == solve_status::stagnated);
    require_history_and_finite(dflt, y);
    CHECK(dflt.iterations < 1000);
    CHECK(dflt.relative_residual < 1e-13);
}

TEST_CASE("CG: an indefinite matrix with a positive diagonal is a breakdown", "[status][cg]")
{
    using solver::identity_preconditioner;
    // [[1, 2], [2, 1]] has eigenvalues 3 and -1; p = b = (1, -1) gives p'Ap = -2 at once.
    const auto small = dense(2, {1, 2, 2, 1});
    std::vector<double> b{1, -1}, x(2, 0.0);
    const auto first = solver::conjugate_gradient(small, b, x, identity_preconditioner{});
    CHECK(first.status == solve_status::breakdown);
    CHECK(first.iterations == 0);
    require_history_and_finite(first, x);
    CHECK_THAT(first.message, Contains("p'Ap = -2 at iteration 1") && Contains("not positive definite"));

    // tridiag(-1, 1.9, -1): symmetric, diagonally "almost" dominant, indefinite (eigenvalues
    // 1.9 - 2cos(k pi/31)); from b = e_1 the negative curvature shows at iteration 9.
    const auto a = tridiagonal(30, 1.9);
    std::vector<double> e1(30, 0.0), y(30, 0.0);
    e1[0] = 1.0;
    const auto rep = solver::conjugate_gradient(a, e1, y, identity_preconditioner{});
    CHECK(rep.status == solve_status::breakdown);
    REQUIRE(rep.iterations == 8);
    require_history_and_finite(rep, y);
    CHECK_THAT(rep.message, Contains("p'Ap = -0.151") && Contains("at iteration 9"));
}

TEST_CASE("CG: NaN in the right-hand side or from the preconditioner ends as non_finite", "[status][cg]")
{
    const auto& sys = sph_system();
    auto b = sys.rhs;
    b[3] = nan_value;
    std::vector<double> x(b.size(), 0.0);
    const auto rep = solver::conjugate_gradient(sys.matrix, b, x, solver::identity_preconditioner{});
    CHECK(rep.status == solve_status::non_finite);
    require_history_and_finite(rep, x);
    CHECK_THAT(rep.message, Contains("r'z = nan at iteration 1") && Contains("non-finite"));

    for (const double bad : {nan_value, std::numeric_limits<double>::infinity()}) {
        INFO("preconditioner value " << bad);
        std::vector<double> y(sys.rhs.size(), 0.0);
        const auto mid = solver::conjugate_gradient(sys.matrix, sys.rhs, y, poisoned_preconditioner{3, bad});
        CHECK(mid.status == solve_status::non_finite);
        CHECK(mid.iterations == 3);
        require_history_and_finite(mid, y);
        CHECK(mid.relative_residual == Approx(mid.history.back()).epsilon(1e-6)); // y is iterate 3
    }
}

// ---------------------------------------------------------------------------------------------
// Conjugate gradients with an AML preconditioner (converged: the AML tests).

TEST_CASE("AML-CG: the iteration limit and an unreachable tolerance", "[status][cg][aml]")
{
    const auto& sys = sph_system();
    using sgs = aml::with_smoother<smoother::symmetric_gauss_seidel>;
    const aml::hierarchy<double, std::int32_t, sgs> h(sys.matrix);
    solver::cg_params cp;
    cp.stopping.max_iterations = 2;
    std::vector<double> x(sys.rhs.size(), 0.0);
    const auto limited = solver::conjugate_gradient(sys.matrix, sys.rhs, x, cycle_of(h), cp);
    CHECK(limited.status == solve_status::max_iterations);
    CHECK(limited.iterations == 2);
    require_history_and_finite(limited, x);

    cp = {};
    cp.stopping.tolerance = 1e-30;
    cp.stopping.stagnation_window = 0; // the true-residual check, not the window
    std::vector<double> y(sys.rhs.size(), 0.0);
    const auto deep = solver::conjugate_gradient(sys.matrix, sys.rhs, y, cycle_of(h), cp);
    CHECK(deep.status == solve_status::stagnated);
    require_history_and_finite(deep, y);
    CHECK(deep.iterations < 60);
    CHECK(deep.relative_residual < 1e-13);
    CHECK_THAT(deep.message, Contains("below the attainable accuracy"));
}

TEST_CASE("AML-CG: an indefinite preconditioner (damped Jacobi, omega = 2) is a breakdown", "[status][cg][aml]")
{
    // Symmetric but not positive: (1 - 2 lambda)^4 > 1 for the high modes of D^-1 A.
    const auto& sys = sph_system();
    using jacobi = aml::with_smoother<smoother::damped_jacobi>;
    aml::hierarchy<double, std::int32_t, jacobi>::params hp;
    hp.smoother.omega = 2.0;
    const aml::hierarchy<double, std::int32_t, jacobi> h(sys.matrix, hp);
    std::vector<double> x(sys.rhs.size(), 0.0);
    const auto rep = solver::conjugate_gradient(sys.matrix, sys.rhs, x, cycle_of(h));
    CHECK(rep.status == solve_status::breakdown);
    REQUIRE(rep.iterations == 1);
    require_history_and_finite(rep, x);
    CHECK_THAT(rep.message, Contains("r'z = -") && Contains("at iteration 2") &&
                                Contains("the preconditioner is not positive definite"));
}

TEST_CASE("AML-CG: non-symmetric smoothers inside CG", "[status][cg][aml]")
{
    const auto& sys = sph_system();
    // A deliberately non-symmetric, non-convergent smoother (forward SOR, omega = 3): the cycle
    // is not positive definite and CG reports the breakdown at its first step.
    using sor = aml::with_smoother<forward_sor>;
    const aml::hierarchy<double, std::int32_t, sor> hs(sys.matrix);
    std::vector<double> x(sys.rhs.size(), 0.0);
    const auto broken = solver::conjugate_gradient(sys.matrix, sys.rhs, x, cycle_of(hs, 1, 0));
    CHECK(broken.status == solve_status::breakdown);
    CHECK(broken.iterations == 0);
    require_history_and_finite(broken, x);
    CHECK_THAT(broken.message, Contains("r'z = -") && Contains("not positive definite"));

    // Forward Gauss-Seidel (the paper's smoother) only post-smoothing: non-symmetric but
    // positive (x'(D + L)^-T x > 0 for SPD A), so no breakdown — CG loses its short
    // recurrence and stalls near 1e-4; the window ends it as stagnated, not at the limit.
    const aml::hierarchy<double> hg(sys.matrix);
    solver::cg_params cp;
    cp.stopping.stagnation_window = 20;
    std::vector<double> y(sys.rhs.size(), 0.0);
    const auto stalled = solver::conjugate_gradient(sys.matrix, sys.rhs, y, cycle_of(hg, 0, 1), cp);
    CHECK(stalled.status == solve_status::stagnated);
    require_history_and_finite(stalled, y);
    CHECK(stalled.iterations < 200);
    CHECK(stalled.relative_residual > 1e-6);
    CHECK_THAT(stalled.message, Contains("window 20"));
    // The same cycle with symmetric Gauss-Seidel converges in a few iterations.
    using sgs = aml::with_smoother<smoother::symmetric_gauss_seidel>;
    const aml::hierarchy<double, std::int32_t, sgs> hsym(sys.matrix);
    std::vector<double> z(sys.rhs.size(), 0.0);
    const auto good = solver::conjugate_gradient(sys.matrix, sys.rhs, z, cycle_of(hsym, 1, 1), cp);
    CHECK(good.status == solve_status::converged);
    CHECK(good.iterations < 20);
}

TEST_CASE("AML-CG: a NaN in the right-hand side ends as non_finite", "[status][cg][aml]")
{
    const auto& sys = sph_system();
    using sgs = aml::with_smoother<smoother::symmetric_gauss_seidel>;
    const aml::hierarchy<double, std::int32_t, sgs> h(sys.matrix);
    auto b = sys.rhs;
    b[100] = nan_value;
    std::vector<double> x(b.size(), 0.0);
    const auto rep = solver::conjugate_gradient(sys.matrix, b, x, cycle_of(h));
    CHECK(rep.status == solve_status::non_finite);
    require_history_and_finite(rep, x);
}

// ---------------------------------------------------------------------------------------------
// GMRES (converged: the least-squares tests). It cannot diverge: it minimises the residual
// over a growing space, so its residual never rises — checked below.

TEST_CASE("GMRES: the iteration limit, and a residual history that never rises", "[status][gmres]")
{
    const auto& sys = sph_system();
    solver::gmres_params gp;
    gp.restart = 10;
    gp.stopping.max_iterations = 45; // across four restarts
    std::vector<double> x(sys.rhs.size(), 0.0);
    const auto rep = solver::gmres(sys.matrix, sys.rhs, x, solver::identity_preconditioner{}, gp);
    CHECK(rep.status == solve_status::max_iterations);
    require_history_and_finite(rep, x);
    CHECK(rep.iterations == 45);
    for (std::size_t k = 1; k < rep.history.size(); ++k) CHECK(rep.history[k] <= rep.history[k - 1] * (1 + 1e-12));
    CHECK(rep.relative_residual == Approx(rep.history.back()).epsilon(1e-6));
}

TEST_CASE("GMRES: restarted GMRES(1) on a rotation stagnates; an unreachable tolerance too", "[status][gmres]")
{
    // A = [[0, 1], [-1, 0]]: r'Ar = 0 for every r, so a one-vector Krylov space never reduces
    // the residual.
    const auto rot = dense(2, {0, 1, -1, 0}, false);
    std::vector<double> b{1, 0}, x{0, 0};
    solver::gmres_params gp;
    gp.restart = 1;
    gp.stopping.stagnation_window = 5;
    const auto rep = solver::gmres(rot, b, x, solver::identity_preconditioner{}, gp);
    CHECK(rep.status == solve_status::stagnated);
    CHECK(rep.iterations == 6);
    require_history_and_finite(rep, x);
    for (double h : rep.history) CHECK(h == 1.0);
    CHECK_THAT(rep.message, Contains("no new minimum of the measure since iteration 1"));

    // AML-GMRES to 1e-30: the estimate |g| falls that far, the true residual does not.
    const auto& sys = sph_system();
    const aml::hierarchy<double> h(sys.matrix);
    solver::gmres_params deep;
    deep.stopping.tolerance = 1e-30;
    deep.stopping.stagnation_window = 0; // the true-residual check, not the window
    std::vector<double> y(sys.rhs.size(), 0.0);
    const auto r2 = solver::gmres(sys.matrix, sys.rhs, y, cycle_of(h), deep);
    CHECK(r2.status == solve_status::stagnated);
    require_history_and_finite(r2, y);
    CHECK(r2.relative_residual < 1e-13);
    CHECK(r2.final_measure == Approx(r2.relative_residual).epsilon(1e-6));
    CHECK_THAT(r2.message, Contains("below the attainable accuracy"));
}

TEST_CASE("GMRES: a Krylov space that stops growing before convergence is a breakdown", "[status][gmres]")
{
    // A = [[0, 1], [0, 0]] (nilpotent), b = e_2: A b = e_1, A e_1 = 0 — the second Arnoldi
    // column is zero and no combination reaches b.
    const auto a = dense(2, {0, 1, 0, 0}, false);
    std::vector<double> b{0, 1}, x{0, 0};
    const auto rep = solver::gmres(a, b, x, solver::identity_preconditioner{});
    CHECK(rep.status == solve_status::breakdown);
    REQUIRE(rep.iterations == 1);
    require_history_and_finite(rep, x);
    CHECK_THAT(rep.message, Contains("Arnoldi step 2"));
}

TEST_CASE("GMRES: NaN in the right-hand side or from the preconditioner ends as non_finite", "[status][gmres]")
{
    const auto& sys = sph_system();
    auto b = sys.rhs;
    b[3] = nan_value;
    std::vector<double> x(b.size(), 0.0);
    const auto rep = solver::gmres(sys.matrix, b, x, solver::identity_preconditioner{});
    CHECK(rep.status == solve_status::non_finite);
    require_history_and_finite(rep, x);
    for (const double bad : {nan_value, std::numeric_limits<double>::infinity(), 1e300}) {
        INFO("preconditioner value " << bad);
        solver::gmres_params gp;
        gp.restart = 2; // restarts apply the first two steps to x before the poison
        std::vector<double> y(sys.rhs.size(), 0.0);
        const auto mid = solver::gmres(sys.matrix, sys.rhs, y, poisoned_preconditioner{3, bad}, gp);
        CHECK(mid.status == solve_status::non_finite);
        CHECK(mid.iterations == 3);
        require_history_and_finite(mid, y);
        CHECK(mid.relative_residual < 1.0);
    }
}

// ---------------------------------------------------------------------------------------------
// BiCGStab (converged: the least-squares tests).

TEST_CASE("BiCGStab: the iteration limit and an unreachable tolerance", "[status][bicgstab]")
{
    const auto& sys = sph_system();
    solver::bicgstab_params bp;
    bp.stopping.max_iterations = 4;
    std::vector<double> x(sys.rhs.size(), 0.0);
    const auto limited = solver::bicgstab(sys.matrix, sys.rhs, x, solver::identity_preconditioner{}, bp);
    CHECK(limited.status == solve_status::max_iterations);
    CHECK(limited.iterations == 4);
    require_history_and_finite(limited, x);

    bp = {};
    bp.stopping.tolerance = 1e-30;
    bp.stopping.stagnation_window = 0; // the true-residual check, not the window
    std::vector<double> y(sys.rhs.size(), 0.0);
    const auto deep = solver::bicgstab(sys.matrix, sys.rhs, y, solver::identity_preconditioner{}, bp);
    CHECK(deep.status == solve_status::stagnated);
    require_history_and_finite(deep, y);
    CHECK(deep.relative_residual < 1e-13);
    CHECK(deep.final_measure == Approx(deep.relative_residual).epsilon(1e-6));
    CHECK_THAT(deep.message, Contains("below the attainable accuracy"));
}

TEST_CASE("BiCGStab: a near-breakdown spike past the divergence factor ends as diverged", "[status][bicgstab]")
{
    // A block [[1e-4, 1], [-1, 1e-4]] (nearly a rotation): (r^, A p) is tiny, alpha huge, and
    // the residual jumps from 2.8 to 1.4e4 at iteration 2.
    const auto a = dense(3, {1, 0, 0, 0, 1e-4, 1, 0, -1, 1e-4});
    std::vector<double> b{1, 1, 1}, x(3, 0.0);
    solver::bicgstab_params bp;
    bp.stopping.divergence_factor = 1e3;
    const auto rep = solver::bicgstab(a, b, x, solver::identity_preconditioner{}, bp);
    CHECK(rep.status == solve_status::diverged);
    REQUIRE(rep.iterations == 2);
    require_history_and_finite(rep, x);
    CHECK(rep.history[0] == Approx(2.788).epsilon(1e-3));
    CHECK(rep.history[1] > 1e4);
    CHECK_THAT(rep.message, Contains("exceeds 1000 x its first value"));
}

TEST_CASE("BiCGStab: a vanishing (r^, A p) is a breakdown", "[status][bicgstab]")
{
    // A rotation: (r^, A r^) = 0 at the first step.
    const auto rot = dense(2, {0, 1, -1, 0}, false);
    std::vector<double> b{1, 0}, x{0, 0};
    const auto first = solver::bicgstab(rot, b, x, solver::identity_preconditioner{});
    CHECK(first.status == solve_status::breakdown);
    CHECK(first.iterations == 0);
    require_history_and_finite(first, x);
    CHECK_THAT(first.message, Contains("(r^, A M^-1 p) = 0 at iteration 1"));
    // diag(1, 0) with b = (1, 1): one step reaches (0, 1), which A annihilates.
    const auto singular = dense(2, {1, 0, 0, 0}, false);
    std::vector<double> c{1, 1}, y{0, 0};
    const auto later = solver::bicgstab(singular, c, y, solver::identity_preconditioner{});
    CHECK(later.status == solve_status::breakdown);
    REQUIRE(later.iterations == 1);
    require_history_and_finite(later, y);
    CHECK_THAT(later.message, Contains("at iteration 2"));
}

TEST_CASE("BiCGStab: NaN in the right-hand side or from the preconditioner ends as non_finite, x finite",
          "[status][bicgstab]")
{
    const auto& sys = sph_system();
    auto b = sys.rhs;
    b[3] = nan_value;
    std::vector<double> x(b.size(), 0.0);
    const auto rep = solver::bicgstab(sys.matrix, b, x, solver::identity_preconditioner{});
    CHECK(rep.status == solve_status::non_finite);
    require_history_and_finite(rep, x);
    CHECK_THAT(rep.message, Contains("(r^, r) = nan"));
    for (const double bad : {nan_value, std::numeric_limits<double>::infinity()}) {
        INFO("preconditioner value " << bad);
        std::vector<double> y(sys.rhs.size(), 0.0);
        const auto mid = solver::bicgstab(sys.matrix, sys.rhs, y, poisoned_preconditioner{3, bad});
        CHECK(mid.status == solve_status::non_finite);
        CHECK(mid.iterations == 2);
        require_history_and_finite(mid, y); // the poisoned step is not taken
        CHECK(mid.relative_residual < 1.0);
    }
}

TEST_CASE("AML-GMRES and AML-BiCGStab: a NaN right-hand side ends as non_finite", "[status][gmres][bicgstab][aml]")
{
    const auto& sys = sph_system();
    const aml::hierarchy<double> h(sys.matrix);
    auto b = sys.rhs;
    b[50] = nan_value;
    std::vector<double> x(b.size(), 0.0), y(b.size(), 0.0);
    const auto g = solver::gmres(sys.matrix, b, x, cycle_of(h));
    CHECK(g.status == solve_status::non_finite);
    require_history_and_finite(g, x);
    const auto s = solver::bicgstab(sys.matrix, b, y, cycle_of(h));
    CHECK(s.status == solve_status::non_finite);
    require_history_and_finite(s, y);
}

TEST_CASE("a singular system is never `converged`: the attainable-accuracy rule needs a fallen residual",
          "[status][poisson_solver][regression]")
{
    // Reported: Brookshaw at Np 128 with no wall particle, f = 1: `converged` after 15 iterations
    // with |b - A psi|/|b| = 5.3 and psi ~ 1e12 (a backward error of 2.5e-16 because |psi| is
    // huge). The assembly now refuses that layout; the same rows are built here by dropping the
    // lattice's Dirichlet couplings, and b = 1 is inconsistent with them.
    const auto sys = test_support::brookshaw_system(128, 0.0, scene::c1_polynomial<double>{});
    const matrix singular = test_support::without_dirichlet_couplings(sys.matrix);
    const std::vector<double> b(sys.rhs.size(), 1.0);
    std::vector<double> psi;
    const poisson_solver<double> s(singular);
    const auto rep = s.solve(b, psi);
    INFO(solver::to_string(rep.status) << ": " << rep.message);
    CHECK_FALSE(rep.converged());
    CHECK(rep.residual_reduction > 1e-8);
    require_history_and_finite(rep, psi);
    // the same solver on the regular system: converged, the residual fell by the tolerance
    const poisson_solver<double> regular(sys.matrix);
    const auto ok = regular.solve(sys.rhs, psi);
    REQUIRE(ok.converged());
    CHECK(ok.residual_reduction <= 1e-12);
    CHECK(ok.relative_residual <= 1e-12);
}

TEST_CASE("confirm_converged: a stopping rule that held without a fallen true residual is taken back",
          "[status][monitor]")
{
    solver::stopping_params update;
    update.criterion = solver::stopping_criterion::update;
    update.tolerance = 1e-8;
    auto ended = [](solve_status st) {
        solver::solve_report r;
        r.status = st;
        r.iterations = 7;
        return r;
    };
    // the update rule held and the true residual fell: kept
    auto rep = ended(solve_status::converged);
    solver::confirm_converged(rep, 2.0, 1e-6, 4.0, update);
    CHECK(rep.converged());
    CHECK(rep.relative_residual == Approx(2.5e-7));
    CHECK(rep.residual_reduction == Approx(5e-7));
    // the update rule held, the true residual grew: stagnated, saying so
    rep = ended(solve_status::converged);
    solver::confirm_converged(rep, 2.0, 3.0, 4.0, update);
    CHECK(rep.status == solve_status::stagnated);
    CHECK_THAT(rep.message, Contains("stopping rule (update, tolerance 1e-08) held after 7 iterations") &&
                                Contains("did not fall below the initial 2"));
    // the relative-residual rule needs the true residual below the tolerance
    solver::stopping_params residual = update;
    residual.criterion = solver::stopping_criterion::relative_residual;
    rep = ended(solve_status::converged);
    solver::confirm_converged(rep, 2.0, 1e-6, 4.0, residual);
    CHECK(rep.status == solve_status::stagnated);
    CHECK_THAT(rep.message, Contains("is above the tolerance"));
    // a non-finite true residual never passes; other statuses are left as they are
    rep = ended(solve_status::converged);
    solver::confirm_converged(rep, 2.0, nan_value, 4.0, update);
    CHECK(rep.status == solve_status::stagnated);
    rep = ended(solve_status::max_iterations);
    solver::confirm_converged(rep, 2.0, 3.0, 4.0, update);
    CHECK(rep.status == solve_status::max_iterations);
    CHECK(rep.message.empty());
}

TEST_CASE("the update rules end `converged` only where the true residual fell", "[status][aml][single_level]")
{
    // On the singular rows with b = 1 the iterates drift: Gauss-Seidel-Silva with the paper's
    // update rule (Eq. 21) may not call that converged, whatever its update measure does.
    const auto sys = test_support::brookshaw_system(16, 0.0, scene::c1_polynomial<double>{});
    const matrix singular = test_support::without_dirichlet_couplings(sys.matrix);
    const std::vector<double> b(sys.rhs.size(), 1.0);
    std::vector<double> x;
    solver::single_level_params sp;
    sp.stopping.max_iterations = 3000;
    const auto gss = solver::single_level_solve<smoother::gauss_seidel_silva>(singular, b, x, sp);
    INFO("GSS: " << solver::to_string(gss.status) << ": " << gss.message);
    CHECK_FALSE(gss.converged());
    CHECK(gss.residual_reduction > 1e-3);
}
