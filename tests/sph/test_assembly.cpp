// The Brookshaw matrix: Table 5, the 25 diagonals, M-matrix and symmetry properties,
// boundary terms, and the errors bad input raises.

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <set>

#include <omp.h>

#include "test_support.hpp"

using namespace sphaml;
using test_support::brookshaw_system;

TEST_CASE("Table 5: degree of sparsity of the uniform kappa = 1 matrices, 8x8 to 1024x1024", "[assembly][paper]")
{
    const std::vector<std::pair<std::int64_t, const char*>> table5 = {
        {8, "64.9729"},    {16, "90.5956"},  {32, "97.5960"},  {64, "99.3939"},
        {128, "99.8479"}, {256, "99.9619"}, {512, "99.9905"}, {1024, "99.9976"}};
    for (const auto& [np, expected] : table5) {
        const auto sys = brookshaw_system(np, 0.0, scene::c1_polynomial<double>{});
        const std::int64_t n = np - 1;
        REQUIRE(sys.unknowns() == n * n);
        // 5-point window per direction: n + 2(n-1) + 2(n-2) = 5n - 6 pairs, squared in 2D.
        CHECK(sys.matrix.nonzeros() == (5 * n - 6) * (5 * n - 6));
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.4f", sys.matrix.sparsity_percent());
        INFO("Np = " << np);
        CHECK(std::string(buf) == expected);
    }
}

TEST_CASE("kappa = 1 on the uniform lattice gives 25 diagonals", "[assembly][paper]")
{
    const std::int64_t np = 32, n = np - 1;
    const auto sys = brookshaw_system(np, 0.0, scene::c1_polynomial<double>{});
    std::set<std::int64_t> offsets;
    const auto& a = sys.matrix;
    for (std::int32_t i = 0; i < a.rows(); ++i)
        for (auto k = a.row_ptr()[i]; k < a.row_ptr()[i + 1]; ++k) offsets.insert(a.col_idx()[k] - i);
    CHECK(offsets.size() == 25);
    for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) CHECK(offsets.count(dy * n + dx) == 1);
}

TEST_CASE("Brookshaw matrix: symmetric, positive diagonal, non-positive off-diagonals, zero row sums inside",
          "[assembly]")
{
    for (double eta : {0.0, 0.25, 0.499999})
        for (double kappa : {1.0, 1.5}) {
            INFO("eta = " << eta << ", kappa = " << kappa);
            const auto p = test_support::particles(24, eta);
            const auto sys = sph::assemble_poisson(p, scene::c1_polynomial<double>{},
                                                   sph::brookshaw_laplacian<>({kappa, 0.0}));
            const auto& a = sys.matrix;
            const double radius = 3.0 * kappa * p.spacing();
            int boundary_rows = 0, interior_rows = 0;
            for (std::int32_t i = 0; i < a.rows(); ++i) {
                double row_sum = 0.0;
                const double aii = a.diagonal_value(i);
                CHECK(aii > 0.0);
                for (auto k = a.row_ptr()[i]; k < a.row_ptr()[i + 1]; ++k) {
                    const auto j = a.col_idx()[k];
                    row_sum += a.values()[k];
                    if (j != i) {
                        CHECK(a.values()[k] < 0.0);
                        CHECK(a.values()[k] == a.coeff(j, i)); // exactly symmetric: same r_ij both ways
                    }
                }
                // Row sum = Σ of the weights of the boundary neighbours, recomputed from the kernel.
                const std::size_t pi = sys.particle_of_unknown[i];
                const double h = kappa * p.spacing();
                double boundary_weights = 0.0;
                for (std::size_t q = 0; q < p.size(); ++q) {
                    const double r = std::hypot(p.x()[q] - p.x()[pi], p.y()[q] - p.y()[pi]);
                    if (p.is_boundary(q) && r < radius)
                        boundary_weights += -2.0 * p.spacing() * p.spacing() *
                                            sph::quintic_spline<double, 2>::dw_dq(r / h, h) / (h * r);
                }
                if (boundary_weights > 0.0) {
                    CHECK(row_sum > 0.0);
                    CHECK(row_sum == Approx(boundary_weights).epsilon(1e-9).margin(1e-13 * aii));
                    ++boundary_rows;
                } else {
                    CHECK(std::abs(row_sum) <= 1e-13 * aii);
                    ++interior_rows;
                }
            }
            CHECK(boundary_rows > 0);
            CHECK(interior_rows > 0);
        }
}

TEST_CASE("A psi - b equals f - L psi with L the brute-force Brookshaw sum over all particles", "[assembly]")
{
    // Checks the weights, the boundary terms moved into b and the sign convention (A = -L,
    // b = -f + boundary terms) against Eq. (11) evaluated directly over every particle pair.
    const auto field = [](double x, double y) { return 1 + 2 * x + 3 * y + x * y * y; };
    const auto source = [](double x, double) { return 2 * x; };
    const scene::function_scene<double> s("cubic", source, field, field);
    for (double eta : {0.0, 0.499999}) {
        const auto p = test_support::particles(16, eta);
        const auto sys = sph::assemble_poisson(p, s, sph::brookshaw_laplacian<>{});
        const double h = p.spacing(), V = h * h;
        std::vector<double> psi(sys.unknowns()), ax;
        for (std::size_t k = 0; k < psi.size(); ++k) {
            const auto q = sys.particle_of_unknown[k];
            psi[k] = field(p.x()[q], p.y()[q]);
        }
        sparse::spmv(sys.matrix, psi, ax);
        for (std::size_t k = 0; k < psi.size(); ++k) {
            const auto i = sys.particle_of_unknown[k];
            double lap = 0.0;
            for (std::size_t j = 0; j < p.size(); ++j) {
                const double r = std::hypot(p.x()[i] - p.x()[j], p.y()[i] - p.y()[j]);
                if (j == i || r >= 3 * h) continue;
                // Eq. (11): 2 V (psi_i - psi_j) x_ij . grad W / r^2, with x_ij . grad W = r dW/dr
                lap += 2 * V * (field(p.x()[i], p.y()[i]) - field(p.x()[j], p.y()[j])) *
                       (sph::quintic_spline<double, 2>::dw_dq(r / h, h) / h) * r / (r * r);
            }
            CHECK(ax[k] - sys.rhs[k] == Approx(source(p.x()[i], p.y()[i]) - lap).margin(1e-9));
        }
    }
}

TEST_CASE("assembly is independent of the thread count", "[assembly]")
{
    const auto p = test_support::particles(40, 0.499999);
    omp_set_num_threads(1);
    const auto a = sph::assemble_poisson(p, scene::c2_trigonometric<double>{}, sph::brookshaw_laplacian<>{});
    omp_set_num_threads(3);
    const auto b = sph::assemble_poisson(p, scene::c2_trigonometric<double>{}, sph::brookshaw_laplacian<>{});
    omp_set_num_threads(omp_get_num_procs());
    CHECK(a.matrix.values() == b.matrix.values());
    CHECK(a.matrix.col_idx() == b.matrix.col_idx());
    CHECK(a.rhs == b.rhs);
}

TEST_CASE("bad discretization input raises sphaml errors naming the value", "[assembly][errors]")
{
    using Catch::Matchers::Contains;
    const auto p = test_support::particles(8, 0.0);
    const scene::c1_polynomial<double> c1;
    CHECK_THROWS_WITH(sph::brookshaw_laplacian<>({0.0, 0.0}), Contains("kappa = 0"));
    CHECK_THROWS_AS(sph::brookshaw_laplacian<>({-1.0, 0.0}), invalid_parameter);
    CHECK_THROWS_AS(sph::brookshaw_laplacian<>({std::nan(""), 0.0}), invalid_parameter);
    CHECK_THROWS_AS(sph::brookshaw_laplacian<>({INFINITY, 0.0}), invalid_parameter);

    const scene::function_scene<double> nan_source(
        "nan", [](double x, double) { return x > 0.5 ? std::nan("") : 0.0; }, [](double, double) { return 0.0; });
    CHECK_THROWS_WITH(sph::assemble_poisson(p, nan_source, sph::brookshaw_laplacian<>{}),
                      Contains("source at particle") && Contains("nan"));
    const scene::function_scene<double> inf_boundary(
        "inf", [](double, double) { return 0.0; }, [](double, double) { return INFINITY; });
    CHECK_THROWS_AS(sph::assemble_poisson(p, inf_boundary, sph::brookshaw_laplacian<>{}), invalid_particles);

    // Coincident particles in a user layout.
    std::vector<double> x{0.0, 1.0, 0.5, 0.5}, y{0.0, 0.0, 0.5, 0.5};
    const sph::particle_set<double> coincident(x, y, {true, true, false, false}, 0.25);
    CHECK_THROWS_WITH(sph::assemble_poisson(coincident, c1, sph::brookshaw_laplacian<>{}), Contains("coincident"));

    // An isolated free particle far from every other.
    std::vector<double> xi{0.0, 0.1, 5.0}, yi{0.0, 0.0, 5.0};
    const sph::particle_set<double> isolated(xi, yi, {true, false, false}, 0.1);
    CHECK_THROWS_WITH(sph::assemble_poisson(isolated, c1, sph::brookshaw_laplacian<>{}),
                      Contains("particle 2") && Contains("isolated"));

    CHECK_THROWS_AS(sph::particle_set<double>({0.0, std::nan("")}, {0.0, 0.0}, {true, false}, 0.1), invalid_particles);
    CHECK_THROWS_AS(sph::particle_set<double>({0.0}, {0.0, 0.0}, {true}, 0.1), invalid_particles);
    CHECK_THROWS_AS(sph::particle_set<double>({0.0}, {0.0}, {true}, -0.1), invalid_parameter);
}

namespace {
// A scene of the form of earlier releases: unconstrained variadic members of the coordinates,
// which a point also seems to fit (a call with one array compiles up to the body).
struct coordinate_scene {
    template <class... C>
    double source(C... c) const { return 1.0 + (c + ...); }
    template <class... C>
    double boundary_value(C... c) const { return (c * ...); }
    bool has_exact() const { return false; }
    template <class... C>
    double exact(C...) const { return 0.0; }
    std::string name() const { return "coordinates"; }
};
} // namespace

TEST_CASE("scenes of points, of coordinates and function_scene callables of either assemble alike", "[assembly]")
{
    using point = sph::point<double, 2>;
    const auto p = test_support::particles(12, 0.3, 5);
    const coordinate_scene by_coordinates;
    const scene::function_scene<double> by_point("points", [](const point& x) { return 1.0 + (x[0] + x[1]); },
                                                 [](const point& x) { return x[0] * x[1]; });
    const scene::function_scene<double> by_lambda("lambdas", [](auto... c) { return 1.0 + (c + ...); },
                                                  [](double x, double y) { return x * y; });
    const auto a = sph::assemble_poisson(p, by_coordinates, sph::least_squares_laplacian<>{});
    for (const auto* s : {&by_point, &by_lambda}) {
        const auto b = sph::assemble_poisson(p, *s, sph::least_squares_laplacian<>{});
        INFO(s->name());
        CHECK(a.matrix.values() == b.matrix.values());
        CHECK(a.rhs == b.rhs);
        CHECK(a.boundary_values == b.boundary_values);
    }
    CHECK(scene::source_at(by_coordinates, point{0.25, 0.5}) == 1.75);
    CHECK(scene::boundary_value_at(by_point, point{0.25, 0.5}) == 0.125);
}
