// Single-level Gauss-Seidel and Gauss-Seidel-Silva: solutions against a direct solve,
// every way a solve can end, and the discretization error under refinement.

#include <catch2/catch.hpp>

#include <omp.h>

#include <cmath>

#include "test_support.hpp"

using namespace sphaml;
using test_support::brookshaw_system;
using test_support::direct_solve;
using test_support::relative_difference;

namespace {
solver::single_level_params residual_rule(double tol)
{
    solver::single_level_params p;
    p.stopping.criterion = solver::stopping_criterion::relative_residual;
    p.stopping.tolerance = tol;
    return p;
}
} // namespace

TEST_CASE("serial Gauss-Seidel equals a direct solve", "[single_level]")
{
    for (const double eta : {0.0, 0.499999})
        for (const std::int64_t np : {16, 32}) {
            INFO("eta = " << eta << ", Np = " << np);
            const auto sys = brookshaw_system(np, eta, scene::c1_polynomial<double>{});
            const auto ref = direct_solve(sys.matrix, sys.rhs);
            std::vector<double> x(sys.rhs.size(), 0.0);
            const auto rep = solver::single_level_solve<smoother::gauss_seidel>(sys.matrix, sys.rhs, x, residual_rule(1e-10));
            REQUIRE(rep.status == solver::solve_status::converged);
            CHECK(rep.relative_residual < 1e-10);
            CHECK(relative_difference(x, ref) < 1e-6);
            CHECK(rep.history.size() == static_cast<std::size_t>(rep.iterations));
        }
}

TEST_CASE("the paper's update rule (Eq. 21) stops at 1e-8 with a solution near the direct one", "[single_level][paper]")
{
    const auto sys = brookshaw_system(16, 0.0, scene::c2_trigonometric<double>{});
    const auto ref = direct_solve(sys.matrix, sys.rhs);
    std::vector<double> x(sys.rhs.size(), 0.0);
    const auto rep = solver::single_level_solve<smoother::gauss_seidel>(sys.matrix, sys.rhs, x);
    REQUIRE(rep.status == solver::solve_status::converged);
    CHECK(rep.final_measure < 1e-8);
    CHECK(rep.history.front() == 1.0); // L2^1 / L2^1 (Algorithm 2 normalises by the first update)
    // The update measure under-reports the error by about 1/(1 - rho): here rho ~ 0.97 per sweep.
    CHECK(relative_difference(x, ref) < 1e-6);
}

TEST_CASE("Eq. 22 (residual change) and the true residual both converge", "[single_level]")
{
    const auto sys = brookshaw_system(16, 0.3, scene::c1_polynomial<double>{});
    for (auto c : {solver::stopping_criterion::residual_change, solver::stopping_criterion::relative_residual}) {
        solver::single_level_params p;
        p.stopping.criterion = c;
        std::vector<double> x(sys.rhs.size(), 0.0);
        const auto rep = solver::single_level_solve<smoother::gauss_seidel>(sys.matrix, sys.rhs, x, p);
        CHECK(rep.status == solver::solve_status::converged);
        CHECK(rep.final_measure < 1e-8);
    }
}

TEST_CASE("parallel Gauss-Seidel-Silva converges to the direct solution at several thread counts", "[single_level][gss]")
{
    // G-S-S's iterates depend on timing, so the check is against the direct solve, never bit for bit.
    for (const double eta : {0.0, 0.499999}) {
        const auto sys = brookshaw_system(32, eta, scene::c2_trigonometric<double>{});
        const auto ref = direct_solve(sys.matrix, sys.rhs);
        for (int threads : {1, 2, 4}) {
            INFO("eta = " << eta << ", threads = " << threads);
            omp_set_num_threads(threads);
            std::vector<double> x(sys.rhs.size(), 0.0);
            const auto rep =
                solver::single_level_solve<smoother::gauss_seidel_silva>(sys.matrix, sys.rhs, x, residual_rule(1e-10));
            CHECK(rep.status == solver::solve_status::converged);
            CHECK(relative_difference(x, ref) < 1e-6);
        }
    }
    omp_set_num_threads(omp_get_num_procs());
}

TEST_CASE("a solve that hits the iteration limit says so, with its history", "[single_level][status]")
{
    const auto sys = brookshaw_system(16, 0.0, scene::c1_polynomial<double>{});
    solver::single_level_params p;
    p.stopping.max_iterations = 5;
    std::vector<double> x(sys.rhs.size(), 0.0);
    const auto rep = solver::single_level_solve<smoother::gauss_seidel>(sys.matrix, sys.rhs, x, p);
    CHECK(rep.status == solver::solve_status::max_iterations);
    CHECK(rep.iterations == 5);
    CHECK(rep.history.size() == 5);
    CHECK(rep.history[4] < rep.history[0]);
}

TEST_CASE("a diverging iteration stops as diverged and returns a finite iterate", "[single_level][status]")
{
    // Gauss-Seidel on [[1, 3], [3, 1]]: the iteration matrix has spectral radius 9.
    const auto a = sparse::from_dense<double, std::int32_t>(2, 2, {1, 3, 3, 1});
    std::vector<double> b{1, 1}, x{0, 0};
    const auto rep = solver::single_level_solve<smoother::gauss_seidel>(a, b, x);
    CHECK(rep.status == solver::solve_status::diverged);
    CHECK(rep.iterations < 20);
    CHECK(sparse::all_finite(x));
    CHECK_THAT(rep.message, Catch::Matchers::Contains("exceeds"));
}

TEST_CASE("a non-finite right-hand side stops as non_finite, never returning NaN", "[single_level][status]")
{
    const auto sys = brookshaw_system(8, 0.0, scene::c1_polynomial<double>{});
    auto b = sys.rhs;
    b[3] = std::nan("");
    std::vector<double> x(b.size(), 0.0);
    const auto rep = solver::single_level_solve<smoother::gauss_seidel>(sys.matrix, b, x);
    CHECK(rep.status == solver::solve_status::non_finite);
    CHECK(rep.iterations == 1);
    CHECK(sparse::all_finite(x));
}

TEST_CASE("an unreachable tolerance ends as stagnated once round-off stops progress", "[single_level][status]")
{
    const auto sys = brookshaw_system(8, 0.0, scene::c1_polynomial<double>{});
    solver::single_level_params p = residual_rule(1e-30);
    p.stopping.stagnation_window = 50;
    std::vector<double> x(sys.rhs.size(), 0.0);
    const auto rep = solver::single_level_solve<smoother::gauss_seidel>(sys.matrix, sys.rhs, x, p);
    CHECK(rep.status == solver::solve_status::stagnated);
    CHECK(rep.final_measure < 1e-13);
    CHECK(rep.iterations < 5000);
}

TEST_CASE("bad solver input raises sphaml errors", "[single_level][errors]")
{
    using Catch::Matchers::Contains;
    const auto sys = brookshaw_system(8, 0.0, scene::c1_polynomial<double>{});
    std::vector<double> x;
    solver::single_level_params p;
    p.stopping.tolerance = 0.0;
    CHECK_THROWS_WITH(solver::single_level_solve<smoother::gauss_seidel>(sys.matrix, sys.rhs, x, p),
                      Contains("tolerance = 0"));
    p = {};
    p.stopping.max_iterations = 0;
    CHECK_THROWS_AS(solver::single_level_solve<smoother::gauss_seidel>(sys.matrix, sys.rhs, x, p), invalid_parameter);
    std::vector<double> short_b(3, 1.0);
    CHECK_THROWS_AS(solver::single_level_solve<smoother::gauss_seidel>(sys.matrix, short_b, x), invalid_matrix);
}

TEST_CASE("discretization error falls under refinement on uniform particles", "[single_level][accuracy]")
{
    // Measured with the direct solve (the discretization, not the solver, is under test).
    for (int c = 0; c < 2; ++c) {
        std::vector<double> linf;
        for (const std::int64_t np : {16, 32, 64, 128}) {
            const auto p = test_support::particles(np, 0.0);
            const auto run = [&](const auto& scene) {
                const auto sys = sph::assemble_poisson(p, scene, sph::brookshaw_laplacian<>{});
                const auto x = direct_solve(sys.matrix, sys.rhs);
                return scene::measure_error(p, sys, scene, x).linf;
            };
            linf.push_back(c == 0 ? run(scene::c1_polynomial<double>{}) : run(scene::c2_trigonometric<double>{}));
        }
        for (std::size_t k = 1; k < linf.size(); ++k) {
            const double order = std::log2(linf[k - 1] / linf[k]);
            INFO("case C" << c + 1 << ", Np " << (16 << (k - 1)) << " -> " << (16 << k) << ": Linf " << linf[k - 1]
                          << " -> " << linf[k] << ", order " << order);
            // Measured: C1 orders 1.01, 0.98, 1.00; C2 1.40, 1.00, 1.00 (Np 16 -> 128). First order, not
            // the second order of the interior stencil, because the paper's truncated kernel support at
            // the Dirichlet boundary (no ghost particles) leaves the rows next to the boundary
            // inconsistent. 0.9 leaves room for the pre-asymptotic wobble and fails on any real loss.
            CHECK(order > 0.9);
        }
    }
}
