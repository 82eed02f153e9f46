// The short cuts of the solution and setup phases give what the long way gives: the first
// sweep from zero equals a full sweep on a zeroed x, the fused residual equals b − Ax, the
// preconditioner with backward post-smoothing is symmetric (and plain forward GS is not),
// SpGEMM equals a dense product, unsorted intermediates change no value of R·A·P, and the
// PMaxElmts truncation keeps the largest weights and the row sum.

#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "test_support.hpp"

using namespace sphaml;
using test_support::brookshaw_system;
using test_support::direct_solve;
using test_support::relative_difference;
using test_support::thread_count_guard;
using test_support::disordered_system;
using matrix = sparse::csr_matrix<double, std::int32_t>;

namespace {



std::vector<double> random_vector(std::size_t n, unsigned seed)
{
    std::mt19937 gen(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<double> v(n);
    for (auto& x : v) x = u(gen);
    return v;
}

double dot(const std::vector<double>& x, const std::vector<double>& y)
{
    double s = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) s += x[i] * y[i];
    return s;
}

Eigen::MatrixXd dense(const matrix& a)
{
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(a.rows(), a.cols());
    for (std::int32_t i = 0; i < a.rows(); ++i)
        for (auto k = a.row_ptr()[i]; k < a.row_ptr()[i + 1]; ++k) m(i, a.col_idx()[k]) += a.values()[k];
    return m;
}

/// A random sparse matrix with about `per_row` entries a row (sorted, no duplicates).
matrix random_sparse(std::int32_t rows, std::int32_t cols, int per_row, unsigned seed)
{
    std::mt19937 gen(seed);
    std::uniform_int_distribution<std::int32_t> col(0, cols - 1);
    std::uniform_real_distribution<double> val(-2.0, 2.0);
    std::vector<std::int64_t> rp{0};
    std::vector<std::int32_t> ci;
    std::vector<double> v;
    for (std::int32_t i = 0; i < rows; ++i) {
        std::vector<std::int32_t> c;
        for (int k = 0; k < per_row; ++k) c.push_back(col(gen));
        std::sort(c.begin(), c.end());
        c.erase(std::unique(c.begin(), c.end()), c.end());
        for (auto j : c) {
            ci.push_back(j);
            v.push_back(val(gen));
        }
        rp.push_back(static_cast<std::int64_t>(ci.size()));
    }
    return matrix::from_trusted(rows, cols, std::move(rp), std::move(ci), std::move(v));
}

/// check(smoother, label) for GS and for hybrid GS and SGS at 1 and 2 threads, each with the
/// residual taken behind the sweep and, on a symmetric A, scattered along the updated rows.
template <class Check>
void for_each_forward_smoother(const matrix& a, Check check)
{
    thread_count_guard guard;
    for (bool scatter : {false, true}) {
        INFO((scatter ? "residual scattered (symmetric_matrix)" : "residual behind the sweep"));
        smoother::gauss_seidel<double>::params gp;
        gp.symmetric_matrix = scatter;
        check(smoother::gauss_seidel<double>(a, gp), "gs");
        for (int threads : {1, 2}) {
            omp_set_num_threads(threads);
            for (bool symmetric : {false, true}) {
                smoother::hybrid_gauss_seidel<double>::params hp;
                hp.symmetric = symmetric;
                hp.symmetric_matrix = scatter;
                INFO((symmetric ? "hybrid-sgs, " : "hybrid-gs, ") << threads << " thread(s)");
                check(smoother::hybrid_gauss_seidel<double>(a, hp), "hybrid");
            }
        }
    }
}

} // namespace

TEST_CASE("the first sweep from zero equals a full sweep on a zeroed x, bit for bit", "[smoother][fast]")
{
    const auto& sys = disordered_system();
    const auto& a = sys.matrix;
    const auto& b = sys.rhs;
    auto check = [&](const auto& s, const char* what) {
        INFO(what);
        std::vector<double> full(b.size(), 0.0), fast(b.size(), 0.0);
        s.sweep(a, b, full);
        s.sweep_from_zero(a, b, fast);
        REQUIRE(full == fast);
    };
    check(smoother::symmetric_gauss_seidel<double>(a), "sgs");
    for_each_forward_smoother(a, check);
}

TEST_CASE("the residual fused with the sweep from zero equals b - Ax", "[smoother][fast]")
{
    const auto& sys = disordered_system();
    const auto& a = sys.matrix;
    const auto& b = sys.rhs;
    auto check = [&](const auto& s, const char* what) {
        INFO(what);
        std::vector<double> x(b.size(), 0.0), r(b.size()), reference(b.size());
        s.sweep_from_zero(a, b, x, r);
        sparse::residual(a, b, x, reference);
        // The fused form drops the rounding residue of each row's own equation: equal to
        // rounding, relative to the residual's size.
        CHECK(relative_difference(r, reference) < 1e-12);
    };
    for_each_forward_smoother(a, check);
}

TEST_CASE("the residual fused with a forward or backward sweep from any x equals b - Ax, and x is the plain "
          "sweep's", "[smoother][fast]")
{
    const auto& sys = disordered_system();
    const auto& a = sys.matrix;
    const auto& b = sys.rhs;
    auto check = [&](const auto& s, const char* what) {
        for (const bool backward : {false, true}) {
            INFO(what << (backward ? ", backward" : ", forward"));
            std::vector<double> x(b.size(), 0.0);
            for (int k = 0; k < 3; ++k) s.sweep(a, b, x); // a non-zero iterate with a small residual
            std::vector<double> plain = x, r(b.size()), reference(b.size());
            if (backward) {
                s.sweep_backward(a, b, plain);
                s.sweep_backward_and_residual(a, b, x, r);
            } else {
                s.sweep(a, b, plain);
                s.sweep_and_residual(a, b, x, r);
            }
            REQUIRE(x == plain);
            sparse::residual(a, b, x, reference);
            // −Σ a_ij δ_j drops the rounding residue of each row's own equation: equal to
            // rounding, relative to the residual's size (here about 1e-2 of ‖b‖).
            CHECK(relative_difference(r, reference) < 1e-12);
        }
    };
    for_each_forward_smoother(a, check);
    // symmetric GS takes its residual from the backward half
    const smoother::symmetric_gauss_seidel<double> sgs(a);
    std::vector<double> x(b.size(), 0.0), plain(b.size(), 0.0), r(b.size()), reference(b.size());
    sgs.sweep_from_zero(a, b, plain);
    sgs.sweep_from_zero(a, b, x, r);
    REQUIRE(x == plain);
    sgs.sweep(a, b, plain);
    sgs.sweep_and_residual(a, b, x, r);
    REQUIRE(x == plain);
    sparse::residual(a, b, x, reference);
    CHECK(relative_difference(r, reference) < 1e-12);
}

TEST_CASE("a cycle that also returns the residual: the same x, and r = b - Ax to rounding", "[aml][fast]")
{
    const auto& sys = disordered_system();
    // serial GS: its last post-sweep gives r, behind the sweep or scattered (every coarse
    // level is symmetric to rounding, R = Pᵀ)
    aml::hierarchy<double>::params scattering;
    scattering.smoother.symmetric_matrix = true;
    const aml::hierarchy<double> behind(sys.matrix), scattered(sys.matrix, scattering);
    for (const auto* h : {&behind, &scattered})
    for (const auto type : {aml::cycle_type::V, aml::cycle_type::W, aml::cycle_type::K}) {
        for (const int nu2 : {0, 1, 2}) {
            for (const bool backward : {false, true}) {
                INFO((h == &scattered ? "scattered, " : "behind the sweep, ") << "cycle " << static_cast<int>(type)
                                                                              << ", nu2 = " << nu2
                                                                              << ", backward_post = " << backward);
                const aml::cycle_params c{type, 2, nu2, backward};
                std::vector<double> x1(sys.rhs.size(), 0.0), x2 = x1, r(3, 0.0), reference(sys.rhs.size());
                for (int k = 0; k < 2; ++k) {
                    h->cycle(c, sys.rhs, x1);
                    h->cycle(c, sys.rhs, x2, r);
                }
                REQUIRE(x1 == x2);
                sparse::residual(sys.matrix, sys.rhs, x2, reference);
                CHECK(relative_difference(r, reference) < 1e-10);
            }
        }
    }
}

TEST_CASE("the preconditioner is the cycle from zero, and backward post-smoothing makes it symmetric",
          "[aml][fast]")
{
    const auto& sys = disordered_system();
    const auto& a = sys.matrix;
    const aml::hierarchy<double> h(a);
    const auto u = random_vector(sys.rhs.size(), 1), w = random_vector(sys.rhs.size(), 2);
    auto apply = [&](const aml::cycle_params& c, const std::vector<double>& r) {
        std::vector<double> z;
        h.precondition(c, r, z);
        return z;
    };
    for (bool backward : {false, true}) {
        INFO("backward_post = " << backward);
        const aml::cycle_params c{aml::cycle_type::V, 1, 1, backward};
        // precondition() (zero-guess short cuts) against cycle() on a zeroed x (none)
        std::vector<double> z_long(u.size(), 0.0);
        h.cycle(c, u, z_long);
        CHECK(relative_difference(apply(c, u), z_long) < 1e-12);
        // <M⁻¹u, w> against <u, M⁻¹w>
        const double uw = dot(apply(c, u), w), wu = dot(u, apply(c, w));
        const double asym = std::abs(uw - wu) / std::max(std::abs(uw), std::abs(wu));
        INFO("<Mu,w> = " << uw << ", <u,Mw> = " << wu);
        if (backward) CHECK(asym < 1e-12);
        else CHECK(asym > 1e-6); // forward GS on both legs: not symmetric, the check can fail
    }
    // inside CG it reproduces the direct solve
    const auto exact = direct_solve(a, sys.rhs);
    const solver::aml_preconditioner<aml::hierarchy<double>> m{h, {aml::cycle_type::V, 1, 1, true}};
    std::vector<double> x(sys.rhs.size(), 0.0);
    solver::cg_params cp;
    cp.stopping.tolerance = 1e-10;
    const auto rep = solver::conjugate_gradient(a, sys.rhs, x, m, cp);
    INFO(rep.iterations << " iterations, " << rep.message);
    REQUIRE(rep.converged());
    CHECK(relative_difference(x, exact) < 1e-8);
}

TEST_CASE("CG with A p from the cycle's fused residual: r - Az to rounding, and the same solve as with an SpMV",
          "[aml][fast][cg]")
{
    const auto& sys = disordered_system();
    const auto& a = sys.matrix;
    const auto exact = direct_solve(a, sys.rhs);
    const auto u = random_vector(sys.rhs.size(), 3);
    thread_count_guard guard;
    auto check = [&](const auto& h, const aml::cycle_params& c, const char* what) {
        INFO(what);
        const solver::aml_preconditioner<std::decay_t<decltype(h)>> m{h, c};
        REQUIRE(m.gives_residual());
        std::vector<double> z, z_plain, s, reference(u.size());
        m.apply_with_residual(u, z, s);
        m.apply(u, z_plain);
        REQUIRE(z == z_plain);
        sparse::residual(a, u, z, reference);
        CHECK(relative_difference(s, reference) < 1e-10);
        solver::cg_params cp;
        cp.stopping.tolerance = 1e-10;
        std::vector<double> x_fused(u.size(), 0.0), x_spmv(u.size(), 0.0);
        const auto fused = solver::conjugate_gradient(a, sys.rhs, x_fused, m, cp);
        cp.fused_product = false;
        const auto spmv = solver::conjugate_gradient(a, sys.rhs, x_spmv, m, cp);
        INFO(fused.iterations << " / " << spmv.iterations << " iterations");
        REQUIRE(fused.converged());
        REQUIRE(spmv.converged());
        CHECK(std::abs(fused.iterations - spmv.iterations) <= 1);
        CHECK(fused.relative_residual < 1e-10);
        CHECK(relative_difference(x_fused, exact) < 1e-8);
    };
    check(aml::hierarchy<double>(a), {aml::cycle_type::V, 1, 1, true}, "gs, backward post-sweep");
    check(aml::hierarchy<double, std::int32_t, aml::with_smoother<smoother::symmetric_gauss_seidel>>(a),
          {aml::cycle_type::V, 2, 2}, "sgs");
    using hybrid_hierarchy = aml::hierarchy<double, std::int32_t, aml::with_smoother<smoother::hybrid_gauss_seidel>>;
    hybrid_hierarchy::params scattering;
    scattering.smoother.symmetric_matrix = true;
    aml::hierarchy<double>::params gs_scattering;
    gs_scattering.smoother.symmetric_matrix = true;
    check(aml::hierarchy<double>(a, gs_scattering), {aml::cycle_type::V, 1, 1, true},
          "gs, backward post-sweep, residual scattered");
    for (int threads : {1, 2}) {
        omp_set_num_threads(threads);
        INFO(threads << " thread(s)");
        check(hybrid_hierarchy(a), {aml::cycle_type::V, 1, 1, true}, "hybrid gs, backward post-sweep");
        check(hybrid_hierarchy(a, scattering), {aml::cycle_type::V, 1, 1, true},
              "hybrid gs, backward post-sweep, residual scattered");
    }
    // no post-sweep: no fused residual, and CG falls back to its SpMV
    const aml::hierarchy<double> h(a);
    CHECK_FALSE(solver::aml_preconditioner<aml::hierarchy<double>>{h, {aml::cycle_type::V, 2, 0}}.gives_residual());
}

TEST_CASE("backward post-smoothing with a smoother that has no backward sweep is refused", "[aml][fast][errors]")
{
    const auto& sys = disordered_system();
    const aml::hierarchy<double, std::int32_t, aml::with_smoother<smoother::damped_jacobi>> h(sys.matrix);
    std::vector<double> x(sys.rhs.size(), 0.0);
    const aml::cycle_params c{aml::cycle_type::V, 1, 1, true};
    REQUIRE_THROWS_AS(h.cycle(c, sys.rhs, x), invalid_parameter);
    REQUIRE_THROWS_WITH(h.precondition(c, sys.rhs, x), Catch::Matchers::Contains("jacobi") &&
                                                           Catch::Matchers::Contains("no backward sweep"));
}

TEST_CASE("SpGEMM and the triple product equal the dense products, the same at 1 and 2 threads", "[sparse][spgemm]")
{
    // more rows than build_rows' one-thread limit (512), so two threads split them
    const auto a = random_sparse(700, 200, 7, 11), b = random_sparse(200, 250, 5, 12);
    const auto r = random_sparse(600, 700, 9, 13), p = random_sparse(200, 70, 4, 14);
    const Eigen::MatrixXd reference = dense(a) * dense(b);
    const Eigen::MatrixXd rap_reference = dense(r) * dense(a) * dense(p);
    auto sorted_rows = [](const matrix& m) {
        for (std::int32_t i = 0; i < m.rows(); ++i)
            for (auto k = m.row_ptr()[i] + 1; k < m.row_ptr()[i + 1]; ++k)
                if (!(m.col_idx()[k - 1] < m.col_idx()[k])) return false;
        return true;
    };
    thread_count_guard guard;
    std::vector<matrix> products;
    for (int threads : {1, 2}) {
        INFO(threads << " thread(s)");
        omp_set_num_threads(threads);
        const auto c = sparse::spgemm(a, b);
        CHECK((dense(c) - reference).cwiseAbs().maxCoeff() < 1e-13 * reference.cwiseAbs().maxCoeff());
        CHECK(sorted_rows(c));
        // R·A·P in one pass
        const auto rap = sparse::triple_product(r, a, p);
        CHECK((dense(rap) - rap_reference).cwiseAbs().maxCoeff() < 1e-13 * rap_reference.cwiseAbs().maxCoeff());
        CHECK(sorted_rows(rap));
        products.push_back(c);
        products.push_back(rap);
    }
    for (std::size_t k = 0; k < 2; ++k) {
        REQUIRE(products[k].row_ptr() == products[k + 2].row_ptr());
        REQUIRE(products[k].col_idx() == products[k + 2].col_idx());
        REQUIRE(products[k].values() == products[k + 2].values());
    }
    REQUIRE_THROWS_AS(sparse::spgemm(b, b), invalid_matrix);
    REQUIRE_THROWS_AS(sparse::triple_product(a, r, p), invalid_matrix);
    REQUIRE_THROWS_AS(sparse::triple_product(r, a, a), invalid_matrix);
}

TEST_CASE("the transpose equals the dense transpose, bit-identical at 1 and 2 threads", "[sparse][transpose]")
{
    // above the one-thread limit (65536 entries), with rows that straddle the threads' ranges
    const auto a = random_sparse(3000, 2000, 30, 21);
    REQUIRE(a.nonzeros() > 65536);
    thread_count_guard guard;
    std::vector<matrix> t;
    for (int threads : {1, 2}) {
        omp_set_num_threads(threads);
        t.push_back(sparse::transpose(a));
        INFO(threads << " thread(s)");
        CHECK((dense(t.back()) - dense(a).transpose()).cwiseAbs().maxCoeff() == 0.0);
        for (std::int32_t i = 0; i < t.back().rows(); ++i)
            for (auto k = t.back().row_ptr()[i] + 1; k < t.back().row_ptr()[i + 1]; ++k)
                REQUIRE(t.back().col_idx()[k - 1] < t.back().col_idx()[k]);
    }
    REQUIRE(t[0].row_ptr() == t[1].row_ptr());
    REQUIRE(t[0].col_idx() == t[1].col_idx());
    REQUIRE(t[0].values() == t[1].values());
    // the strength graph's Sᵀ is the same transpose of its pattern
    aml::strength_graph<std::int32_t> g;
    g.s_ptr = a.row_ptr();
    g.s = a.col_idx();
    g.s_ptr.resize(static_cast<std::size_t>(std::min(a.rows(), a.cols())) + 1); // square: the first 2000 rows
    g.s.resize(static_cast<std::size_t>(g.s_ptr.back()));
    omp_set_num_threads(2);
    g.build_transpose();
    const auto square = matrix::from_trusted(2000, 2000, std::vector<std::int64_t>(g.s_ptr), std::vector<std::int32_t>(g.s),
                                             std::vector<double>(g.s.size(), 1.0));
    const auto st = sparse::transpose(square);
    REQUIRE(g.st_ptr == st.row_ptr());
    REQUIRE(g.st == st.col_idx());
}

TEST_CASE("the Galerkin operator equals R A P computed densely", "[aml][spgemm]")
{
    const auto sys = brookshaw_system(16, 0.499999, scene::c1_polynomial<double>{});
    const aml::hierarchy<double> h(sys.matrix);
    REQUIRE(h.levels() >= 2);
    const Eigen::MatrixXd p = dense(h.prolongation(0));
    const Eigen::MatrixXd rap = p.transpose() * dense(sys.matrix) * p;
    CHECK((dense(h.level_matrix(1)) - rap).cwiseAbs().maxCoeff() < 1e-13 * rap.cwiseAbs().maxCoeff());
}

TEST_CASE("PMaxElmts truncation keeps the largest weights and the row sum", "[aml][interpolation]")
{
    std::vector<std::pair<std::int32_t, double>> row{{0, 0.1}, {1, 0.3}, {2, -0.05}, {3, 0.3}, {4, 0.2}, {5, 0.15}};
    double sum = 0.0;
    for (const auto& e : row) sum += e.second;
    auto t = row;
    aml::detail::truncate_row(t, 0.0, 3);
    std::sort(t.begin(), t.end());
    REQUIRE(t.size() == 3);
    CHECK(t[0].first == 1);
    CHECK(t[1].first == 3);
    CHECK(t[2].first == 4);
    double kept = 0.0;
    for (const auto& e : t) kept += e.second;
    CHECK(kept == Approx(sum).epsilon(1e-15));
    CHECK(t[0].second / t[2].second == Approx(0.3 / 0.2)); // rescaled by one factor
    // a tie at the cut is broken by column, whatever the input order
    std::vector<std::pair<std::int32_t, double>> tie{{7, 0.3}, {2, 0.3}, {5, 0.3}};
    aml::detail::truncate_row(tie, 0.0, 2);
    std::sort(tie.begin(), tie.end());
    CHECK(tie[0].first == 2);
    CHECK(tie[1].first == 5);
    // inside a hierarchy: no row of P longer than the limit
    const auto& sys = disordered_system();
    struct policies : aml::paper_policies {
        using interpolation = aml::extended_i_interpolation;
    };
    aml::hierarchy<double, std::int32_t, policies>::params prm;
    prm.interpolation.max_elements = 4;
    const aml::hierarchy<double, std::int32_t, policies> h(sys.matrix, prm);
    for (std::size_t l = 0; l + 1 < h.levels(); ++l) {
        const auto& p = h.prolongation(l);
        for (std::int32_t i = 0; i < p.rows(); ++i) REQUIRE(p.row_ptr()[i + 1] - p.row_ptr()[i] <= 4);
    }
    prm.interpolation.max_elements = -1;
    using hierarchy_t = aml::hierarchy<double, std::int32_t, policies>;
    REQUIRE_THROWS_WITH(hierarchy_t(sys.matrix, prm), Catch::Matchers::Contains("max_elements = -1"));
}

TEST_CASE("the setup phases are timed and add up to at most the setup time", "[aml]")
{
    const auto& sys = disordered_system();
    const aml::hierarchy<double> h(sys.matrix);
    const auto& ph = h.report().phases;
    for (double s : {ph.strength, ph.split, ph.interpolation, ph.galerkin, ph.smoother, ph.coarse}) CHECK(s >= 0.0);
    CHECK(ph.galerkin > 0.0);
    CHECK(ph.strength + ph.split + ph.interpolation + ph.galerkin + ph.smoother + ph.coarse <= h.report().seconds);
}

TEST_CASE("the K-cycle reproduces the direct solve, beats the V-cycle's factor and refuses to precondition",
          "[aml][kcycle]")
{
    for (double eta : {0.0, 0.499999})
        for (int np : {64, 128}) {
            const auto sys = brookshaw_system(np, eta, scene::c2_trigonometric<double>{});
            const auto exact = direct_solve(sys.matrix, sys.rhs);
            const aml::hierarchy<double> h(sys.matrix);
            REQUIRE(h.levels() >= 4); // enough levels for the Krylov steps to run on several
            auto solve = [&](aml::cycle_type type) {
                std::vector<double> x(sys.rhs.size(), 0.0);
                solver::aml_solve_params sp;
                sp.cycle.type = type;
                sp.stopping.tolerance = 1e-10;
                sp.stopping.criterion = solver::stopping_criterion::relative_residual;
                const auto rep = solver::aml_solve(h, sys.rhs, x, sp);
                return std::make_pair(rep, x);
            };
            const auto [v, xv] = solve(aml::cycle_type::V);
            const auto [k, xk] = solve(aml::cycle_type::K);
            INFO("eta " << eta << ", Np " << np << ": V " << v.iterations << " cycles, factor " << v.convergence_factor
                        << "; K " << k.iterations << ", factor " << k.convergence_factor);
            REQUIRE(k.converged());
            CHECK(relative_difference(xk, exact) < 1e-8);
            CHECK(k.convergence_factor < v.convergence_factor);
            CHECK(k.convergence_factor <= (eta == 0.0 ? 0.15 : 0.40)); // the targets
        }
    const auto& sys = disordered_system();
    const aml::hierarchy<double> h(sys.matrix);
    std::vector<double> z;
    aml::cycle_params c;
    c.type = aml::cycle_type::K;
    REQUIRE_THROWS_WITH(h.precondition(c, sys.rhs, z), Catch::Matchers::Contains("cycle K is not a fixed linear"));
    c.k_cycle_threshold = 1.0;
    std::vector<double> x(sys.rhs.size(), 0.0);
    REQUIRE_THROWS_WITH(h.cycle(c, sys.rhs, x), Catch::Matchers::Contains("k_cycle_threshold = 1"));
}
