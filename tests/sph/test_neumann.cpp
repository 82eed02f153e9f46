// Neumann walls: the scenes' exact Ψ meets its equation and wall data, the least-squares
// wall row is exact for quadratics, Brookshaw's mirrored rows stay symmetric, the orders
// measured on disordered particles, and the singular and imbalanced problems refused by name.

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "test_support.hpp"

using namespace sphaml;

namespace {

// ∇²Ψ by central differences.
template <class Scene, std::size_t Dim>
double laplacian_fd(const Scene& s, std::array<double, Dim> x, double h)
{
    double sum = 0.0;
    for (std::size_t a = 0; a < Dim; ++a) {
        auto p = x, m = x;
        p[a] += h;
        m[a] -= h;
        sum += (scene::exact_at(s, p) - 2.0 * scene::exact_at(s, x) + scene::exact_at(s, m)) / (h * h);
    }
    return sum;
}

// ∂Ψ/∂n at a wall point by a one-sided second-order difference into the domain.
template <class Scene, std::size_t Dim>
double normal_derivative_fd(const Scene& s, std::array<double, Dim> x, const std::array<double, Dim>& n, double h)
{
    auto at = [&](double t) {
        auto p = x;
        for (std::size_t a = 0; a < Dim; ++a) p[a] -= t * n[a];
        return scene::exact_at(s, p);
    };
    return (3.0 * at(0.0) - 4.0 * at(h) + at(2.0 * h)) / (2.0 * h);
}

template <std::size_t Dim, class Scene>
void check_scene(const Scene& s)
{
    std::mt19937 gen(4);
    std::uniform_real_distribution<double> u(0.05, 0.95);
    for (int t = 0; t < 30; ++t) {
        std::array<double, Dim> x;
        for (auto& c : x) c = u(gen);
        INFO(s.name() << ": interior point " << t);
        CHECK(scene::source_at(s, x) == Approx(laplacian_fd(s, x, 1e-4)).epsilon(1e-5).margin(1e-5));
        // the same point moved onto the wall x = 0 and x = 1, with its outward normal
        for (const double side : {0.0, 1.0}) {
            auto w = x;
            w[0] = side;
            std::array<double, Dim> n{};
            n[0] = side == 0.0 ? -1.0 : 1.0;
            REQUIRE(s.is_neumann(w));
            CHECK(s.normal_flux(w, n) == Approx(normal_derivative_fd(s, w, n, 1e-5)).epsilon(1e-5).margin(1e-5));
        }
    }
}

// Ψ = q(x, y) quadratic, Neumann on x = 0 and x = 1 with g_N = ∇q·n, Dirichlet elsewhere.
struct quadratic_walls {
    static constexpr int dimension = 2;
    double q[6];
    double exact(double x, double y) const { return q[0] + q[1] * x + q[2] * y + q[3] * x * x + q[4] * x * y + q[5] * y * y; }
    double source(double, double) const { return 2.0 * q[3] + 2.0 * q[5]; }
    double boundary_value(double x, double y) const { return exact(x, y); }
    bool is_neumann(const std::array<double, 2>& x) const { return scene::detail::on_x_wall(x); }
    double normal_flux(const std::array<double, 2>& x, const std::array<double, 2>& n) const
    {
        return (q[1] + 2.0 * q[3] * x[0] + q[4] * x[1]) * n[0] + (q[2] + q[4] * x[0] + 2.0 * q[5] * x[1]) * n[1];
    }
    bool has_exact() const { return true; }
    std::string name() const { return "quadratic walls"; }
};

// The insulated box without its mean-zero request, and a box whose data do not balance.
struct singular_box : scene::insulated_box<double, 2> {
    bool mean_zero() const { return false; }
};
struct unbalanced_box : scene::insulated_box<double, 2> {
    double source(double, double) const { return 1.0; } // heat in, none out
};

template <class Scene>
double max_scaled_residual(const sph::particle_set<double>& p, const sph::linear_system<double, std::int32_t>& sys,
                           const Scene& s, bool wall_rows_only)
{
    std::vector<double> exact(sys.unknowns()), r;
    for (std::size_t k = 0; k < exact.size(); ++k) exact[k] = scene::exact_at(s, p.point(sys.particle_of_unknown[k]));
    sparse::residual(sys.matrix, sys.rhs, exact, r);
    double worst = 0.0, scale = 0.0;
    for (std::size_t k = 0; k < r.size(); ++k) {
        scale = std::max(scale, sys.matrix.diagonal_value(static_cast<std::int32_t>(k)));
        if (!wall_rows_only || p.is_boundary(sys.particle_of_unknown[k])) worst = std::max(worst, std::abs(r[k]));
    }
    return worst / scale;
}

} // namespace

TEST_CASE("Neumann scenes: Psi satisfies its equation and its wall data", "[neumann][scene]")
{
    check_scene<2>(scene::insulated_walls<double, 2>{});
    check_scene<3>(scene::insulated_walls<double, 3>{});
    check_scene<2>(scene::heated_wall<double, 2>{});
    check_scene<3>(scene::heated_wall<double, 3>{});
    check_scene<2>(scene::insulated_box<double, 2>{});
    // the heated wall's flux is not zero: heat enters through x = 1
    const scene::heated_wall<double, 2> h;
    CHECK(h.normal_flux({1.0, 0.5}, {1.0, 0.0}) == Approx(std::exp(1.0) * std::sin(0.5)));
    // the walls' edges keep Dirichlet values
    CHECK_FALSE(h.is_neumann({0.0, 0.0}));
    CHECK_FALSE(h.is_neumann({1.0, 1.0}));
}

TEST_CASE("least-squares Neumann row is exact for every quadratic", "[neumann][lsq]")
{
    const double cf[4][6] = {{0, 1, 0, 0, 0, 0}, {0, 0, 0, 1, 0, 0}, {0, 0, 0, 0, 1, 0}, {0.3, -1.2, 0.7, 2.5, -1.9, 0.8}};
    for (const double eta : {0.0, 0.499999})
        for (const auto& q : cf) {
            quadratic_walls s;
            std::copy(std::begin(q), std::end(q), s.q);
            const auto p = test_support::particles(14, eta, 3);
            const auto sys = sph::assemble_poisson(p, s, sph::least_squares_laplacian<>{});
            INFO("eta = " << eta);
            REQUIRE(sys.unknowns() == 13 * 15); // the 2 x 13 wall particles are unknowns too
            CHECK(max_scaled_residual(p, sys, s, false) <= 1e-11);
            for (std::int32_t k = 0; k < sys.matrix.rows(); ++k) CHECK(sys.matrix.diagonal_value(k) > 0.0);
        }
}

TEST_CASE("Brookshaw with mirrored particles at Neumann walls is symmetric with a positive diagonal",
          "[neumann][brookshaw]")
{
    for (const double eta : {0.0, 0.499999}) {
        const auto p = test_support::particles(14, eta, 3);
        auto check = [&](const auto& s) {
            const auto sys = sph::assemble_poisson(p, s, sph::brookshaw_laplacian<>{});
            const Eigen::SparseMatrix<double> m = test_support::to_eigen(sys.matrix);
            const Eigen::SparseMatrix<double> mt = m.transpose();
            INFO(s.name() << ", eta = " << eta);
            CHECK((m - mt).norm() <= 1e-14 * m.norm());
            for (std::int32_t k = 0; k < sys.matrix.rows(); ++k) CHECK(sys.matrix.diagonal_value(k) > 0.0);
            return sys;
        };
        check(scene::insulated_walls<double, 2>{});
        check(scene::heated_wall<double, 2>{});
        check(scene::insulated_box<double, 2>{});
    }
}

TEST_CASE("least squares is second order at Neumann walls on disordered particles", "[neumann][accuracy]")
{
    // Measured (eta = 0.499999, seed 1): insulated 2.98e-3 (Np 32), 7.98e-4 (64), 1.97e-4 (128);
    // heated wall 5.74e-5, 1.74e-5, 3.79e-6. 1.8 over the range fails on first order.
    auto order = [](const auto& s) {
        double e[2];
        for (int m = 0; m < 2; ++m) {
            const auto p = test_support::particles(m == 0 ? 32 : 128, 0.499999, 1);
            const auto sys = sph::assemble_poisson(p, s, sph::least_squares_laplacian<>{});
            std::vector<double> psi;
            REQUIRE(solve(sys, psi).converged());
            e[m] = scene::measure_error(p, sys, s, psi).linf;
        }
        INFO(s.name() << ": Linf " << e[0] << " -> " << e[1]);
        return std::log2(e[0] / e[1]) / 2.0;
    };
    CHECK(order(scene::insulated_walls<double, 2>{}) > 1.8);
    CHECK(order(scene::heated_wall<double, 2>{}) > 1.8);
}

TEST_CASE("a Neumann problem on every wall: refused unless mean-zero, solved up to its mean", "[neumann][errors]")
{
    using Catch::Matchers::Contains;
    const auto p = test_support::particles(16, 0.25, 2);
    CHECK_THROWS_AS(sph::assemble_poisson(p, singular_box{}, sph::least_squares_laplacian<>{}), invalid_parameter);
    CHECK_THROWS_WITH(sph::assemble_poisson(p, singular_box{}, sph::least_squares_laplacian<>{}),
                      Contains("has no Dirichlet particle") && Contains("singular"));
    CHECK_THROWS_AS(sph::assemble_poisson(p, unbalanced_box{}, sph::brookshaw_laplacian<>{}), invalid_parameter);
    CHECK_THROWS_WITH(sph::assemble_poisson(p, unbalanced_box{}, sph::brookshaw_laplacian<>{}),
                      Contains("do not balance") && Contains("integral of f = 1"));
    // balanced: every particle an unknown, the solution's mean removed, the error small
    const scene::insulated_box<double, 2> box;
    const auto sys = sph::assemble_poisson(p, box, sph::least_squares_laplacian<>{});
    REQUIRE(sys.mean_zero);
    REQUIRE(static_cast<std::size_t>(sys.unknowns()) == p.size());
    std::vector<double> psi;
    REQUIRE(solve(sys, psi).converged());
    double mean = 0.0;
    for (double v : psi) mean += v;
    CHECK(std::abs(mean / static_cast<double>(psi.size())) <= 1e-12);
    CHECK(scene::measure_error(p, sys, box, psi).linf < 2e-2);
}

TEST_CASE("a user layout's Neumann walls take the normals given with the particle set", "[neumann][errors]")
{
    using Catch::Matchers::Contains;
    // The lattice's particles as a user layout (no lattice, so no known walls).
    const auto lattice = test_support::particles(12, 0.3, 6);
    std::vector<bool> boundary(lattice.size());
    for (std::size_t i = 0; i < lattice.size(); ++i) boundary[i] = lattice.is_boundary(i);
    sph::particle_set<double> user(lattice.x(), lattice.y(), boundary, lattice.spacing());
    const scene::insulated_walls<double, 2> s;
    CHECK_THROWS_WITH(sph::assemble_poisson(user, s, sph::least_squares_laplacian<>{}), Contains("has no normal"));
    CHECK_THROWS_WITH(sph::assemble_poisson(user, s, sph::brookshaw_laplacian<>{}),
                      Contains("needs the walls of the unit box"));
    // The unit box's normals, given by hand (not unit length: set_normals scales them):
    // the same system as the lattice's.
    std::array<std::vector<double>, 2> normals{std::vector<double>(user.size(), 0.0), std::vector<double>(user.size(), 0.0)};
    for (std::size_t i = 0; i < user.size(); ++i)
        for (int a = 0; a < 2; ++a) {
            const double c = user.coordinate(a)[i];
            normals[static_cast<std::size_t>(a)][i] = c == 0.0 ? -3.0 : c == 1.0 ? 3.0 : 0.0;
        }
    user.set_normals(normals);
    const auto mine = sph::assemble_poisson(user, s, sph::least_squares_laplacian<>{});
    const auto box = sph::assemble_poisson(lattice, s, sph::least_squares_laplacian<>{});
    CHECK(mine.matrix.values() == box.matrix.values());
    CHECK(mine.rhs == box.rhs);
    normals[0][0] = normals[1][0] = 0.0; // particle 0 is a boundary particle
    CHECK_THROWS_AS(user.set_normals(normals), invalid_particles);
    CHECK_THROWS_WITH(user.set_normals(normals), Contains("boundary particle 0") && Contains("non-zero"));
}

TEST_CASE("Neumann walls in 3D: symmetric mirrored Brookshaw rows, least squares converging", "[neumann][3d]")
{
    using K3 = sph::quintic_spline<double, 3>;
    auto p = sph::make_uniform_lattice<double, 3>(8);
    sph::apply_canonical_disorder(p, {0.499999, 2});
    // the box: images across one, two and three walls at its faces, edges and corners
    const auto box = sph::assemble_poisson(p, scene::insulated_box<double, 3>{}, sph::brookshaw_laplacian<K3>{});
    REQUIRE(box.mean_zero);
    const Eigen::SparseMatrix<double> m = test_support::to_eigen(box.matrix);
    const Eigen::SparseMatrix<double> mt = m.transpose();
    CHECK((m - mt).norm() <= 1e-14 * m.norm());
    // least squares on the insulated walls: every wall row positive on the diagonal, and the
    // error at Np 8 -> 12 falls at about second order (measured 1.9)
    const scene::insulated_walls<double, 3> s;
    double e[2];
    for (int k = 0; k < 2; ++k) {
        auto q = sph::make_uniform_lattice<double, 3>(k == 0 ? 8 : 12);
        sph::apply_canonical_disorder(q, {0.499999, 2});
        const auto sys = sph::assemble_poisson(q, s, sph::least_squares_laplacian<K3>{});
        for (std::int32_t r = 0; r < sys.matrix.rows(); ++r) CHECK(sys.matrix.diagonal_value(r) > 0.0);
        std::vector<double> psi;
        REQUIRE(solve(sys, psi).converged());
        e[k] = scene::measure_error(q, sys, s, psi).linf;
    }
    INFO("Linf " << e[0] << " -> " << e[1]);
    CHECK(std::log(e[0] / e[1]) / std::log(1.5) > 1.5);
}

TEST_CASE("the least-squares wall row does not depend on the spacing but through 1/h^2", "[neumann][lsq]")
{
    // A wall particle at the origin with the lattice points of the half plane y >= 0 in its
    // support; the row at spacing dx, times dx^2, is the same for every dx (Np 10 ... 10^5).
    auto row = [](double dx) {
        sph::least_squares_laplacian<> lap;
        lap.prepare(dx);
        std::vector<sph::neighbour<double, 2>> nb;
        for (int a = -3; a <= 3; ++a)
            for (int b = 0; b <= 3; ++b) {
                const double r = std::hypot(a, b) * dx;
                if ((a != 0 || b != 0) && r < lap.support_radius()) nb.push_back({0, -a * dx, -b * dx, r});
            }
        std::vector<double> c(nb.size());
        const auto f = lap.neumann_row_weights(0, nb, std::array<double, 2>{0.0, -1.0}, c);
        for (double& v : c) v *= dx * dx;
        c.push_back(f.flux * dx);
        c.push_back(f.source);
        return c;
    };
    const auto reference = row(0.1);
    for (const double dx : {1e-3, 1e-5}) {
        const auto c = row(dx);
        REQUIRE(c.size() == reference.size());
        for (std::size_t k = 0; k < c.size(); ++k) CHECK(c[k] == Approx(reference[k]).epsilon(1e-9).margin(1e-12));
    }
}
