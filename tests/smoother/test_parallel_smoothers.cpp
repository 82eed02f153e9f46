// The deterministic parallel smoothers give bit-identical results at 1 and 2 threads, the
// hybrid one is plain Gauss–Seidel at 1 thread, the multicolour ordering is a valid colouring,
// Chebyshev's λ_max estimate brackets the true one, and each smoother inside AML (and, when
// symmetric, inside AML-CG) reproduces the direct solve.

#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "test_support.hpp"

using namespace sphaml;
using test_support::brookshaw_system;
using test_support::direct_solve;
using test_support::relative_difference;
using test_support::thread_count_guard;
using test_support::disordered_system;
using matrix = sparse::csr_matrix<double, std::int32_t>;

namespace {


/// x after `sweeps` sweeps from zero with `threads` threads, and the last sweep's update.
template <class Smoother>
std::pair<std::vector<double>, double> sweeps_with(const Smoother& s, const matrix& a, const std::vector<double>& b,
                                                   int threads, int sweeps)
{
    thread_count_guard guard;
    omp_set_num_threads(threads);
    std::vector<double> x(b.size(), 0.0);
    double change = 0.0;
    for (int k = 0; k < sweeps; ++k) change = s.sweep(a, b, x);
    return {x, change};
}


} // namespace

TEMPLATE_TEST_CASE("deterministic parallel smoothers: bit-identical at 1 and 2 threads", "[smoother][parallel]",
                   smoother::l1_jacobi<double>, smoother::chebyshev<double>, smoother::damped_jacobi<double>,
                   smoother::multicolour_gauss_seidel<double>)
{
    const auto& sys = disordered_system();
    const TestType s(sys.matrix);
    const auto [x1, c1] = sweeps_with(s, sys.matrix, sys.rhs, 1, 5);
    const auto [x2, c2] = sweeps_with(s, sys.matrix, sys.rhs, 2, 5);
    REQUIRE(x1 == x2);
    REQUIRE(c1 == c2);
    // and the sweeps did reduce the error in the energy norm (not a no-op that is trivially
    // identical): ‖x − x*‖_A < ‖0 − x*‖_A
    static const auto exact = direct_solve(sys.matrix, sys.rhs);
    auto energy = [&](const std::vector<double>& e) {
        std::vector<double> ae(e.size());
        sparse::spmv(sys.matrix, e, ae);
        return sparse::dot(e, ae);
    };
    std::vector<double> e(x1.size());
    for (std::size_t i = 0; i < e.size(); ++i) e[i] = x1[i] - exact[i];
    CHECK(energy(e) < 0.99 * energy(exact)); // smooth error dominates: a few per cent per sweep
}

TEST_CASE("multicolour Gauss-Seidel: a valid colouring, symmetric variant identical across threads", "[smoother][parallel]")
{
    const auto& a = disordered_system().matrix;
    const smoother::multicolour_gauss_seidel<double> mc(a);
    std::vector<std::int32_t> colour(static_cast<std::size_t>(a.rows()), -1);
    std::int64_t counted = 0;
    for (std::int32_t c = 0; c < mc.colours(); ++c)
        for (auto p = mc.colour_begin(c); p != mc.colour_end(c); ++p, ++counted) colour[*p] = c;
    REQUIRE(counted == a.rows());
    std::int64_t longest_row = 0;
    for (int i = 0; i < a.rows(); ++i) {
        REQUIRE(colour[i] >= 0);
        longest_row = std::max<std::int64_t>(longest_row, a.row_ptr()[i + 1] - a.row_ptr()[i]);
        for (auto k = a.row_ptr()[i]; k < a.row_ptr()[i + 1]; ++k)
            if (a.col_idx()[k] != i) REQUIRE(colour[a.col_idx()[k]] != colour[i]);
    }
    CHECK(mc.colours() <= longest_row); // greedy needs at most max degree + 1 colours
    const smoother::multicolour_gauss_seidel<double> sym(a, {true});
    const auto& b = disordered_system().rhs;
    REQUIRE(sweeps_with(sym, a, b, 1, 3).first == sweeps_with(sym, a, b, 2, 3).first);
}

TEST_CASE("hybrid Gauss-Seidel: plain GS at 1 thread, reproducible at 2", "[smoother][parallel]")
{
    const auto& sys = disordered_system();
    const smoother::hybrid_gauss_seidel<double> hybrid(sys.matrix);
    const smoother::gauss_seidel<double> gs(sys.matrix);
    REQUIRE(sweeps_with(hybrid, sys.matrix, sys.rhs, 1, 4).first == sweeps_with(gs, sys.matrix, sys.rhs, 1, 4).first);
    const auto first = sweeps_with(hybrid, sys.matrix, sys.rhs, 2, 4).first;
    REQUIRE(sweeps_with(hybrid, sys.matrix, sys.rhs, 2, 4).first == first);
}

namespace {
/// Largest eigenvalue of D⁻¹A for a symmetric A, from the similar D^-1/2 A D^-1/2 (Eigen).
double exact_lambda_max(const matrix& a)
{
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(a.rows(), a.cols());
    for (int i = 0; i < a.rows(); ++i)
        for (auto k = a.row_ptr()[i]; k < a.row_ptr()[i + 1]; ++k) {
            const int j = a.col_idx()[k];
            m(i, j) = a.values()[k] / std::sqrt(a.diagonal_value(i) * a.diagonal_value(j));
        }
    m = 0.5 * (m + m.transpose()).eval(); // A is symmetric to rounding
    return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
}
} // namespace

TEST_CASE("Chebyshev: the lambda_max estimate brackets the true largest eigenvalue of D^-1 A on every level",
          "[smoother][chebyshev]")
{
    // Np = 32 (1089 unknowns) and its coarse levels, whose spectra are the irregular ones.
    for (const double eta : {0.0, 0.499999}) {
        const auto sys = brookshaw_system(32, eta, scene::c1_polynomial<double>{});
        const aml::hierarchy<double, std::int32_t, aml::with_smoother<smoother::chebyshev>> h(sys.matrix);
        REQUIRE(h.levels() >= 3);
        for (std::size_t l = 0; l + 1 < h.levels(); ++l) {
            const auto& a = h.level_matrix(l);
            const double exact = exact_lambda_max(a);
            const smoother::chebyshev<double> cheb(a);
            INFO("eta " << eta << ", level " << l << ": estimate " << cheb.lambda_max() << ", interval top "
                        << cheb.upper_bound() << ", Gershgorin " << cheb.gershgorin() << ", exact " << exact);
            CHECK(cheb.lambda_max() <= exact * (1.0 + 1e-10)); // a Ritz value approaches from below
            CHECK(cheb.lambda_max() >= 0.85 * exact);          // and ten Lanczos steps come close
            CHECK(cheb.upper_bound() >= exact);                // the damped interval covers the spectrum
            CHECK(cheb.gershgorin() >= exact * (1.0 - 1e-10));
        }
    }
}

TEST_CASE("Chebyshev smoothing inside AML converges on disordered particles at Np = 256", "[smoother][chebyshev]")
{
    // With ten power iterations from a smooth start vector λ_max was underestimated by 14 %
    // at Np = 1024 disordered and the cycle diverged; Np = 256 keeps the test short and still
    // has a dense top of the spectrum.
    const auto sys = brookshaw_system(256, 0.499999, scene::c1_polynomial<double>{});
    const aml::hierarchy<double, std::int32_t, aml::with_smoother<smoother::chebyshev>> h(sys.matrix);
    std::vector<double> x(sys.rhs.size(), 0.0);
    const auto rep = test_support::aml_solve_to_residual(h, sys.rhs, x, 1e-8);
    INFO(rep.iterations << " cycles, factor " << rep.convergence_factor << ": " << rep.message);
    REQUIRE(rep.converged());
    CHECK(rep.convergence_factor < 0.6);
}

TEST_CASE("Chebyshev rejects a bad degree with a message naming it", "[smoother][chebyshev][errors]")
{
    const auto& a = disordered_system().matrix;
    smoother::chebyshev<double>::params p;
    p.degree = 0;
    REQUIRE_THROWS_AS(smoother::chebyshev<double>(a, p), invalid_parameter);
    REQUIRE_THROWS_WITH(smoother::chebyshev<double>(a, p), Catch::Matchers::Contains("degree = 0"));
}

namespace {
template <template <class, class> class Smoother>
void check_aml_with(bool symmetric)
{
    using policies = aml::with_smoother<Smoother>;
    const auto& sys = disordered_system();
    const auto exact = direct_solve(sys.matrix, sys.rhs);
    const aml::hierarchy<double, std::int32_t, policies> h(sys.matrix);
    std::vector<double> x(sys.rhs.size(), 0.0);
    const auto rep = test_support::aml_solve_to_residual(h, sys.rhs, x, 1e-10);
    INFO((Smoother<double, std::int32_t>::name()) << ": " << rep.iterations << " cycles, factor "
                                                   << rep.convergence_factor);
    REQUIRE(rep.converged());
    CHECK(rep.convergence_factor < 0.5);
    CHECK(relative_difference(x, exact) < 1e-8);
    if (!symmetric) return;
    const solver::aml_preconditioner<decltype(h)> m{h, {}};
    std::vector<double> y(sys.rhs.size(), 0.0);
    solver::cg_params cp;
    cp.stopping.tolerance = 1e-10;
    const auto cg = solver::conjugate_gradient(sys.matrix, sys.rhs, y, m, cp);
    INFO("CG: " << cg.iterations << " iterations, " << cg.message);
    REQUIRE(cg.converged());
    CHECK(cg.iterations <= 20);
    CHECK(relative_difference(y, exact) < 1e-8);
}
} // namespace

TEST_CASE("each parallel smoother inside AML reproduces the direct solve; symmetric ones inside CG too", "[smoother][aml]")
{
    check_aml_with<smoother::l1_jacobi>(true);
    check_aml_with<smoother::chebyshev>(true);
    check_aml_with<smoother::multicolour_gauss_seidel>(false);
    check_aml_with<smoother::hybrid_gauss_seidel>(false);
}

namespace {
bool same_matrix(const matrix& x, const matrix& y)
{
    return x.rows() == y.rows() && x.cols() == y.cols() && x.row_ptr() == y.row_ptr() && x.col_idx() == y.col_idx() &&
           x.values() == y.values();
}

template <class Policies>
struct built_at {
    thread_count_guard guard;
    aml::hierarchy<double, std::int32_t, Policies> h;
    built_at(const matrix& a, int threads) : h((omp_set_num_threads(threads), a)) {}
};
} // namespace

TEST_CASE("SpMV, SpGEMM, the hierarchy and a deterministic AML cycle are bit-identical at 1 and 2 threads",
          "[parallel][aml]")
{
    const auto& sys = disordered_system();
    const auto& a = sys.matrix;
    thread_count_guard guard;
    auto run = [&](int threads) {
        omp_set_num_threads(threads);
        std::vector<double> y(sys.rhs.size());
        sparse::spmv(a, sys.rhs, y);
        return std::make_pair(y, sparse::spgemm(a, a));
    };
    const auto [y1, aa1] = run(1);
    const auto [y2, aa2] = run(2);
    REQUIRE(y1 == y2);
    REQUIRE(same_matrix(aa1, aa2));
    // serial reference for SpGEMM: (A·A) x = A (A x)
    std::vector<double> ax(y1.size()), aax(y1.size()), direct(y1.size());
    sparse::spmv(a, sys.rhs, ax);
    sparse::spmv(a, ax, aax);
    sparse::spmv(aa1, sys.rhs, direct);
    CHECK(relative_difference(direct, aax) < 1e-13);

    struct policies : aml::with_smoother<smoother::l1_jacobi> {
        using split = aml::pmis_split;
        using interpolation = aml::extended_i_interpolation;
    };
    for (int variant = 0; variant < 2; ++variant) {
        INFO((variant == 0 ? "paper policies, serial GS" : "PMIS, extended+i, l1-Jacobi"));
        auto compare = [&](const auto& h1, const auto& h2) {
            REQUIRE(h1.levels() == h2.levels());
            for (std::size_t l = 0; l < h1.levels(); ++l) {
                REQUIRE(same_matrix(h1.level_matrix(l), h2.level_matrix(l)));
                if (l + 1 < h1.levels()) REQUIRE(same_matrix(h1.prolongation(l), h2.prolongation(l)));
            }
            std::vector<double> x1(sys.rhs.size(), 0.0), x2(sys.rhs.size(), 0.0);
            omp_set_num_threads(1);
            for (int c = 0; c < 3; ++c) h1.cycle({}, sys.rhs, x1);
            omp_set_num_threads(2);
            for (int c = 0; c < 3; ++c) h2.cycle({}, sys.rhs, x2);
            REQUIRE(x1 == x2);
        };
        if (variant == 0) {
            const built_at<aml::paper_policies> h1(a, 1), h2(a, 2);
            compare(h1.h, h2.h);
        } else {
            const built_at<policies> h1(a, 1), h2(a, 2);
            compare(h1.h, h2.h);
        }
    }
}
