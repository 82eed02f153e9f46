// Heat conduction with a conductivity k(x): the new scenes satisfy their own equation, the
// operators keep their invariants (symmetry, positive diagonal, exactness), a constant k
// assembles today's matrices bit for bit, and bad conductivities are refused by name.

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "test_support.hpp"

using namespace sphaml;

namespace {

template <std::size_t Dim, class Scene>
void check_equation(const Scene& s, bool avoid_interface)
{
    std::mt19937 gen(3);
    std::uniform_real_distribution<double> u(0.05, 0.95);
    for (int t = 0; t < 40; ++t) {
        std::array<double, Dim> x;
        for (auto& c : x) c = u(gen);
        if (avoid_interface && std::abs(x[0] - 0.5) < 0.01) continue;
        const double f = scene::source_at(s, x), fd = test_support::divergence_of_flux(s, x, 1e-4);
        INFO(s.name() << " at x = " << x[0] << ": f = " << f << ", finite differences " << fd);
        CHECK(std::abs(f - fd) <= 1e-5 * (1.0 + std::abs(f)));
    }
}

template <class Scene>
sph::linear_system<double, std::int32_t> assemble(const Scene& s, std::int64_t np, double eta, bool lsq,
                                                  sph::conductivity_treatment t)
{
    const auto p = test_support::particles(np, eta, 5);
    if (lsq) {
        sph::least_squares_laplacian<>::params prm;
        prm.conductivity = t;
        return sph::assemble_poisson(p, s, sph::least_squares_laplacian<>(prm));
    }
    sph::brookshaw_laplacian<>::params prm;
    prm.conductivity = t;
    return sph::assemble_poisson(p, s, sph::brookshaw_laplacian<>(prm));
}

} // namespace

TEST_CASE("heat scenes: the exact solution satisfies div(k grad Psi) = f", "[conductivity][scene]")
{
    check_equation<2>(scene::smooth_conductivity<double, 2>{}, false);
    check_equation<3>(scene::smooth_conductivity<double, 3>{}, false);
    for (const double k2 : {10.0, 1e3, 1e6}) {
        check_equation<2>(scene::two_materials<double, 2>(k2), true);
        check_equation<3>(scene::two_materials<double, 3>(k2), true);
    }
}

TEST_CASE("two materials: Psi and the normal flux k dPsi/dx are continuous at x = 1/2", "[conductivity][scene]")
{
    const double d = 1e-7;
    for (const double k2 : {10.0, 1e3, 1e6}) {
        const scene::two_materials<double, 2> s(k2);
        for (const double y : {0.2, 0.5, 0.8}) {
            const double left = s.exact({0.5 - d, y}), right = s.exact({0.5 + d, y});
            CHECK(std::abs(left - right) <= 1e-5);
            // one-sided differences, each inside its own material
            const double flux_left = 1.0 * (s.exact({0.5 - d, y}) - s.exact({0.5 - 2 * d, y})) / d;
            const double flux_right = k2 * (s.exact({0.5 + 2 * d, y}) - s.exact({0.5 + d, y})) / d;
            INFO("k2 = " << k2 << ", y = " << y);
            CHECK(flux_left == Approx(flux_right).epsilon(1e-5));
            CHECK(flux_left == Approx(-2.0 * M_PI * std::sin(M_PI * y)).epsilon(1e-5));
        }
    }
}

TEST_CASE("Brookshaw with a conductivity is symmetric with a positive diagonal", "[conductivity][brookshaw]")
{
    using sph::conductivity_treatment;
    for (const auto t : {conductivity_treatment::harmonic_mean, conductivity_treatment::arithmetic_mean,
                         conductivity_treatment::interface_series})
        for (const double eta : {0.0, 0.499999}) {
            const auto sys = assemble(scene::two_materials<double, 2>(1e6), 14, eta, false, t);
            const auto& a = sys.matrix;
            const Eigen::SparseMatrix<double> m = test_support::to_eigen(a);
            const Eigen::SparseMatrix<double> mt = m.transpose();
            INFO(sph::to_string(t) << ", eta = " << eta);
            CHECK((m - mt).norm() <= 1e-14 * m.norm());
            for (std::int32_t i = 0; i < a.rows(); ++i) CHECK(a.diagonal_value(i) > 0.0);
        }
    // A 3D smooth field too.
    auto p = sph::make_uniform_lattice<double, 3>(6);
    sph::apply_canonical_disorder(p, {0.499999, 2});
    const auto sys = sph::assemble_poisson(p, scene::smooth_conductivity<double, 3>{}, sph::brookshaw_laplacian<sph::quintic_spline<double, 3>>{});
    const Eigen::SparseMatrix<double> m = test_support::to_eigen(sys.matrix);
    const Eigen::SparseMatrix<double> mt = m.transpose();
    CHECK((m - mt).norm() <= 1e-14 * m.norm());
}

TEST_CASE("a constant conductivity of 1 assembles today's matrices bit for bit", "[conductivity]")
{
    using sph::conductivity_treatment;
    const scene::c1_polynomial<double> c1;
    const scene::function_scene<double> with_k(
        "C1 with k = 1", [c1](double x, double y) { return c1.source({x, y}); },
        [c1](double x, double y) { return c1.exact({x, y}); }, {}, [](double, double) { return 1.0; });
    REQUIRE(scene::uses_conductivity<double, 2>(with_k));
    for (const bool lsq : {false, true})
        for (const auto t : {conductivity_treatment::harmonic_mean, conductivity_treatment::arithmetic_mean,
                             conductivity_treatment::interface_series, conductivity_treatment::gradient_fit}) {
            if (!lsq && t == conductivity_treatment::gradient_fit) continue;
            const auto today = assemble(c1, 12, 0.499999, lsq, t);
            const auto conductive = assemble(with_k, 12, 0.499999, lsq, t);
            INFO((lsq ? "lsq2 " : "brookshaw ") << sph::to_string(t));
            CHECK(today.matrix.col_idx() == conductive.matrix.col_idx());
            CHECK(today.matrix.values() == conductive.matrix.values());
            CHECK(today.rhs == conductive.rhs);
        }
    // k = 3 everywhere: three times the matrix, to rounding.
    const scene::function_scene<double> three(
        "C1 with k = 3", [c1](double x, double y) { return 3.0 * c1.source({x, y}); },
        [c1](double x, double y) { return c1.exact({x, y}); }, {}, [](double, double) { return 3.0; });
    const auto a1 = assemble(c1, 12, 0.499999, true, conductivity_treatment::gradient_fit);
    const auto a3 = assemble(three, 12, 0.499999, true, conductivity_treatment::gradient_fit);
    for (std::size_t k = 0; k < a1.matrix.values().size(); ++k)
        CHECK(a3.matrix.values()[k] == Approx(3.0 * a1.matrix.values()[k]).epsilon(1e-14));
}

TEST_CASE("least-squares gradient fit is exact for quadratic Psi and linear k", "[conductivity][lsq]")
{
    // Psi = 0.3 + x − 0.7y + 1.5x² − 0.8xy + 0.6y², k = 2 + x + 0.5y:
    // f = k ∇²Psi + ∇k·∇Psi with ∇²Psi = 4.2, ∇Psi = (1 + 3x − 0.8y, −0.7 − 0.8x + 1.2y).
    auto psi = [](double x, double y) { return 0.3 + x - 0.7 * y + 1.5 * x * x - 0.8 * x * y + 0.6 * y * y; };
    auto k = [](double x, double y) { return 2.0 + x + 0.5 * y; };
    auto f = [k](double x, double y) {
        return k(x, y) * 4.2 + 1.0 * (1.0 + 3.0 * x - 0.8 * y) + 0.5 * (-0.7 - 0.8 * x + 1.2 * y);
    };
    const scene::function_scene<double> s("quadratic, linear k", f, psi, psi, k);
    for (const double eta : {0.0, 0.499999}) {
        const auto p = test_support::particles(16, eta, 9);
        sph::least_squares_laplacian<>::params prm;
        prm.conductivity = sph::conductivity_treatment::gradient_fit;
        const auto fit = sph::assemble_poisson(p, s, sph::least_squares_laplacian<>(prm));
        INFO("eta = " << eta);
        CHECK(test_support::scaled_residual(p, fit, s) <= 1e-12);
        // The harmonic mean is only consistent (first order in k's variation), not exact.
        prm.conductivity = sph::conductivity_treatment::harmonic_mean;
        const auto mean = sph::assemble_poisson(p, s, sph::least_squares_laplacian<>(prm));
        CHECK(test_support::scaled_residual(p, mean, s) > 1e-6);
    }
}

TEST_CASE("the interface series is exact for a flux-continuous piecewise-linear Psi", "[conductivity][lsq]")
{
    // k = 1 | k2 at x = 1/2 and Psi = (x − 1/2)/k(x): the flux k dPsi/dx = 1 on both sides, f = 0.
    const double k2 = 1e3;
    auto kf = [k2](double x, double) { return x < 0.5 ? 1.0 : k2; };
    auto psi = [kf](double x, double y) { return (x - 0.5) / kf(x, y); };
    const scene::function_scene<double> s("layered", [](double, double) { return 0.0; }, psi, psi, kf);
    for (const double eta : {0.0, 0.499999}) {
        const auto p = test_support::particles(16, eta, 11);
        sph::least_squares_laplacian<>::params prm;
        prm.conductivity = sph::conductivity_treatment::interface_series;
        const auto series = sph::assemble_poisson(p, s, sph::least_squares_laplacian<>(prm));
        INFO("eta = " << eta);
        CHECK(test_support::scaled_residual(p, series, s) <= 1e-10);
        // The node harmonic mean puts the interface midway between the particles: not exact.
        prm.conductivity = sph::conductivity_treatment::harmonic_mean;
        const auto mean = sph::assemble_poisson(p, s, sph::least_squares_laplacian<>(prm));
        CHECK(test_support::scaled_residual(p, mean, s) > 1e-6);
    }
}

TEST_CASE("least squares reaches second order on the heat scenes with disordered particles", "[conductivity][accuracy]")
{
    // Measured (eta = 0.499999, seed 5, direct solve) in the closing note's table; 1.8 fails
    // on first order (the node harmonic mean at the jump reaches 0.2-1.3 on the same particles).
    auto order = [](auto scene, sph::conductivity_treatment t) {
        double e[2];
        for (int m = 0; m < 2; ++m) {
            const auto p = test_support::particles(m == 0 ? 16 : 32, 0.499999, 5);
            sph::least_squares_laplacian<>::params prm;
            prm.conductivity = t;
            const auto sys = sph::assemble_poisson(p, scene, sph::least_squares_laplacian<>(prm));
            e[m] = scene::measure_error(p, sys, scene, test_support::direct_solve(sys.matrix, sys.rhs)).linf;
        }
        INFO(scene.name() << " " << sph::to_string(t) << ": Linf " << e[0] << " -> " << e[1]);
        return std::log2(e[0] / e[1]);
    };
    CHECK(order(scene::smooth_conductivity<double, 2>{}, sph::conductivity_treatment::gradient_fit) > 1.8);
    CHECK(order(scene::smooth_conductivity<double, 2>{}, sph::conductivity_treatment::harmonic_mean) > 1.8);
    CHECK(order(scene::two_materials<double, 2>(1e6), sph::conductivity_treatment::interface_series) > 1.8);
}

TEST_CASE("bad conductivities and treatments are refused by name", "[conductivity][errors]")
{
    auto zero_at_centre = [](double x, double y) { return std::abs(x - 0.5) < 1e-9 && std::abs(y - 0.5) < 1e-9 ? 0.0 : 1.0; };
    auto nan_k = [](double, double) { return std::nan(""); };
    auto one = [](double, double) { return 1.0; };
    const auto p = test_support::particles(8, 0.0);
    using Catch::Matchers::Contains;
    for (const auto& k : {std::function<double(double, double)>(zero_at_centre), std::function<double(double, double)>(nan_k)}) {
        const scene::function_scene<double> s("bad k", one, one, {}, k);
        CHECK_THROWS_AS(sph::assemble_poisson(p, s, sph::brookshaw_laplacian<>{}), invalid_particles);
        CHECK_THROWS_WITH(sph::assemble_poisson(p, s, sph::brookshaw_laplacian<>{}),
                          Contains("conductivity at particle") && Contains("expected a positive finite value"));
    }
    sph::brookshaw_laplacian<>::params prm;
    prm.conductivity = sph::conductivity_treatment::gradient_fit;
    CHECK_THROWS_AS(sph::brookshaw_laplacian<>(prm), invalid_parameter);
    CHECK_THROWS_WITH(sph::brookshaw_laplacian<>(prm), Contains("conductivity = fit"));
    CHECK_THROWS_AS(scene::two_materials<double>(-1.0), invalid_parameter);
    CHECK_THROWS_WITH(scene::two_materials<double>(-1.0), Contains("k2 = -1"));
    CHECK_THROWS_AS(sph::parse_conductivity_treatment("geometric"), invalid_parameter);
    CHECK_THROWS_WITH(sph::parse_conductivity_treatment("geometric"), Contains("'geometric'"));
}
