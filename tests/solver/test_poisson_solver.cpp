// The facade: which configuration `auto` picks on the bench matrices' kinds, that each answer
// is the direct solve's, that a second right-hand side reuses the hierarchy, that the callback
// sees every iteration, that the default tolerance leaves the iteration error below the
// discretization error, and that bad input ends in a named error or a failure status.

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "test_support.hpp"

using namespace sphaml;
using Catch::Matchers::Contains;
using solver::configuration;
using solver::solve_status;
using matrix = sparse::csr_matrix<double, std::int32_t>;

namespace {

double max_difference(const std::vector<double>& x, const std::vector<double>& y)
{
    double m = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) m = std::max(m, std::abs(x[i] - y[i]));
    return m;
}

double max_abs(const std::vector<double>& x)
{
    double m = 0.0;
    for (double v : x) m = std::max(m, std::abs(v));
    return m;
}

bool all_finite(const std::vector<double>& x)
{
    for (double v : x)
        if (!std::isfinite(v)) return false;
    return true;
}

template <class Laplacian>
sph::linear_system<double, std::int32_t> c1_system(std::int64_t np, double eta, const Laplacian& op)
{
    return sph::assemble_poisson(test_support::particles(np, eta), scene::c1_polynomial<double>{}, op);
}

} // namespace

TEST_CASE("auto picks the configuration the benchmarks measured best, and solves", "[poisson_solver]")
{
    struct expectation {
        const char* what;
        double eta;
        bool lsq2;
        configuration chosen;
    };
    const expectation cases[] = {{"uniform, Brookshaw", 0.0, false, configuration::lattice_cg},
                                 {"disordered, Brookshaw", 0.499999, false, configuration::fast_cg},
                                 {"uniform, least squares", 0.0, true, configuration::lattice_gmres},
                                 {"disordered, least squares", 0.499999, true, configuration::fast_gmres}};
    for (const auto& c : cases) {
        SECTION(c.what)
        {
            const auto sys = c.lsq2 ? c1_system(128, c.eta, sph::least_squares_laplacian<>{})
                                    : c1_system(128, c.eta, sph::brookshaw_laplacian<>{});
            const poisson_solver<double> s(sys.matrix);
            CHECK(s.chosen() == c.chosen);
            CHECK(s.traits().symmetric == !c.lsq2);
            CHECK(s.traits().positive_diagonal);
            std::vector<double> psi;
            const auto rep = s.solve(sys.rhs, psi);
            REQUIRE(rep.converged());
            CHECK(rep.configuration == solver::to_string(c.chosen));
            CHECK_THAT(rep.configuration_reason, Contains(c.lsq2 ? "not symmetric" : "symmetric"));
            CHECK(rep.relative_residual < s.options().tolerance);
            CHECK(s.setup().levels.size() > 2);
            const auto direct = test_support::direct_solve(sys.matrix, sys.rhs);
            CHECK(max_difference(psi, direct) < 1e-8 * max_abs(direct));
        }
    }
}

TEST_CASE("auto on 3D particles: the lattice rule holds for the 93-point rows", "[poisson_solver]")
{
    auto cube = sph::make_uniform_lattice<double, 3>(12);
    const scene::c1_polynomial<double, 3> c1;
    const auto uniform = sph::assemble_poisson(cube, c1, sph::brookshaw_laplacian<sph::quintic_spline<double, 3>>{});
    sph::apply_canonical_disorder(cube, {0.499999, 1});
    const auto disordered = sph::assemble_poisson(cube, c1, sph::brookshaw_laplacian<sph::quintic_spline<double, 3>>{});
    const poisson_solver<double> su(uniform.matrix), sd(disordered.matrix);
    CHECK(su.chosen() == configuration::lattice_cg);
    CHECK(sd.chosen() == configuration::fast_cg);
    std::vector<double> psi;
    REQUIRE(sd.solve(disordered.rhs, psi).converged());
    const auto direct = test_support::direct_solve(disordered.matrix, disordered.rhs);
    CHECK(max_difference(psi, direct) < 1e-8 * max_abs(direct));
}

TEST_CASE("a second right-hand side on the same solver is solved by the kept hierarchy", "[poisson_solver]")
{
    const auto sys = c1_system(64, 0.499999, sph::brookshaw_laplacian<>{});
    const poisson_solver<double> s(sys.matrix);
    const auto* levels_before = &s.setup().levels;
    std::vector<double> b2(sys.rhs.size());
    for (std::size_t i = 0; i < b2.size(); ++i) b2[i] = std::cos(0.01 * static_cast<double>(i));
    std::vector<double> psi1, psi2;
    const auto r1 = s.solve(sys.rhs, psi1);
    const auto r2 = s.solve(b2, psi2);
    REQUIRE(r1.converged());
    REQUIRE(r2.converged());
    CHECK(&s.setup().levels == levels_before);
    CHECK(r1.setup_seconds == r2.setup_seconds); // the constructor's one setup, reported by both
    const auto d1 = test_support::direct_solve(sys.matrix, sys.rhs);
    const auto d2 = test_support::direct_solve(sys.matrix, b2);
    CHECK(max_difference(psi1, d1) < 1e-8 * max_abs(d1));
    CHECK(max_difference(psi2, d2) < 1e-8 * max_abs(d2));
}

TEST_CASE("the callback is called once per iteration with the stopping measure", "[poisson_solver]")
{
    const auto sys = c1_system(64, 0.0, sph::least_squares_laplacian<>{});
    for (auto method : {configuration::automatic, configuration::fast_cg, configuration::paper}) {
        if (method == configuration::fast_cg) continue; // least squares: CG refuses it (tested below)
        poisson_solver_options opt;
        opt.method = method;
        std::vector<int> seen;
        std::vector<double> measures;
        opt.on_iteration = [&](int k, double m) {
            seen.push_back(k);
            measures.push_back(m);
        };
        const poisson_solver<double> s(sys.matrix, opt);
        std::vector<double> psi;
        const auto rep = s.solve(sys.rhs, psi);
        REQUIRE(rep.converged());
        REQUIRE(static_cast<int>(seen.size()) == rep.iterations);
        for (int k = 0; k < rep.iterations; ++k) CHECK(seen[static_cast<std::size_t>(k)] == k + 1);
        // The last entry may be amended to the true residual; the others are the history.
        for (int k = 0; k + 1 < rep.iterations; ++k)
            CHECK(measures[static_cast<std::size_t>(k)] == rep.history[static_cast<std::size_t>(k)]);
    }
}

TEST_CASE("the paper's configuration is one option away and is the paper's solver", "[poisson_solver]")
{
    const auto sys = c1_system(64, 0.499999, sph::brookshaw_laplacian<>{});
    poisson_solver_options opt;
    opt.method = configuration::paper;
    opt.tolerance = 1e-8;
    const poisson_solver<double> s(sys.matrix, opt);
    std::vector<double> psi;
    const auto rep = s.solve(sys.rhs, psi);
    REQUIRE(rep.converged());
    CHECK(rep.configuration == "paper");
    CHECK_THAT(rep.configuration_reason, Contains("asked for"));
    // The same cycles as the paper's solver run by hand: V(2,2), Eq. 21 at 1e-8.
    const aml::hierarchy<double> h(sys.matrix);
    std::vector<double> ref(sys.rhs.size(), 0.0);
    const auto by_hand = solver::aml_solve(h, sys.rhs, ref);
    CHECK(rep.iterations == by_hand.iterations);
    CHECK(max_difference(psi, ref) == 0.0);
}

TEST_CASE("the default tolerance leaves the iteration error below a tenth of the discretization error",
          "[poisson_solver]")
{
    // The hardest case of bench/reference/tolerance/ that a direct solve reaches quickly: the
    // harmonic Ψ = eˣ sin y, set by its Dirichlet values alone, with the second-order operator
    // on uniform particles at Np = 256 (discretization error 1.3e-8). There the paper's 1e-8 on
    // the relative residual leaves an iteration error 1.7 times the discretization error
    // (bench/reference/tolerance/), the default 1e-12 about 1e-4 times it.
    auto exact = [](double x, double y) { return std::exp(x) * std::sin(y); };
    const scene::function_scene<double> harmonic("H", [](double, double) { return 0.0; }, exact, exact);
    const auto particles = test_support::particles(256, 0.0);
    const auto sys = sph::assemble_poisson(particles, harmonic, sph::least_squares_laplacian<>{});
    const auto direct = test_support::direct_solve(sys.matrix, sys.rhs);
    const double discretization_error = scene::measure_error(particles, sys, harmonic, direct).linf;
    auto iteration_error = [&](double tolerance) {
        poisson_solver_options opt;
        if (tolerance > 0.0) opt.tolerance = tolerance;
        std::vector<double> psi;
        REQUIRE(solve(sys, psi, opt).converged());
        return max_difference(psi, direct);
    };
    const double at_default = iteration_error(0.0), at_1e8 = iteration_error(1e-8);
    INFO("discretization error " << discretization_error << ", iteration error at the default "
                                 << at_default << ", at 1e-8 " << at_1e8);
    CHECK(at_default < 0.1 * discretization_error);
    CHECK(at_1e8 > 0.1 * discretization_error); // the case does tell the tolerances apart
}

TEST_CASE("a tolerance below the attainable residual converges on the backward error, and only then",
          "[poisson_solver]")
{
    const auto sys = c1_system(64, 0.499999, sph::brookshaw_laplacian<>{});
    poisson_solver_options opt;
    opt.tolerance = 1e-17; // below what double arithmetic can reach on ‖b − Aψ‖/‖b‖
    const poisson_solver<double> s(sys.matrix, opt);
    std::vector<double> psi;
    const auto rep = s.solve(sys.rhs, psi);
    REQUIRE(rep.converged());
    CHECK_THAT(rep.message, Contains("attainable accuracy"));
    CHECK(rep.relative_residual > opt.tolerance);
    CHECK(s.backward_error(sys.rhs, psi) <= opt.backward_tolerance);
    const auto direct = test_support::direct_solve(sys.matrix, sys.rhs);
    CHECK(max_difference(psi, direct) < 1e-12 * max_abs(direct));

    opt.backward_tolerance = 0.0; // the residual rule alone: the same solve ends stagnated
    std::vector<double> psi2;
    const auto strict = poisson_solver<double>(sys.matrix, opt).solve(sys.rhs, psi2);
    CHECK(strict.status == solve_status::stagnated);
    CHECK_THAT(strict.message, Contains("attainable accuracy"));
}

TEST_CASE("poisson_solver rejects bad input with the solvers' named errors", "[poisson_solver][bad_input]")
{
    const auto sys = c1_system(16, 0.0, sph::brookshaw_laplacian<>{});
    poisson_solver_options opt;
    opt.tolerance = 0.0;
    CHECK_THROWS_AS(poisson_solver<double>(sys.matrix, opt), invalid_parameter);
    CHECK_THROWS_WITH(poisson_solver<double>(sys.matrix, opt), Contains("tolerance = 0"));
    opt = {};
    opt.max_iterations = 0;
    CHECK_THROWS_WITH(poisson_solver<double>(sys.matrix, opt), Contains("max_iterations = 0"));
    opt = {};
    opt.lattice_share = 1.5;
    CHECK_THROWS_WITH(poisson_solver<double>(sys.matrix, opt), Contains("lattice_share = 1.5"));
    opt = {};
    opt.backward_tolerance = -1.0;
    CHECK_THROWS_WITH(poisson_solver<double>(sys.matrix, opt), Contains("backward_tolerance = -1"));

    const matrix rectangular = sparse::from_dense<double, std::int32_t>(2, 3, {1, 0, 0, 0, 1, 0}, false);
    CHECK_THROWS_AS(poisson_solver<double>(rectangular), invalid_matrix);

    const poisson_solver<double> s(sys.matrix);
    std::vector<double> short_b(3, 1.0), psi;
    CHECK_THROWS_WITH(s.solve(short_b, psi), Contains("b has 3 entries"));

    const auto lsq = c1_system(16, 0.0, sph::least_squares_laplacian<>{});
    opt = {};
    opt.method = configuration::fast_cg;
    CHECK_THROWS_AS(poisson_solver<double>(lsq.matrix, opt), invalid_matrix);
    CHECK_THROWS_WITH(poisson_solver<double>(lsq.matrix, opt), Contains("needs a symmetric matrix"));
}

TEST_CASE("auto on a matrix no configuration solves reports the failure, never a NaN", "[poisson_solver][bad_input]")
{
    SECTION("a negative diagonal entry: breakdown, naming it")
    {
        const matrix a = sparse::from_dense<double, std::int32_t>(3, 3, {2, -1, 0, -1, -3, -1, 0, -1, 2});
        const poisson_solver<double> s(a);
        CHECK_FALSE(s.traits().positive_diagonal);
        std::vector<double> psi;
        const auto rep = s.solve({1.0, 1.0, 1.0}, psi);
        CHECK(rep.status == solve_status::breakdown);
        CHECK_THAT(rep.message, Contains("a(1, 1) = -3"));
        CHECK(all_finite(psi));
        CHECK(std::isfinite(rep.relative_residual));
    }
    SECTION("a singular non-symmetric matrix with an inconsistent right-hand side: GMRES ends without converging")
    {
        // Rows 0 and 1 are equal, b differs there: no x solves it.
        const matrix a = sparse::from_dense<double, std::int32_t>(
            4, 4, {2, -1, 0, 0, 2, -1, 0, 0, 0, -0.5, 2, -1, 0, 0, -0.5, 2});
        const poisson_solver<double> s(a);
        CHECK(s.chosen() == configuration::lattice_gmres); // one diagonal value on every row
        std::vector<double> psi;
        const auto rep = s.solve({1.0, 0.0, 1.0, 1.0}, psi);
        CHECK_FALSE(rep.converged());
        CHECK_FALSE(rep.message.empty());
        CHECK(all_finite(psi));
        CHECK(rep.relative_residual > 1e-3);
    }
}
