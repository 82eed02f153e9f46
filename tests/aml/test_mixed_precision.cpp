// A float hierarchy inside double Krylov methods, and a hierarchy refreshed with new values on
// the same pattern: the float cycle against the double one, the accuracy the outer method
// reaches, refresh() against a fresh setup bit for bit, and the refusals.

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include <sphaml/sphaml.hpp>

using namespace sphaml;
using Catch::Matchers::Contains;
using fast_policies = aml::selectable_policies<smoother::hybrid_gauss_seidel>;
template <class Scalar>
using fast_hierarchy = aml::hierarchy<Scalar, std::int32_t, fast_policies>;

namespace {

sph::linear_system<double, std::int32_t> c1_system(std::int64_t np, double eta, bool least_squares = false)
{
    auto particles = sph::make_uniform_lattice<double>(np);
    sph::apply_canonical_disorder(particles, {eta, 3});
    const scene::c1_polynomial<double> c1;
    if (least_squares) return sph::assemble_poisson(particles, c1, sph::least_squares_laplacian<>{});
    return sph::assemble_poisson(particles, c1, sph::brookshaw_laplacian<>{});
}

template <class Scalar>
typename fast_hierarchy<Scalar>::params hmis_params()
{
    typename fast_hierarchy<Scalar>::params p;
    p.split.kind = aml::split_kind::hmis;
    p.interpolation.kind = aml::interpolation_kind::extended_i;
    p.interpolation.extended_i.max_elements = 4;
    return p;
}

const aml::cycle_params v11{aml::cycle_type::V, 1, 1, true};

} // namespace

TEST_CASE("the float hierarchy's cycle is the double one to float accuracy", "[aml][mixed]")
{
    {
        // Uniform particles: the lattice's equal strengths are ties, and the float Galerkin
        // products break some of them otherwise on the coarse levels (measured at Np 32: 11
        // rows instead of 12 on the fifth level); the finest splittings agree.
        const auto sys = c1_system(32, 0.0);
        const fast_hierarchy<double> hd(sys.matrix, hmis_params<double>());
        const auto af = sparse::precision_cast<float>(sys.matrix);
        const fast_hierarchy<float> hf(af, hmis_params<float>());
        REQUIRE(hf.levels() >= 3);
        CHECK(hf.level_matrix(1).rows() == hd.level_matrix(1).rows());
        CHECK(hf.level_matrix(2).rows() == hd.level_matrix(2).rows());
    }
    for (const double eta : {0.499999, 0.3}) {
        const auto sys = c1_system(32, eta);
        const fast_hierarchy<double> hd(sys.matrix, hmis_params<double>());
        const auto af = sparse::precision_cast<float>(sys.matrix);
        const fast_hierarchy<float> hf(af, hmis_params<float>());
        // Disordered particles have no ties: the same coarsening on every level.
        REQUIRE(hf.levels() == hd.levels());
        for (std::size_t l = 0; l < hd.levels(); ++l) REQUIRE(hf.level_matrix(l).rows() == hd.level_matrix(l).rows());
        std::vector<double> zd;
        std::vector<float> rf, zf;
        hd.precondition(v11, sys.rhs, zd);
        sparse::precision_cast(sys.rhs, rf);
        hf.precondition(v11, rf, zf);
        double diff = 0.0, size = 0.0;
        for (std::size_t i = 0; i < zd.size(); ++i) {
            diff = std::max(diff, std::abs(static_cast<double>(zf[i]) - zd[i]));
            size = std::max(size, std::abs(zd[i]));
        }
        INFO("eta " << eta << ": max |z_float - z_double| / max |z_double| = " << diff / size);
        CHECK(diff <= 1e-5 * size);  // float's 6e-8 unit roundoff times the cycle's amplification
        CHECK(diff > 0.0);           // it is a float cycle, not the double one
    }
}

TEST_CASE("mixed-precision AML-CG and AML-GMRES reach 1e-10: the outer method sets the accuracy", "[aml][mixed]")
{
    for (const bool lsq : {false, true}) {
        const auto sys = c1_system(64, 0.0, lsq);
        solver::poisson_solver_options opt;
        opt.tolerance = 1e-10;
        opt.backward_tolerance = 0.0;
        const solver::poisson_solver<double> full(sys.matrix, opt);
        opt.precision = solver::precision_mode::mixed;
        const solver::poisson_solver<double> mixed(sys.matrix, opt);
        std::vector<double> xd, xm;
        const auto rd = full.solve(sys.rhs, xd), rm = mixed.solve(sys.rhs, xm);
        INFO((lsq ? "least squares: " : "Brookshaw: ") << rd.iterations << " double, " << rm.iterations << " mixed");
        REQUIRE(rm.converged());
        CHECK(rm.configuration == rd.configuration);
        std::vector<double> r;
        sparse::residual(sys.matrix, sys.rhs, xm, r);
        CHECK(sparse::norm2(r) <= 1e-10 * sparse::norm2(sys.rhs)); // the true residual, in double
        CHECK(rm.iterations <= rd.iterations + 1);
        double d = 0.0;
        for (std::size_t i = 0; i < xd.size(); ++i) d = std::max(d, std::abs(xm[i] - xd[i]));
        CHECK(d < 1e-9);
    }
}

TEST_CASE("refresh with the same values reproduces a fresh setup bit for bit", "[aml][refresh]")
{
    const auto sys = c1_system(24, 0.4);
    for (const bool reinterpolate : {true, false}) {
        fast_hierarchy<double> h(sys.matrix, hmis_params<double>());
        const fast_hierarchy<double> fresh(sys.matrix, hmis_params<double>());
        h.refresh(sys.matrix, reinterpolate);
        REQUIRE(h.levels() == fresh.levels());
        std::vector<double> z1, z2;
        h.precondition(v11, sys.rhs, z1);
        fresh.precondition(v11, sys.rhs, z2);
        CHECK(z1 == z2);
    }
}

TEST_CASE("refresh with scaled values equals a fresh setup on them; other values keep the splitting", "[aml][refresh]")
{
    const auto sys = c1_system(24, 0.4);
    auto scaled = sys.matrix;
    for (auto& v : scaled.values()) v *= 4.0; // exact in binary: the strength graph and splitting do not change
    fast_hierarchy<double> h(sys.matrix, hmis_params<double>());
    h.refresh(scaled);
    const fast_hierarchy<double> fresh(scaled, hmis_params<double>());
    std::vector<double> z1, z2;
    h.precondition(v11, sys.rhs, z1);
    fresh.precondition(v11, sys.rhs, z2);
    CHECK(z1 == z2);

    // A symmetric perturbation of up to 10 % on the same pattern, kept diagonally dominant: the
    // refreshed hierarchy (its splitting from the old values) still preconditions CG to 1e-10.
    auto perturbed = sys.matrix;
    for (std::int32_t i = 0; i < perturbed.rows(); ++i)
        for (auto k = perturbed.row_ptr()[i]; k < perturbed.row_ptr()[i + 1]; ++k) {
            const auto j = perturbed.col_idx()[k];
            if (j != i) perturbed.values()[k] *= 1.0 + 0.1 * std::sin(static_cast<double>(std::min(i, j) * 7 + std::max(i, j)));
        }
    for (std::int32_t i = 0; i < perturbed.rows(); ++i) { // keep it diagonally dominant: a_ii = −Σ a_ij + |a_ii| / 10
        double off = 0.0;
        for (auto k = perturbed.row_ptr()[i]; k < perturbed.row_ptr()[i + 1]; ++k)
            if (perturbed.col_idx()[k] != i) off += perturbed.values()[k];
        perturbed.values()[perturbed.diagonal()[i]] = -off + 0.1 * std::abs(sys.matrix.diagonal_value(i));
    }
    h.refresh(perturbed);
    std::vector<double> x;
    solver::cg_params cp;
    cp.stopping.tolerance = 1e-10;
    const auto rep = solver::conjugate_gradient(perturbed, sys.rhs, x,
                                                solver::aml_preconditioner<fast_hierarchy<double>>{h, v11}, cp);
    INFO(rep.message);
    CHECK(rep.converged());
    CHECK(rep.iterations < 40);
}

TEST_CASE("refresh refuses another pattern, precision_cast refuses an overflow, mixed refuses the paper's AML",
          "[aml][refresh][mixed][bad-input]")
{
    const auto sys = c1_system(16, 0.0);
    fast_hierarchy<double> h(sys.matrix, hmis_params<double>());
    const auto other = c1_system(24, 0.0);
    CHECK_THROWS_AS(h.refresh(other.matrix), invalid_matrix);
    CHECK_THROWS_WITH(h.refresh(other.matrix), Contains("a refresh needs the same sparsity pattern"));
    // The same size and entry count, one entry moved: row 0's last column one further right.
    auto cols = sys.matrix.col_idx();
    const auto last = sys.matrix.row_ptr()[1] - 1;
    cols[static_cast<std::size_t>(last)] += 1;
    const sparse::csr_matrix<double, std::int32_t> moved(sys.matrix.rows(), sys.matrix.cols(), sys.matrix.row_ptr(),
                                                         cols, sys.matrix.values());
    CHECK_THROWS_WITH(h.refresh(moved), Contains("entry " + std::to_string(last) + " is in column"));

    auto huge = sys.matrix;
    huge.values()[5] = 1e39;
    CHECK_THROWS_WITH(sparse::precision_cast<float>(huge), Contains("entry 5 = 9.9999999999999994e+38 is not finite"));

    solver::poisson_solver_options opt;
    opt.precision = solver::precision_mode::mixed;
    opt.method = solver::configuration::paper;
    CHECK_THROWS_WITH(solver::poisson_solver<double>(sys.matrix, opt), Contains("precision = mixed with method = paper"));
}
