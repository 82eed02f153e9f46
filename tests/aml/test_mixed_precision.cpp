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

/// A with its off-diagonal entries changed by up to `amplitude` (relative), symmetrically, and the
/// diagonal reset to keep it diagonally dominant: a_ii = −Σ a_ij + |a_ii| / 10.
sparse::csr_matrix<double, std::int32_t> perturbed_copy(const sparse::csr_matrix<double, std::int32_t>& a,
                                                        double amplitude)
{
    auto p = a;
    for (std::int32_t i = 0; i < p.rows(); ++i)
        for (auto k = p.row_ptr()[i]; k < p.row_ptr()[i + 1]; ++k) {
            const auto j = p.col_idx()[k];
            if (j != i) p.values()[k] *= 1.0 + amplitude * std::sin(static_cast<double>(std::min(i, j) * 7 + std::max(i, j)));
        }
    for (std::int32_t i = 0; i < p.rows(); ++i) {
        double off = 0.0;
        for (auto k = p.row_ptr()[i]; k < p.row_ptr()[i + 1]; ++k)
            if (p.col_idx()[k] != i) off += p.values()[k];
        p.values()[p.diagonal()[i]] = -off + 0.1 * std::abs(a.diagonal_value(i));
    }
    return p;
}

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
    const auto perturbed = perturbed_copy(sys.matrix, 0.1);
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

TEST_CASE("refresh refuses other unknowns, precision_cast refuses an overflow, mixed refuses the paper's AML",
          "[aml][refresh][mixed][bad-input]")
{
    const auto sys = c1_system(16, 0.0);
    fast_hierarchy<double> h(sys.matrix, hmis_params<double>());
    const auto other = c1_system(24, 0.0);
    const std::string n = std::to_string(sys.matrix.rows());
    CHECK_THROWS_AS(h.refresh(other.matrix), invalid_matrix);
    CHECK_THROWS_WITH(h.refresh(other.matrix), Contains("expected " + n + " x " + n) && Contains("the same unknowns"));
    CHECK_THROWS_WITH(h.renew_finest(other.matrix), Contains("aml renew_finest") && Contains("the same unknowns"));
    auto zero = sys.matrix;
    zero.values()[zero.diagonal()[3]] = 0.0;
    CHECK_THROWS_WITH(h.refresh(zero), Contains("diagonal a_ii of row 3 is zero"));
    CHECK_THROWS_WITH(h.renew_finest(zero), Contains("diagonal a_ii of row 3 is zero"));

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

TEST_CASE("float hierarchies inside AML-CG and AML-GMRES reach 1e-10 in at most one iteration more than double: "
          "the outer method sets the accuracy",
          "[aml][mixed][coarse-float]")
{
    for (const auto precision : {solver::precision_mode::mixed, solver::precision_mode::coarse_float})
        for (const bool lsq : {false, true})
            for (const double eta : {0.0, 0.499999}) {
                const auto sys = c1_system(64, eta, lsq);
                solver::poisson_solver_options opt;
                opt.tolerance = 1e-10;
                opt.backward_tolerance = 0.0;
                const solver::poisson_solver<double> full(sys.matrix, opt);
                opt.precision = precision;
                const solver::poisson_solver<double> single(sys.matrix, opt);
                std::vector<double> xd, xs;
                const auto rd = full.solve(sys.rhs, xd), rs = single.solve(sys.rhs, xs);
                INFO(solver::to_string(precision) << ", " << (lsq ? "least squares" : "Brookshaw") << ", eta " << eta
                                                  << ": " << rd.iterations << " double, " << rs.iterations);
                REQUIRE(rs.converged());
                CHECK(rs.configuration == rd.configuration);
                CHECK(single.setup().levels.size() == full.setup().levels.size());
                std::vector<double> r;
                sparse::residual(sys.matrix, sys.rhs, xs, r);
                CHECK(sparse::norm2(r) <= 1e-10 * sparse::norm2(sys.rhs)); // the true residual, in double
                CHECK(rs.iterations <= rd.iterations + 1);
                double d = 0.0, size = 0.0;
                for (std::size_t i = 0; i < xd.size(); ++i) {
                    d = std::max(d, std::abs(xs[i] - xd[i]));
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

TEST_CASE("poisson_solver::refresh: the same values solve bit for bit, new values solve their own system",
          "[aml][refresh][mixed]")
{
    const auto sys = c1_system(32, 0.499999);
    const auto perturbed = perturbed_copy(sys.matrix, 0.3);
    for (const auto precision :
         {solver::precision_mode::full, solver::precision_mode::mixed, solver::precision_mode::coarse_float}) {
        INFO("precision " << solver::to_string(precision));
        solver::poisson_solver_options opt;
        opt.tolerance = 1e-10;
        opt.backward_tolerance = 0.0;
        opt.precision = precision;
        solver::poisson_solver<double> s(sys.matrix, opt);
        std::vector<double> x1, x2, x3;
        const auto r1 = s.solve(sys.rhs, x1);
        s.refresh(sys.matrix);
        const auto r2 = s.solve(sys.rhs, x2);
        CHECK(r2.iterations == r1.iterations);
        CHECK(x2 == x1); // the kept splitting and P, with the same values: the same cycle
        s.refresh(perturbed);
        const auto r3 = s.solve(sys.rhs, x3);
        REQUIRE(r3.converged());
        CHECK(r3.configuration == r1.configuration);
        std::vector<double> r;
        sparse::residual(perturbed, sys.rhs, x3, r); // the new system's residual, not the old one's
        CHECK(sparse::norm2(r) <= 1e-10 * sparse::norm2(sys.rhs));
        // The solution of a fresh solver on the new values (its own coarsening): the same ψ. The
        // iterations a kept coarsening costs (here 11 against 9 at a 30 % change) are measured by
        // sphaml-bench-reuse, not asserted.
        const solver::poisson_solver<double> fresh(perturbed, opt);
        std::vector<double> x4;
        const auto r4 = fresh.solve(sys.rhs, x4);
        INFO(r3.iterations << " iterations after the refresh, " << r4.iterations << " after a fresh setup");
        REQUIRE(r4.converged());
        double d = 0.0, size = 0.0;
        for (std::size_t i = 0; i < x4.size(); ++i) {
            d = std::max(d, std::abs(x3[i] - x4[i]));
            size = std::max(size, std::abs(x4[i]));
        }
        CHECK(d <= 1e-8 * size);
        if (precision == solver::precision_mode::coarse_float)
            CHECK(x3 == x4); // its refresh builds the hierarchy anew: the fresh solver's, bit for bit
        else
            CHECK(d > 0.0); // the kept coarsening is another hierarchy: not the same arithmetic
    }
}

TEST_CASE("poisson_solver::refresh refuses other unknowns and values its configuration cannot take",
          "[aml][refresh][bad-input]")
{
    const auto sys = c1_system(16, 0.3);
    solver::poisson_solver<double> s(sys.matrix);
    REQUIRE(s.chosen() == solver::configuration::fast_cg);
    const auto other = c1_system(24, 0.3);
    CHECK_THROWS_AS(s.refresh(other.matrix), invalid_matrix);
    CHECK_THROWS_WITH(s.refresh(other.matrix), Contains("poisson_solver refresh") && Contains("the same unknowns"));
    auto skew = sys.matrix; // one off-diagonal entry changed alone: no longer symmetric, CG cannot take it
    const auto k = sys.matrix.row_ptr()[5] + (sys.matrix.diagonal()[5] == sys.matrix.row_ptr()[5] ? 1 : 0);
    skew.values()[static_cast<std::size_t>(k)] *= 1.5;
    CHECK_THROWS_WITH(s.refresh(skew), Contains("runs conjugate gradients, and the new matrix is not symmetric"));
    auto negative = sys.matrix;
    negative.values()[negative.diagonal()[7]] = -1.0;
    CHECK_THROWS_WITH(s.refresh(negative), Contains("diagonal entry a(7, 7) = -1"));
    std::vector<double> x; // the refused refreshes left the solver as it was
    CHECK(s.solve(sys.rhs, x).converged());
}

TEST_CASE("precision_cast of an rvalue takes the pattern over: the same float matrix, the source left empty",
          "[aml][mixed]")
{
    const auto sys = c1_system(16, 0.3);
    const auto copied = sparse::precision_cast<float>(sys.matrix);
    auto source = sys.matrix;
    const auto moved = sparse::precision_cast<float>(std::move(source));
    CHECK(moved.row_ptr() == copied.row_ptr());
    CHECK(moved.col_idx() == copied.col_idx());
    CHECK(moved.values() == copied.values());
    CHECK(moved.diagonal() == copied.diagonal());
    CHECK(source.rows() == 0);
    CHECK(source.nonzeros() == 0);
    auto huge = sys.matrix; // a refused cast leaves its source as it was
    huge.values()[3] = 1e39;
    CHECK_THROWS_WITH(sparse::precision_cast<float>(std::move(huge)), Contains("entry 3 = "));
    CHECK(huge.nonzeros() == sys.matrix.nonzeros());
}
