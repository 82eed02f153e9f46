// Three dimensions: the lattice on the unit cube with its 343 sensors, disorder in a ball,
// the cell list against brute force, the 93-point Brookshaw rows, the least-squares operator's
// exactness on quadratics, the C1-3D / C2-3D scenes, and AML against a direct solve.

#include <catch2/catch.hpp>

#include <cmath>
#include <set>
#include <utility>

#include <sphaml/sphaml.hpp>

#include "test_support.hpp"

using namespace sphaml;

namespace {

sph::particle_set<double, 3> cube(std::int64_t np, double eta, std::uint64_t seed = 1)
{
    auto p = sph::make_uniform_lattice<double, 3>(np);
    sph::apply_canonical_disorder(p, {eta, seed});
    return p;
}

using brookshaw_3d = sph::brookshaw_laplacian<sph::quintic_spline<double, 3>>;
using lsq_3d = sph::least_squares_laplacian<sph::quintic_spline<double, 3>>;

/// ∇²Ψ by central differences of step d (error O(d²) times Ψ's fourth derivatives).
template <class Scene>
double laplacian_fd(const Scene& s, double x, double y, double z, double d)
{
    return (s.exact({x + d, y, z}) + s.exact({x - d, y, z}) + s.exact({x, y + d, z}) + s.exact({x, y - d, z}) +
            s.exact({x, y, z + d}) + s.exact({x, y, z - d}) - 6.0 * s.exact({x, y, z})) /
           (d * d);
}

} // namespace

TEST_CASE("3D lattice: (Np+1)^3 particles, x fastest, boundary on the six faces", "[3d][particles]")
{
    const auto p = sph::make_uniform_lattice<double, 3>(8);
    REQUIRE(p.size() == 729);
    CHECK(p.count_boundary() == 729 - 343);
    CHECK(p.spacing() == 0.125);
    const std::size_t q = (3 * 9 + 2) * 9 + 5; // (i, j, k) = (5, 2, 3)
    CHECK(p.x()[q] == 0.625);
    CHECK(p.y()[q] == 0.25);
    CHECK(p.z()[q] == 0.375);
    CHECK_FALSE(p.is_boundary(q));
    CHECK(p.is_boundary((8 * 9 + 4) * 9 + 4)); // k = 8 (top face), x and y inside
    CHECK(p.is_boundary((4 * 9 + 0) * 9 + 4)); // j = 0
}

TEST_CASE("3D sensors: the 7^3 = 343 interior particles of the 8^3 level, bit-identical at every Np and under disorder",
          "[3d][particles]")
{
    const auto coarse = sph::make_uniform_lattice<double, 3>(8);
    const auto s8 = coarse.sensors();
    REQUIRE(s8.size() == 343);
    const std::size_t centre = s8[171]; // the middle of 7³ in x-fastest order: (3, 3, 3) → (1/2, 1/2, 1/2)
    CHECK(coarse.x()[centre] == 0.5);
    CHECK(coarse.y()[centre] == 0.5);
    CHECK(coarse.z()[centre] == 0.5);
    for (std::int64_t np : {16, 24, 32}) {
        const auto fine = cube(np, 0.499999, 5);
        const auto s = fine.sensors();
        REQUIRE(s.size() == 343);
        for (std::size_t k = 0; k < s.size(); ++k)
            for (int a = 0; a < 3; ++a) CHECK(fine.coordinate(a)[s[k]] == coarse.coordinate(a)[s8[k]]);
    }
}

TEST_CASE("3D disorder: every free particle inside its ball of radius eta*dx, boundary and sensors fixed, uniform by volume, "
          "the same at any thread count",
          "[3d][particles]")
{
    const std::int64_t np = 16;
    const auto ref = sph::make_uniform_lattice<double, 3>(np);
    const double eta = 0.499999, radius = eta * ref.spacing();
    auto p = ref;
    {
        test_support::thread_count_guard g;
        omp_set_num_threads(1);
        sph::apply_canonical_disorder(p, {eta, 3});
    }
    auto p2 = ref;
    {
        test_support::thread_count_guard g;
        omp_set_num_threads(2);
        sph::apply_canonical_disorder(p2, {eta, 3});
    }
    std::size_t moved = 0, inner_half = 0, upper = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        for (int a = 0; a < 3; ++a) REQUIRE(p.coordinate(a)[i] == p2.coordinate(a)[i]);
        const double dx = p.x()[i] - ref.x()[i], dy = p.y()[i] - ref.y()[i], dz = p.z()[i] - ref.z()[i];
        const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
        if (ref.is_boundary(i) || ref.is_sensor(i)) {
            CHECK(r == 0.0);
            continue;
        }
        REQUIRE(r <= radius * (1 + 1e-12));
        ++moved;
        // Uniform by volume: P(r < R/2) = 1/8 and P(dz > 0) = 1/2.
        if (r < radius / 2) ++inner_half;
        if (dz > 0) ++upper;
    }
    REQUIRE(moved == 15 * 15 * 15 - 343);
    const double f = static_cast<double>(inner_half) / static_cast<double>(moved);
    const double sd = std::sqrt(0.125 * 0.875 / static_cast<double>(moved));
    CHECK(std::abs(f - 0.125) < 5 * sd);
    CHECK(std::abs(static_cast<double>(upper) / static_cast<double>(moved) - 0.5) < 5 * std::sqrt(0.25 / static_cast<double>(moved)));
}

TEST_CASE("3D cell list equals brute force on disordered particles", "[3d][neighbours]")
{
    const auto p = cube(10, 0.499999, 9); // 1331 particles
    for (double kappa : {1.0, 1.5}) {
        const double radius = 3.0 * kappa * p.spacing();
        std::set<std::pair<std::size_t, std::size_t>> brute, found;
        for (std::size_t i = 0; i < p.size(); ++i)
            for (std::size_t j = 0; j < p.size(); ++j) {
                const double dx = p.x()[i] - p.x()[j], dy = p.y()[i] - p.y()[j], dz = p.z()[i] - p.z()[j];
                if (i != j && dx * dx + dy * dy + dz * dz < radius * radius) brute.emplace(i, j);
            }
        const sph::cell_list<double, 3> cells(p.coordinates(), radius);
        for (std::size_t i = 0; i < p.size(); ++i)
            cells.for_each_neighbour(p.point(i), [&](std::size_t j, const sph::point<double, 3>& d, double r2) {
                CHECK(d[0] == p.x()[i] - p.x()[j]);
                CHECK(d[1] == p.y()[i] - p.y()[j]);
                CHECK(d[2] == p.z()[i] - p.z()[j]);
                CHECK(r2 < radius * radius);
                if (j != i) found.emplace(i, j);
            });
        CHECK(found == brute);
        CHECK(brute.size() > 40 * p.size()); // a real test: ~90 neighbours inside, fewer at the faces
    }
}

TEST_CASE("3D Brookshaw at kappa = 1: interior rows of 93 entries, symmetric, positive diagonal, zero interior row sums",
          "[3d][assembly]")
{
    for (double eta : {0.0, 0.499999}) {
        const auto p = cube(8, eta);
        const scene::c1_polynomial<double, 3> c1;
        const auto sys = sph::assemble_poisson(p, c1, brookshaw_3d{});
        const auto& a = sys.matrix;
        REQUIRE(a.rows() == 343);
        const auto e = test_support::to_eigen(a);
        const Eigen::SparseMatrix<double> at = e.transpose();
        CHECK((e - at).norm() <= 1e-14 * e.norm());
        if (eta == 0.0) {
            // The centre (4, 4, 4): all 93 lattice points with i² + j² + k² < 9 are free.
            const auto k = sys.unknown_of_particle[(4 * 9 + 4) * 9 + 4];
            CHECK(a.row_ptr()[k + 1] - a.row_ptr()[k] == 93);
        }
        for (std::int32_t i = 0; i < a.rows(); ++i) {
            double sum = 0.0, diag = 0.0;
            bool touches_boundary = false;
            for (auto q = a.row_ptr()[i]; q < a.row_ptr()[i + 1]; ++q) {
                sum += a.values()[q];
                if (a.col_idx()[q] == i) diag = a.values()[q];
                else CHECK(a.values()[q] < 0.0);
            }
            CHECK(diag > 0.0);
            // A row whose support reaches no boundary particle sums to zero.
            const auto pi = sys.particle_of_unknown[static_cast<std::size_t>(i)];
            for (int ax = 0; ax < 3; ++ax) {
                const double c = p.coordinate(ax)[pi];
                touches_boundary = touches_boundary || c < 3.5 * p.spacing() || c > 1.0 - 3.5 * p.spacing();
            }
            if (!touches_boundary) CHECK(std::abs(sum) <= 1e-10 * diag);
        }
    }
}

TEST_CASE("3D least squares: exact for every quadratic on disordered particles", "[3d][lsq]")
{
    const auto p = cube(8, 0.499999, 4);
    // The ten monomials of degree <= 2 and a mixed quadratic, each with its constant Laplacian.
    struct quadratic {
        double c[10]; // 1, x, y, z, x², y², z², xy, xz, yz
    };
    const quadratic cases[] = {{{1, 0, 0, 0, 0, 0, 0, 0, 0, 0}}, {{0, 1, 0, 0, 0, 0, 0, 0, 0, 0}},
                               {{0, 0, 0, 1, 0, 0, 0, 0, 0, 0}}, {{0, 0, 0, 0, 1, 0, 0, 0, 0, 0}},
                               {{0, 0, 0, 0, 0, 0, 1, 0, 0, 0}}, {{0, 0, 0, 0, 0, 0, 0, 1, 0, 0}},
                               {{0, 0, 0, 0, 0, 0, 0, 0, 0, 1}}, {{0.3, -1, 2, 0.5, 1.5, -2, 0.7, 1.1, -0.4, 0.9}}};
    for (const auto& q : cases) {
        auto value = [&q](double x, double y, double z) {
            return q.c[0] + q.c[1] * x + q.c[2] * y + q.c[3] * z + q.c[4] * x * x + q.c[5] * y * y + q.c[6] * z * z +
                   q.c[7] * x * y + q.c[8] * x * z + q.c[9] * y * z;
        };
        const double lap = 2 * (q.c[4] + q.c[5] + q.c[6]);
        const scene::function_scene<double, 3> s(
            "quadratic", [lap](double, double, double) { return lap; }, value, value);
        const auto sys = sph::assemble_poisson(p, s, lsq_3d{});
        // ψ = q at the free particles must satisfy A ψ = b to round-off.
        std::vector<double> psi(sys.rhs.size()), ax;
        for (std::size_t k = 0; k < psi.size(); ++k) psi[k] = scene::exact_at(s, p.point(sys.particle_of_unknown[k]));
        sparse::spmv(sys.matrix, psi, ax);
        double worst = 0.0, scale = 0.0;
        for (std::size_t k = 0; k < psi.size(); ++k) {
            worst = std::max(worst, std::abs(ax[k] - sys.rhs[k]));
            scale = std::max(scale, std::abs(sys.matrix.values()[static_cast<std::size_t>(sys.matrix.diagonal()[k])]));
        }
        CHECK(worst <= 1e-9 * scale);
    }
}

TEST_CASE("C1-3D and C2-3D: the exact solutions satisfy their Poisson equations and vanish on the faces", "[3d][scene]")
{
    const scene::c1_polynomial<double, 3> c1;
    const scene::c2_trigonometric<double, 3> c2;
    for (double x : {0.13, 0.5, 0.71})
        for (double y : {0.29, 0.6})
            for (double z : {0.17, 0.5, 0.93}) {
                CHECK(laplacian_fd(c1, x, y, z, 1e-3) == Approx(c1.source({x, y, z})).margin(1e-6));
                CHECK(laplacian_fd(c2, x, y, z, 1e-3) == Approx(c2.source({x, y, z})).margin(1e-6));
            }
    for (double t : {0.0, 1.0}) {
        CHECK(c1.exact({t, 0.3, 0.4}) == 0.0);
        CHECK(c1.exact({0.3, t, 0.4}) == 0.0);
        CHECK(c1.exact({0.3, 0.4, t}) == 0.0);
        CHECK(c2.boundary_value({0.3, 0.4, t}) == 0.0);
        CHECK(std::abs(c2.exact({0.3, t, 0.4})) < 1e-16);
    }
    CHECK(c1.exact({0.5, 0.5, 0.5}) == Approx(-0.1875 * 0.1875 * 0.1875));
    CHECK(c2.exact({0.5, 0.5, 0.5}) == Approx(-1.0 / (3.0 * M_PI * M_PI)));
}

TEST_CASE("3D AML solve equals a direct solve, both operators, uniform and disordered", "[3d][aml]")
{
    for (double eta : {0.0, 0.499999}) {
        const auto p = cube(10, eta, 2);
        const scene::c2_trigonometric<double, 3> c2;
        SECTION("Brookshaw, AML-CG")
        {
            const auto sys = sph::assemble_poisson(p, c2, brookshaw_3d{});
            const auto ref = test_support::direct_solve(sys.matrix, sys.rhs);
            const aml::hierarchy<double> h(sys.matrix);
            REQUIRE(h.levels() >= 2);
            std::vector<double> x(sys.rhs.size(), 0.0);
            solver::cg_params cp;
            cp.stopping.tolerance = 1e-12;
            const auto rep = solver::conjugate_gradient(sys.matrix, sys.rhs, x,
                                                        solver::aml_preconditioner<aml::hierarchy<double>>{h, {aml::cycle_type::V, 2, 2, true}}, cp);
            REQUIRE(rep.converged());
            CHECK(test_support::relative_difference(x, ref) < 1e-10);
            CHECK(rep.iterations <= 15);
        }
        SECTION("least squares, stand-alone AML cycles")
        {
            const auto sys = sph::assemble_poisson(p, c2, lsq_3d{});
            const auto ref = test_support::direct_solve(sys.matrix, sys.rhs);
            const aml::hierarchy<double> h(sys.matrix);
            std::vector<double> x(sys.rhs.size(), 0.0);
            const auto rep = test_support::aml_solve_to_residual(h, sys.rhs, x, 1e-12);
            REQUIRE(rep.converged());
            CHECK(test_support::relative_difference(x, ref) < 1e-9);
        }
    }
}

TEST_CASE("3D accuracy: least squares converges at second order, Brookshaw on uniform particles too", "[3d][accuracy]")
{
    const scene::c2_trigonometric<double, 3> c2;
    auto error_at = [&](std::int64_t np, double eta, bool lsq) {
        const auto p = cube(np, eta, 6);
        const auto sys = lsq ? sph::assemble_poisson(p, c2, lsq_3d{}) : sph::assemble_poisson(p, c2, brookshaw_3d{});
        const auto psi = test_support::direct_solve(sys.matrix, sys.rhs);
        return scene::measure_error(p, sys, c2, psi).linf;
    };
    const double lsq_order = std::log2(error_at(8, 0.499999, true) / error_at(16, 0.499999, true));
    CHECK(lsq_order > 1.7);
    const double brookshaw_order = std::log2(error_at(8, 0.0, false) / error_at(16, 0.0, false));
    CHECK(brookshaw_order > 1.5);
}

TEST_CASE("3D bad input raises named errors", "[3d][errors]")
{
    auto lattice = sph::make_uniform_lattice<double, 3>(4);
    CHECK_THROWS_WITH(sph::apply_canonical_disorder(lattice, {0.5, 1}),
                      Catch::Contains("eta = 0.5, expected 0 <= eta < 0.5"));
    CHECK_THROWS_AS((sph::make_uniform_lattice<double, 3>(1)), invalid_parameter);
    CHECK_THROWS_WITH((sph::make_uniform_lattice<double, 3, std::int32_t>(2000)),
                      Catch::Contains("gives (np+1)^3 particles"));
    // Coordinates that do not match the dimension.
    const std::vector<double> c{0.0, 0.5, 1.0};
    CHECK_THROWS_WITH((sph::particle_set<double, 3>(std::vector<std::vector<double>>{c, c}, {true, false, true}, 0.5)),
                      Catch::Contains("2 coordinate arrays given to a 3D particle set, expected 3"));
    CHECK_THROWS_WITH((sph::particle_set<double, 3>(c, c, std::vector<double>{0.0, 1.0}, {true, false, true}, 0.5)),
                      Catch::Contains("sizes differ (x 3, y 3, z 2"));
    CHECK_THROWS_WITH((sph::particle_set<double, 3>(c, c, std::vector<double>{0.0, NAN, 1.0}, {true, false, true}, 0.5)),
                      Catch::Contains("has coordinates (0.5, 0.5, nan)"));
    // An empty neighbourhood: a free particle far from all others.
    const sph::particle_set<double, 3> lonely(std::vector<double>{0.0, 0.1, 5.0}, std::vector<double>{0.0, 0.0, 5.0},
                                              std::vector<double>{0.0, 0.0, 5.0}, {true, true, false}, 0.1);
    const scene::c1_polynomial<double, 3> c1;
    CHECK_THROWS_WITH(sph::assemble_poisson(lonely, c1, brookshaw_3d{}),
                      Catch::Contains("particle 2 at (5, 5, 5) has no neighbour within"));
    // Too few neighbours for the nine-unknown fit.
    const sph::particle_set<double, 3> thin(std::vector<double>{0.0, 0.1, 0.2}, std::vector<double>{0.0, 0.0, 0.0},
                                            std::vector<double>{0.0, 0.0, 0.0}, {true, false, true}, 0.1);
    CHECK_THROWS_AS(sph::assemble_poisson(thin, c1, lsq_3d{}), invalid_particles);
}
