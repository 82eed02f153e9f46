// AML setup and cycles: hand-worked strength sets, splitting and interpolation invariants,
// Galerkin symmetry and definiteness, the two-level factor against dense algebra, solutions
// against a direct solve, policy swapping, bad parameters.

#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include <cmath>
#include <random>
#include <type_traits>

#include "test_support.hpp"

using namespace sphaml;
using test_support::brookshaw_system;
using test_support::direct_solve;
using test_support::relative_difference;
using matrix = sparse::csr_matrix<double, std::int32_t>;

namespace {

matrix poisson_1d(int n)
{
    std::vector<double> d(static_cast<std::size_t>(n) * n, 0.0);
    for (int i = 0; i < n; ++i) {
        d[i * n + i] = 2.0;
        if (i > 0) d[i * n + i - 1] = -1.0;
        if (i + 1 < n) d[i * n + i + 1] = -1.0;
    }
    return sparse::from_dense<double, std::int32_t>(n, n, d);
}

Eigen::MatrixXd dense(const matrix& a)
{
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(a.rows(), a.cols());
    for (int i = 0; i < a.rows(); ++i)
        for (auto k = a.row_ptr()[i]; k < a.row_ptr()[i + 1]; ++k) m(i, a.col_idx()[k]) = a.values()[k];
    return m;
}

std::vector<std::int32_t> row_of(const aml::strength_graph<std::int32_t>& g, int i)
{
    return {g.s.begin() + g.s_ptr[i], g.s.begin() + g.s_ptr[i + 1]};
}

} // namespace

TEST_CASE("classical strength (Eq. 24) on a hand-worked matrix", "[aml][strength]")
{
    // row 0: max |neg| = 4 -> threshold 1 at theta = 0.25: columns 1 (-4) and 3 (-1) strong, 2 (-0.5) weak
    // row 1: only positive off-diagonals -> S_1 empty
    // row 2: max 2 -> threshold 0.5: column 0 (-2) strong, column 3 (-0.4) weak
    // row 3: max 1 -> threshold 0.25: columns 0 (-1) and 2 (-0.3) strong
    const matrix a = sparse::from_dense<double, std::int32_t>(
        4, 4, {6, -4, -0.5, -1, 1, 3, 0, 1, -2, 0, 3, -0.4, -1, 0, -0.3, 2});
    const auto g = aml::classical_strength::build(a, {0.25});
    CHECK(row_of(g, 0) == std::vector<std::int32_t>{1, 3});
    CHECK(row_of(g, 1).empty());
    CHECK(row_of(g, 2) == std::vector<std::int32_t>{0});
    CHECK(row_of(g, 3) == std::vector<std::int32_t>{0, 2});
    // S^T: who depends strongly on j
    CHECK(std::vector<std::int32_t>(g.st.begin() + g.st_ptr[0], g.st.begin() + g.st_ptr[1]) ==
          std::vector<std::int32_t>{2, 3});
    // theta = 0.6: row 0 keeps only column 1; row 3 only column 0
    const auto g6 = aml::classical_strength::build(a, {0.6});
    CHECK(row_of(g6, 0) == std::vector<std::int32_t>{1});
    CHECK(row_of(g6, 3) == std::vector<std::int32_t>{0});
}

TEST_CASE("Ruge-Stueben splitting of 1D Poisson: every other point, ends as F", "[aml][split]")
{
    const auto a = poisson_1d(9);
    const auto g = aml::classical_strength::build(a, {});
    const auto cf = aml::ruge_stueben_split::split(a, g, {});
    // Measures are 2 inside, 1 at the ends; the lowest index among equals goes first.
    const aml::cf_splitting expected{0, 1, 0, 1, 0, 1, 0, 1, 0};
    CHECK(cf == expected);
}

TEST_CASE("Ruge-Stueben on a uniform SPH lattice: every other point in each direction on every level, and P "
          "exact for linear functions inside",
          "[aml][split][interpolation]")
{
    // 63 x 63 unknowns: the geometric standard coarsening keeps the odd rows and columns,
    // 31 x 31, then 15 x 15, 7 x 7, 3 x 3. With it, the symmetric stencil gives symmetric
    // weights, so P reproduces x and y away from the boundary; a skewed C pattern would not.
    const auto particles = test_support::particles(64, 0.0);
    const auto sys = sph::assemble_poisson(particles, scene::c1_polynomial<double>{}, sph::brookshaw_laplacian<>{});
    const aml::hierarchy<double> h(sys.matrix);
    std::vector<double> x, y;
    for (auto p : sys.particle_of_unknown) {
        x.push_back(particles.x()[p]);
        y.push_back(particles.y()[p]);
    }
    int side = 63;
    for (std::size_t l = 0; l + 1 < h.levels(); ++l) {
        INFO("level " << l);
        const auto& p = h.prolongation(l);
        REQUIRE(p.rows() == side * side);
        const int coarse_side = (side - 1) / 2;
        REQUIRE(p.cols() == coarse_side * coarse_side);
        std::vector<double> xc(static_cast<std::size_t>(p.cols())), yc(xc.size());
        for (int r = 0; r < side; ++r)
            for (int c = 0; c < side; ++c) {
                const int i = r * side + c;
                const bool identity = p.row_ptr()[i + 1] - p.row_ptr()[i] == 1 && p.values()[p.row_ptr()[i]] == 1.0;
                INFO("row " << r << ", column " << c);
                REQUIRE(identity == (r % 2 == 1 && c % 2 == 1));
                if (identity) {
                    const auto k = static_cast<std::size_t>(p.col_idx()[p.row_ptr()[i]]);
                    REQUIRE(k == static_cast<std::size_t>((r / 2) * coarse_side + c / 2));
                    xc[k] = x[i];
                    yc[k] = y[i];
                }
            }
        const double spacing = 1.0 / 64 * std::pow(2.0, static_cast<double>(l));
        for (int i = 0; i < p.rows(); ++i) {
            if (std::min({x[i], y[i], 1 - x[i], 1 - y[i]}) < 4 * spacing) continue; // boundary rows differ
            double px = 0, py = 0;
            for (auto k = p.row_ptr()[i]; k < p.row_ptr()[i + 1]; ++k) {
                px += p.values()[k] * xc[p.col_idx()[k]];
                py += p.values()[k] * yc[p.col_idx()[k]];
            }
            INFO("row " << i);
            CHECK(std::abs(px - x[i]) < 1e-12 * spacing * 64);
            CHECK(std::abs(py - y[i]) < 1e-12 * spacing * 64);
        }
        x = xc;
        y = yc;
        side = coarse_side;
    }
    CHECK(h.levels() >= 4);
}

TEST_CASE("splitting and interpolation invariants on SPH matrices", "[aml][split][interpolation]")
{
    for (const double eta : {0.0, 0.499999}) {
        INFO("eta = " << eta);
        const auto sys = brookshaw_system(32, eta, scene::c1_polynomial<double>{});
        const auto& a = sys.matrix;
        const auto g = aml::classical_strength::build(a, {});
        for (const auto& [second, ties] :
             {std::pair{false, aml::ruge_stueben_split::tie_break::lowest_index},
              std::pair{true, aml::ruge_stueben_split::tie_break::lowest_index},
              std::pair{true, aml::ruge_stueben_split::tie_break::last_changed}}) {
            INFO("second pass " << second << ", lowest-index ties " << (ties == aml::ruge_stueben_split::tie_break::lowest_index));
            const auto cf = aml::ruge_stueben_split::split(a, g, {second, ties});
            std::vector<std::int32_t> coarse(cf.size(), -1);
            std::int32_t nc = 0;
            for (std::size_t i = 0; i < cf.size(); ++i)
                if (cf[i] == aml::coarse_point) coarse[i] = nc++;
            const auto p = aml::standard_interpolation::build(a, g, cf, {});
            REQUIRE(p.rows() == a.rows());
            REQUIRE(p.cols() == nc);
            for (int i = 0; i < a.rows(); ++i) {
                bool has_strong = g.s_ptr[i + 1] > g.s_ptr[i], strong_c = false;
                for (auto k = g.s_ptr[i]; k < g.s_ptr[i + 1]; ++k) strong_c |= cf[g.s[k]] == aml::coarse_point;
                if (cf[i] == aml::coarse_point) { // identity row
                    REQUIRE(p.row_ptr()[i + 1] - p.row_ptr()[i] == 1);
                    CHECK(p.col_idx()[p.row_ptr()[i]] == coarse[i]);
                    CHECK(p.values()[p.row_ptr()[i]] == 1.0);
                    continue;
                }
                // every F point with strong couplings depends strongly on a C point
                if (has_strong) CHECK(strong_c);
                // F rows interpolate only from strong C neighbours, with positive weights
                double row_sum = 0.0, a_sum = 0.0;
                for (auto k = p.row_ptr()[i]; k < p.row_ptr()[i + 1]; ++k) {
                    CHECK(p.values()[k] > 0.0);
                    row_sum += p.values()[k];
                }
                for (auto k = a.row_ptr()[i]; k < a.row_ptr()[i + 1]; ++k) a_sum += a.values()[k];
                if (std::abs(a_sum) < 1e-12 * a.diagonal_value(i)) CHECK(row_sum == Approx(1.0).epsilon(1e-12));
                else CHECK(row_sum < 1.0 + 1e-12);
            }
            if (second) { // every strong F-F pair shares a C point
                for (int i = 0; i < a.rows(); ++i) {
                    if (cf[i] != aml::fine_point) continue;
                    for (auto k = g.s_ptr[i]; k < g.s_ptr[i + 1]; ++k) {
                        const auto j = g.s[k];
                        if (cf[j] != aml::fine_point) continue;
                        bool common = false;
                        for (auto m = g.s_ptr[j]; m < g.s_ptr[j + 1]; ++m)
                            for (auto q = g.s_ptr[i]; q < g.s_ptr[i + 1]; ++q)
                                common |= g.s[m] == g.s[q] && cf[g.s[m]] == aml::coarse_point;
                        CHECK(common);
                    }
                }
            }
        }
    }
}

TEST_CASE("Galerkin coarse matrices are symmetric and positive definite", "[aml][galerkin]")
{
    const auto sys = brookshaw_system(24, 0.499999, scene::c2_trigonometric<double>{});
    const aml::hierarchy<double> h(sys.matrix);
    REQUIRE(h.levels() >= 3);
    for (std::size_t l = 1; l < h.levels(); ++l) {
        const Eigen::MatrixXd m = dense(h.level_matrix(l));
        CHECK((m - m.transpose()).cwiseAbs().maxCoeff() <= 1e-12 * m.cwiseAbs().maxCoeff());
        const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(m);
        CHECK(eig.eigenvalues().minCoeff() > 0.0);
        // and it is exactly R A P with the stored operators
        const Eigen::MatrixXd rap =
            dense(h.restriction(l - 1)) * dense(h.level_matrix(l - 1)) * dense(h.prolongation(l - 1));
        CHECK((rap - m).cwiseAbs().maxCoeff() <= 1e-12 * m.cwiseAbs().maxCoeff());
        CHECK(dense(h.restriction(l - 1)) == dense(h.prolongation(l - 1)).transpose());
    }
}

TEST_CASE("two-level cycle on 1D Poisson reduces the error by the factor dense algebra predicts", "[aml][cycle]")
{
    const int n = 31;
    const auto a = poisson_1d(n);
    aml::hierarchy<double>::params prm;
    prm.max_levels = 2;
    prm.coarse_size = 1;
    const aml::hierarchy<double> h(a, prm);
    REQUIRE(h.levels() == 2);
    REQUIRE(h.report().coarse_solver == "dense_lu");
    std::vector<double> rates;
    for (const auto& [nu1, nu2] : std::vector<std::pair<int, int>>{{1, 0}, {1, 1}, {2, 2}}) {
        // Iteration matrix E = S^nu2 (I - P Ac^-1 R A) S^nu1 with S = I - (D + L)^-1 A (forward GS).
        const Eigen::MatrixXd A = dense(a), P = dense(h.prolongation(0)), R = dense(h.restriction(0));
        const Eigen::MatrixXd Ac = R * A * P;
        const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
        const Eigen::MatrixXd DL = A.triangularView<Eigen::Lower>();
        const Eigen::MatrixXd S = I - DL.inverse() * A;
        Eigen::MatrixXd E = I - P * Ac.inverse() * R * A;
        for (int s = 0; s < nu1; ++s) E = E * S;
        for (int s = 0; s < nu2; ++s) E = S * E;
        const double rho = E.eigenvalues().cwiseAbs().maxCoeff();

        // Measured: power iteration of the implemented cycle on A e = 0, the geometric mean of
        // the norm reduction over cycles 40..100 (robust to a complex dominant pair).
        std::mt19937 rng(3);
        std::uniform_real_distribution<double> u(-1, 1);
        std::vector<double> x(n), zero(n, 0.0);
        for (auto& e : x) e = u(rng);
        double log_sum = 0.0;
        for (int it = 0; it < 100; ++it) {
            const double before = sparse::norm2(x);
            h.cycle({aml::cycle_type::V, nu1, nu2}, zero, x);
            const double after = sparse::norm2(x);
            if (it >= 40) log_sum += std::log(after / before);
            for (auto& e : x) e /= after;
        }
        const double factor = std::exp(log_sum / 60.0);
        INFO("nu1 = " << nu1 << ", nu2 = " << nu2 << ": predicted " << rho << ", measured " << factor);
        CHECK(factor == Approx(rho).epsilon(2e-3));
        rates.push_back(rho);
    }
    CHECK(rates[0] > rates[1]); // more smoothing, faster
    CHECK(rates[1] > rates[2]);
}

TEST_CASE("AML and AML-CG equal a direct solve on C1 and C2", "[aml][solve]")
{
    for (const std::int64_t np : {64, 128})
        for (const double eta : {0.0, 0.499999})
            for (int c = 0; c < 2; ++c) {
                INFO("Np = " << np << ", eta = " << eta << ", case C" << c + 1);
                const auto sys = c == 0 ? brookshaw_system(np, eta, scene::c1_polynomial<double>{})
                                        : brookshaw_system(np, eta, scene::c2_trigonometric<double>{});
                const auto ref = direct_solve(sys.matrix, sys.rhs);
                const aml::hierarchy<double> h(sys.matrix);
                std::vector<double> x(sys.rhs.size(), 0.0);
                const auto rep = test_support::aml_solve_to_residual(h, sys.rhs, x, 1e-10);
                CHECK(rep.status == solver::solve_status::converged);
                CHECK(relative_difference(x, ref) < 1e-7);
                CHECK(rep.convergence_factor > 0.0);
                CHECK(rep.convergence_factor < 0.5);

                using sgs_policies = aml::with_smoother<smoother::symmetric_gauss_seidel>;
                const aml::hierarchy<double, std::int32_t, sgs_policies> hs(sys.matrix);
                solver::cg_params cg;
                cg.stopping.tolerance = 1e-10;
                std::vector<double> y(sys.rhs.size(), 0.0);
                const auto rcg = solver::conjugate_gradient(sys.matrix, sys.rhs, y,
                                                            solver::aml_preconditioner<decltype(hs)>{hs, {}}, cg);
                CHECK(rcg.status == solver::solve_status::converged);
                CHECK(rcg.iterations <= 15);
                CHECK(relative_difference(y, ref) < 1e-7);
            }
}

TEST_CASE("the coarsest level is solved exactly", "[aml][coarse]")
{
    const auto sys = brookshaw_system(32, 0.3, scene::c1_polynomial<double>{});
    const aml::hierarchy<double> h(sys.matrix);
    REQUIRE(h.report().coarse_solver == "dense_lu");
    const auto& ac = h.level_matrix(h.levels() - 1);
    std::vector<double> b(static_cast<std::size_t>(ac.rows())), x, r;
    for (std::size_t i = 0; i < b.size(); ++i) b[i] = std::cos(static_cast<double>(i));
    h.coarse_solve(b, x);
    sparse::residual(ac, b, x, r);
    CHECK(sparse::norm2(r) <= 1e-13 * sparse::norm2(b));
}

TEST_CASE("swapping a policy type changes the hierarchy and nothing else", "[aml][policies]")
{
    struct direct_policies : aml::paper_policies {
        using interpolation = aml::direct_interpolation;
    };
    using jacobi_policies = aml::with_smoother<smoother::damped_jacobi>;
    static_assert(std::is_same_v<aml::hierarchy<double, std::int32_t, jacobi_policies>::smoother_type,
                                 smoother::damped_jacobi<double, std::int32_t>>);
    static_assert(std::is_same_v<aml::hierarchy<double, std::int32_t, direct_policies>::strength_policy,
                                 aml::classical_strength>);
    const auto sys = brookshaw_system(32, 0.0, scene::c1_polynomial<double>{});
    const aml::hierarchy<double> standard(sys.matrix);
    const aml::hierarchy<double, std::int32_t, direct_policies> direct(sys.matrix);
    // Same strength and splitting: the same C points on the first level...
    CHECK(standard.prolongation(0).cols() == direct.prolongation(0).cols());
    // ...but direct interpolation uses only direct C couplings with other weights.
    CHECK(standard.prolongation(0).values() != direct.prolongation(0).values());
    // Each still solves the system.
    for (const auto* rep : {&standard.report(), &direct.report()}) CHECK(rep->levels.size() >= 3);
    std::vector<double> x(sys.rhs.size(), 0.0);
    CHECK(solver::aml_solve(direct, sys.rhs, x).converged());
}

TEST_CASE("setup reports levels and complexities", "[aml][report]")
{
    const auto sys = brookshaw_system(64, 0.0, scene::c1_polynomial<double>{});
    const aml::hierarchy<double> h(sys.matrix);
    const auto& rep = h.report();
    REQUIRE(rep.levels.size() == h.levels());
    double rows = 0, nnz = 0;
    for (std::size_t l = 0; l < h.levels(); ++l) {
        CHECK(rep.levels[l].rows == h.level_matrix(l).rows());
        CHECK(rep.levels[l].nonzeros == h.level_matrix(l).nonzeros());
        CHECK(rep.levels[l].max_row >= static_cast<std::int64_t>(rep.levels[l].average_row));
        rows += static_cast<double>(rep.levels[l].rows);
        nnz += static_cast<double>(rep.levels[l].nonzeros);
        if (l > 0) CHECK(rep.levels[l].rows < rep.levels[l - 1].rows);
    }
    CHECK(rep.grid_complexity == Approx(rows / 3969.0));
    CHECK(rep.operator_complexity == Approx(nnz / static_cast<double>(sys.matrix.nonzeros())));
    CHECK(h.level_matrix(h.levels() - 1).rows() <= 32);

    aml::hierarchy<double>::params two;
    two.max_levels = 2;
    const aml::hierarchy<double> h2(sys.matrix, two);
    CHECK(h2.levels() == 2);
    CHECK(h2.report().stop_reason == "max_levels");
}

TEST_CASE("bad AML parameters raise sphaml errors naming the value", "[aml][errors]")
{
    using Catch::Matchers::Contains;
    const auto sys = brookshaw_system(16, 0.0, scene::c1_polynomial<double>{});
    auto with = [&](auto edit) {
        aml::hierarchy<double>::params p;
        edit(p);
        return aml::hierarchy<double>(sys.matrix, p);
    };
    CHECK_THROWS_WITH(with([](auto& p) { p.strength.theta = 0.0; }), Contains("theta = 0"));
    CHECK_THROWS_WITH(with([](auto& p) { p.strength.theta = 1.0; }), Contains("theta = 1"));
    CHECK_THROWS_AS(with([](auto& p) { p.strength.theta = std::nan(""); }), invalid_parameter);
    CHECK_THROWS_WITH(with([](auto& p) { p.interpolation.epsilon = -0.1; }), Contains("epsilon = -0.1"));
    CHECK_THROWS_WITH(with([](auto& p) { p.max_levels = 0; }), Contains("max_levels = 0"));
    const aml::hierarchy<double> h(sys.matrix);
    std::vector<double> x(sys.rhs.size(), 0.0);
    solver::aml_solve_params sp;
    sp.cycle.nu1 = sp.cycle.nu2 = 0;
    CHECK_THROWS_WITH((void)solver::aml_solve(h, sys.rhs, x, sp), Contains("nu1 = 0, nu2 = 0"));
    sp.cycle.nu1 = -1;
    CHECK_THROWS_AS((void)solver::aml_solve(h, sys.rhs, x, sp), invalid_parameter);
    using jac = aml::with_smoother<smoother::damped_jacobi>;
    aml::hierarchy<double, std::int32_t, jac>::params jp;
    jp.smoother.omega = 0.0;
    CHECK_THROWS_WITH((aml::hierarchy<double, std::int32_t, jac>(sys.matrix, jp)), Contains("omega = 0"));
}

TEST_CASE("singular matrix: a scene with no Dirichlet particles is caught at the coarsest level", "[aml][errors]")
{
    using Catch::Matchers::Contains;
    // 1D Neumann Laplacian: rows sum to zero everywhere, the constants are its null space.
    const int n = 20;
    std::vector<double> d(n * n, 0.0);
    for (int i = 0; i < n; ++i) {
        if (i > 0) { d[i * n + i - 1] = -1; d[i * n + i] += 1; }
        if (i + 1 < n) { d[i * n + i + 1] = -1; d[i * n + i] += 1; }
    }
    const auto a = sparse::from_dense<double, std::int32_t>(n, n, d);
    CHECK_THROWS_WITH(aml::hierarchy<double>(a), Contains("singular"));
}
