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

TEST_CASE("coarse levels in float under the double finest level: every cycle type to float accuracy",
          "[aml][mixed][coarse-float]")
{
    const auto sys = c1_system(32, 0.499999);
    const fast_hierarchy<double> full(sys.matrix, hmis_params<double>());
    fast_hierarchy<double> narrowed(sys.matrix, hmis_params<double>());
    const auto levels = narrowed.report().levels;
    REQUIRE(levels.size() >= 3);
    narrowed.narrow_coarse_levels<float>();
    REQUIRE(narrowed.narrowed());
    CHECK(narrowed.levels() == 1);                          // only the finest level stays in double
    CHECK(narrowed.report().levels.size() == levels.size()); // the report still describes them all
    CHECK(narrowed.report().phases.narrowing > 0.0);
    CHECK(narrowed.fused_residual(v11) == full.fused_residual(v11));
    for (const auto type : {aml::cycle_type::V, aml::cycle_type::W, aml::cycle_type::F, aml::cycle_type::K}) {
        const aml::cycle_params c{type, 1, 1, true};
        std::vector<double> zd, zn;
        full.precondition_flexible(c, sys.rhs, zd);
        narrowed.precondition_flexible(c, sys.rhs, zn);
        double diff = 0.0, size = 0.0;
        for (std::size_t i = 0; i < zd.size(); ++i) {
            diff = std::max(diff, std::abs(zn[i] - zd[i]));
            size = std::max(size, std::abs(zd[i]));
        }
        INFO("cycle " << static_cast<int>(type) << ": max |z_narrowed - z_double| / max |z_double| = " << diff / size);
        CHECK(diff <= 1e-5 * size); // float's unit roundoff on the coarse corrections only
        CHECK(diff > 0.0);          // the coarse levels did run in float
    }
    // The fused residual of the finest level's last post-sweep is b − A z in double.
    std::vector<double> z, s, r;
    narrowed.precondition(v11, sys.rhs, z, s);
    sparse::residual(sys.matrix, sys.rhs, z, r);
    double worst = 0.0;
    for (std::size_t i = 0; i < r.size(); ++i) worst = std::max(worst, std::abs(s[i] - r[i]));
    CHECK(worst <= 1e-12 * sparse::norm2(sys.rhs));

    // A hierarchy of one level has nothing to narrow: its cycle is unchanged, bit for bit.
    auto one = hmis_params<double>();
    one.max_levels = 1;
    fast_hierarchy<double> single(sys.matrix, one);
    const fast_hierarchy<double> single_full(sys.matrix, one);
    single.narrow_coarse_levels<float>();
    CHECK_FALSE(single.narrowed());
    std::vector<double> z1, z2;
    single.precondition(v11, sys.rhs, z1);
    single_full.precondition(v11, sys.rhs, z2);
    CHECK(z1 == z2);
}

TEST_CASE("coarse-float AML-CG and AML-GMRES reach 1e-10 in at most one iteration more than double",
          "[aml][mixed][coarse-float]")
{
    for (const bool lsq : {false, true})
        for (const double eta : {0.0, 0.499999}) {
            const auto sys = c1_system(64, eta, lsq);
            solver::poisson_solver_options opt;
            opt.tolerance = 1e-10;
            opt.backward_tolerance = 0.0;
            const solver::poisson_solver<double> full(sys.matrix, opt);
            opt.precision = solver::precision_mode::coarse_float;
            const solver::poisson_solver<double> narrowed(sys.matrix, opt);
            std::vector<double> xd, xn;
            const auto rd = full.solve(sys.rhs, xd), rn = narrowed.solve(sys.rhs, xn);
            INFO((lsq ? "least squares" : "Brookshaw") << ", eta " << eta << ": " << rd.iterations << " double, "
                                                       << rn.iterations << " coarse-float");
            REQUIRE(rn.converged());
            CHECK(rn.configuration == rd.configuration);
            CHECK(narrowed.setup().levels.size() == full.setup().levels.size());
            std::vector<double> r;
            sparse::residual(sys.matrix, sys.rhs, xn, r);
            CHECK(sparse::norm2(r) <= 1e-10 * sparse::norm2(sys.rhs));
            CHECK(rn.iterations <= rd.iterations + 1);
            double d = 0.0, size = 0.0;
            for (std::size_t i = 0; i < xd.size(); ++i) {
                d = std::max(d, std::abs(xn[i] - xd[i]));
                size = std::max(size, std::abs(xd[i]));
            }
            CHECK(d <= 1e-8 * size);
        }
}

TEST_CASE("a narrowed hierarchy refuses refresh and its own coarse solve", "[aml][mixed][coarse-float][bad-input]")
{
    const auto sys = c1_system(16, 0.3);
    fast_hierarchy<double> h(sys.matrix, hmis_params<double>());
    h.narrow_coarse_levels<float>();
    REQUIRE(h.narrowed());
    CHECK_THROWS_AS(h.refresh(sys.matrix), invalid_parameter);
    CHECK_THROWS_WITH(h.refresh(sys.matrix), Contains("coarse levels were narrowed"));
    std::vector<double> x(sys.rhs.size());
    CHECK_THROWS_WITH(h.coarse_solve(sys.rhs, x), Contains("coarse levels were narrowed"));
    std::vector<double> wrong(3);
    CHECK_THROWS_WITH(h.coarse_correction(v11, aml::cycle_type::V, wrong, x), Contains("b has 3 entries"));
    solver::poisson_solver_options opt;
    opt.precision = solver::precision_mode::coarse_float;
    opt.method = solver::configuration::paper;
    CHECK_THROWS_WITH(solver::poisson_solver<double>(sys.matrix, opt),
                      Contains("precision = coarse-float with method = paper"));
}
