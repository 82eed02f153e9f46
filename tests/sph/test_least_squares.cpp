// The least-squares Laplacian: exact for every quadratic on disordered particles, second
// order on a manufactured solution, and a clear error when a fit is impossible.

#include <catch2/catch.hpp>

#include <cmath>

#include "test_support.hpp"

using namespace sphaml;

TEST_CASE("least-squares Laplacian reproduces the Laplacian of every quadratic exactly", "[lsq]")
{
    // Psi = a + bx + cy + dx^2 + exy + fy^2, Laplacian 2d + 2f; A Psi = b must hold to round-off.
    const double cf[6][6] = {{1, 0, 0, 0, 0, 0}, {0, 1, 0, 0, 0, 0}, {0, 0, 1, 0, 0, 0},
                             {0, 0, 0, 1, 0, 0}, {0, 0, 0, 0, 1, 0}, {0.3, -1.2, 0.7, 2.5, -1.9, 0.8}};
    for (const double eta : {0.0, 0.25, 0.499999})
        for (const auto& q : cf) {
            auto psi = [q](double x, double y) {
                return q[0] + q[1] * x + q[2] * y + q[3] * x * x + q[4] * x * y + q[5] * y * y;
            };
            const double lap = 2 * q[3] + 2 * q[5];
            const scene::function_scene<double> s("quadratic", [lap](double, double) { return lap; }, psi, psi);
            const auto p = test_support::particles(20, eta, 7);
            const auto sys = sph::assemble_poisson(p, s, sph::least_squares_laplacian<>{});
            std::vector<double> exact(sys.unknowns()), r;
            for (std::size_t k = 0; k < exact.size(); ++k)
                exact[k] = psi(p.x()[sys.particle_of_unknown[k]], p.y()[sys.particle_of_unknown[k]]);
            sparse::residual(sys.matrix, sys.rhs, exact, r);
            double scale = 0.0;
            for (std::int32_t i = 0; i < sys.matrix.rows(); ++i) scale = std::max(scale, sys.matrix.diagonal_value(i));
            INFO("eta = " << eta);
            CHECK(sparse::norm2(r) <= 1e-11 * scale * std::sqrt(static_cast<double>(r.size())));
        }
}

TEST_CASE("least-squares Laplacian converges at second order on disordered particles", "[lsq][accuracy]")
{
    // Measured (C2, eta = 0.499999, seed 1): Linf 1.578e-4 (Np 32), 4.013e-5 (64), 1.001e-5 (128):
    // orders 1.98, 2.00; Brookshaw on the same particles at Np 128: 6.17e-3. The operator is exact for quadratics, so the first
    // neglected Taylor term is cubic: h^3 truncation error / h^2 scaling = second order.
    // 1.8 leaves room for the wobble of one random layout and fails on first order.
    std::vector<double> linf;
    for (const std::int64_t np : {32, 64, 128}) {
        const auto p = test_support::particles(np, 0.499999, 1);
        const scene::c2_trigonometric<double> c2;
        const auto sys = sph::assemble_poisson(p, c2, sph::least_squares_laplacian<>{});
        const auto x = test_support::direct_solve(sys.matrix, sys.rhs);
        linf.push_back(scene::measure_error(p, sys, c2, x).linf);
    }
    for (std::size_t k = 1; k < linf.size(); ++k) {
        INFO("Linf " << linf[k - 1] << " -> " << linf[k]);
        CHECK(std::log2(linf[k - 1] / linf[k]) > 1.8);
    }
    // ...and far below Brookshaw's stalled error on the same particles.
    const auto p = test_support::particles(128, 0.499999, 1);
    const scene::c2_trigonometric<double> c2;
    const auto b = sph::assemble_poisson(p, c2, sph::brookshaw_laplacian<>{});
    const double brookshaw = scene::measure_error(p, b, c2, test_support::direct_solve(b.matrix, b.rhs)).linf;
    CHECK(brookshaw > 100.0 * linf.back());
}

TEST_CASE("AML solves the non-symmetric least-squares system", "[lsq][aml]")
{
    const auto p = test_support::particles(64, 0.499999, 2);
    const scene::c1_polynomial<double> c1;
    const auto sys = sph::assemble_poisson(p, c1, sph::least_squares_laplacian<>{});
    const auto ref = test_support::direct_solve(sys.matrix, sys.rhs);
    const aml::hierarchy<double> h(sys.matrix);
    std::vector<double> x(sys.rhs.size(), 0.0);
    const auto rep = test_support::aml_solve_to_residual(h, sys.rhs, x, 1e-10);
    CHECK(rep.status == solver::solve_status::converged);
    CHECK(test_support::relative_difference(x, ref) < 1e-7);
}

TEST_CASE("a particle with too few neighbours for a quadratic fit raises the documented error", "[lsq][errors]")
{
    using Catch::Matchers::Contains;
    // Free particle 3 sees only three collinear boundary particles on the x axis.
    const std::vector<double> x{0.0, 0.1, 0.2, 0.1}, y{0.0, 0.0, 0.0, 0.05};
    const sph::particle_set<double> p(x, y, {true, true, true, false}, 0.1);
    CHECK_THROWS_WITH(sph::assemble_poisson(p, scene::c1_polynomial<double>{}, sph::least_squares_laplacian<>{}),
                      Contains("particle 3") && Contains("singular"));
    CHECK_THROWS_AS(sph::least_squares_laplacian<>({0.0, 1e-10}), invalid_parameter);
}

TEST_CASE("AML-preconditioned GMRES and BiCGStab equal a direct solve on least-squares matrices", "[lsq][krylov]")
{
    for (const double eta : {0.0, 0.499999}) {
        const auto p = test_support::particles(64, eta, 3);
        const scene::c2_trigonometric<double> c2;
        const auto sys = sph::assemble_poisson(p, c2, sph::least_squares_laplacian<>{});
        const auto ref = test_support::direct_solve(sys.matrix, sys.rhs);
        const aml::hierarchy<double> h(sys.matrix);
        const solver::aml_preconditioner<aml::hierarchy<double>> m{h, {}};
        solver::gmres_params gp;
        gp.stopping.tolerance = 1e-10;
        gp.restart = 10; // force restarts
        std::vector<double> x(sys.rhs.size(), 0.0);
        const auto rg = solver::gmres(sys.matrix, sys.rhs, x, m, gp);
        INFO("eta = " << eta << ", GMRES " << rg.iterations << " iterations");
        CHECK(rg.status == solver::solve_status::converged);
        CHECK(rg.relative_residual < 1e-9); // right preconditioning: the monitored residual is the true one
        CHECK(test_support::relative_difference(x, ref) < 1e-7);
        solver::bicgstab_params bp;
        bp.stopping.tolerance = 1e-10;
        std::vector<double> y(sys.rhs.size(), 0.0);
        const auto rb = solver::bicgstab(sys.matrix, sys.rhs, y, m, bp);
        CHECK(rb.status == solver::solve_status::converged);
        CHECK(test_support::relative_difference(y, ref) < 1e-7);
    }
}

TEST_CASE("flexible GMRES with the K-cycle equals a direct solve on least-squares matrices", "[lsq][krylov][kcycle]")
{
    for (const double eta : {0.0, 0.499999}) {
        const auto p = test_support::particles(64, eta, 3);
        const scene::c2_trigonometric<double> c2;
        const auto sys = sph::assemble_poisson(p, c2, sph::least_squares_laplacian<>{});
        const auto ref = test_support::direct_solve(sys.matrix, sys.rhs);
        const aml::hierarchy<double> h(sys.matrix);
        REQUIRE(h.levels() >= 4); // the K-cycle's Krylov steps run on several coarse levels
        aml::cycle_params k;
        k.type = aml::cycle_type::K;
        solver::gmres_params gp;
        gp.stopping.tolerance = 1e-10;
        std::vector<double> x(sys.rhs.size(), 0.0);
        const auto rk = solver::gmres(sys.matrix, sys.rhs, x, solver::flexible_aml_preconditioner<aml::hierarchy<double>>{h, k}, gp);
        std::vector<double> y(sys.rhs.size(), 0.0);
        const auto rv = solver::gmres(sys.matrix, sys.rhs, y, solver::aml_preconditioner<aml::hierarchy<double>>{h, {}}, gp);
        INFO("eta = " << eta << ": K-cycle FGMRES " << rk.iterations << ", V-cycle GMRES " << rv.iterations);
        CHECK(rk.status == solver::solve_status::converged);
        CHECK(rk.relative_residual < 1e-9);
        CHECK(test_support::relative_difference(x, ref) < 1e-7);
        CHECK(rk.iterations <= rv.iterations); // the K-cycle is at least as strong as the V-cycle it wraps
        // The fixed-operator entry point keeps refusing it (CG's preconditioner).
        std::vector<double> z;
        CHECK_THROWS_AS(h.precondition(k, sys.rhs, z), invalid_parameter);
    }
}

TEST_CASE("CG refuses a non-symmetric matrix with the documented error", "[lsq][errors]")
{
    using Catch::Matchers::Contains;
    const auto p = test_support::particles(16, 0.3, 3);
    const auto sys = sph::assemble_poisson(p, scene::c1_polynomial<double>{}, sph::least_squares_laplacian<>{});
    std::vector<double> x(sys.rhs.size(), 0.0);
    CHECK_THROWS_WITH((void)solver::conjugate_gradient(sys.matrix, sys.rhs, x, solver::identity_preconditioner{}),
                      Contains("not symmetric") && Contains("GMRES"));
}
