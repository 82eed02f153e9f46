// Aggressive coarsening: the distance-two strength among C points, the second-stage split,
// multipass interpolation (passes, its first pass against direct interpolation, constants kept),
// and AML-CG on aggressively coarsened 2D and 3D hierarchies against a direct solve.

#include <catch2/catch.hpp>

#include <omp.h>

#include <cmath>
#include <set>
#include <vector>

#include <sphaml/sphaml.hpp>

#include "test_support.hpp"

using namespace sphaml;

namespace {

using matrix_t = sparse::csr_matrix<double, std::int32_t>;

sph::linear_system<double, std::int32_t> brookshaw_cube(std::int64_t np, double eta)
{
    auto p = sph::make_uniform_lattice<double, 3>(np);
    sph::apply_canonical_disorder(p, {eta, 3});
    return sph::assemble_poisson(p, scene::c2_trigonometric<double, 3>{},
                                 sph::brookshaw_laplacian<sph::quintic_spline<double, 3>>{});
}

/// The path graph 0 - 1 - ... - (n-1) as a strength graph: S_i = {i-1, i+1}.
aml::strength_graph<std::int32_t> chain(std::int32_t n)
{
    aml::strength_graph<std::int32_t> g;
    g.s_ptr.push_back(0);
    for (std::int32_t i = 0; i < n; ++i) {
        if (i > 0) g.s.push_back(i - 1);
        if (i + 1 < n) g.s.push_back(i + 1);
        g.s_ptr.push_back(static_cast<std::int64_t>(g.s.size()));
    }
    g.build_transpose();
    return g;
}

double row_sum(const matrix_t& m, std::int32_t i)
{
    double s = 0.0;
    for (auto k = m.row_ptr()[i]; k < m.row_ptr()[i + 1]; ++k) s += m.values()[k];
    return s;
}

} // namespace

TEST_CASE("distance-two strength: C points coupled directly or through one F point", "[aml][aggressive]")
{
    // 0 1 2 3 4 5 6 with C = {0, 2, 3, 6}: 0 ~ 2 through F 1, 2 ~ 3 directly, 3 ~ 6 not (two F between).
    const auto g = chain(7);
    const aml::cf_splitting cf{1, 0, 1, 1, 0, 0, 1};
    const auto g2 = aml::distance_two_strength(g, cf);
    REQUIRE(g2.size() == 4);
    auto row = [&](std::int32_t r) {
        return std::vector<std::int32_t>(g2.s.begin() + g2.s_ptr[r], g2.s.begin() + g2.s_ptr[r + 1]);
    };
    CHECK(row(0) == std::vector<std::int32_t>{1});    // C 0: C 2 through F 1
    CHECK(row(1) == std::vector<std::int32_t>{0, 2}); // C 2: C 0 through F 1, C 3 directly
    CHECK(row(2) == std::vector<std::int32_t>{1});    // C 3: C 2 directly; F 4's other neighbour 5 is F
    CHECK(row(3).empty());                            // C 6: only F 5, whose neighbours are F 4 and C 6
    // C 6 has no distance-two coupling, so the second stage keeps it C (its F neighbour needs it).
    const auto final_cf = aml::aggressive_second_stage(g, cf);
    CHECK(final_cf[6] == aml::coarse_point);
    for (std::size_t i = 0; i < cf.size(); ++i)
        if (cf[i] == aml::fine_point) CHECK(final_cf[i] == aml::fine_point);
}

TEST_CASE("aggressive second stage on the 3D Brookshaw matrix: a subset of the first C points, an independent set "
          "in the distance-two graph, far fewer points",
          "[aml][aggressive][3d]")
{
    for (double eta : {0.0, 0.499999}) {
        const auto sys = brookshaw_cube(12, eta);
        const auto g = aml::classical_strength::build(sys.matrix, {});
        const auto first = aml::pmis_split::split(sys.matrix, g, {});
        const auto cf = aml::aggressive_second_stage(g, first);
        const auto g2 = aml::distance_two_strength(g, first);
        std::vector<std::int32_t> fine_of_coarse;
        for (std::size_t i = 0; i < first.size(); ++i)
            if (first[i] == aml::coarse_point) fine_of_coarse.push_back(static_cast<std::int32_t>(i));
        std::int64_t c2 = 0;
        for (std::size_t i = 0; i < cf.size(); ++i) {
            if (cf[i] == aml::coarse_point) {
                REQUIRE(first[i] == aml::coarse_point);
                ++c2;
            }
        }
        // PMIS on S2: no two final C points depend on each other both ways (the first one taken
        // makes the other F), and every first-stage C point made F depends strongly (in S2) on a
        // final C point. S2 is not symmetric, so a one-way C–C coupling may remain.
        std::set<std::pair<std::int32_t, std::int32_t>> edges;
        for (std::int32_t r = 0; r < g2.size(); ++r)
            for (auto k = g2.s_ptr[r]; k < g2.s_ptr[r + 1]; ++k) edges.emplace(r, g2.s[k]);
        for (std::int32_t r = 0; r < g2.size(); ++r) {
            const bool is_c = cf[fine_of_coarse[r]] == aml::coarse_point;
            bool has_c = false;
            for (auto k = g2.s_ptr[r]; k < g2.s_ptr[r + 1]; ++k) {
                const bool nb_c = cf[fine_of_coarse[g2.s[k]]] == aml::coarse_point;
                if (is_c && nb_c) CHECK(edges.count({g2.s[k], r}) == 0);
                has_c = has_c || nb_c;
            }
            if (!is_c) CHECK(has_c);
        }
        const auto c1 = aml::count_coarse(first);
        INFO("eta " << eta << ": " << sys.matrix.rows() << " -> " << c1 << " -> " << c2);
        CHECK(c2 > 0);
        CHECK(c2 * 3 < c1); // the second stage removes most of the first C points
    }
}

TEST_CASE("multipass interpolation: passes by strong distance to C, pass 1 is direct interpolation, constants kept "
          "where A's rows sum to zero",
          "[aml][aggressive][3d]")
{
    const auto sys = brookshaw_cube(16, 0.499999);
    const auto& a = sys.matrix;
    const auto g = aml::classical_strength::build(a, {});
    const auto cf = aml::aggressive_second_stage(g, aml::pmis_split::split(a, g, {}));
    const auto pass = aml::multipass_interpolation::passes(g, cf);
    std::int64_t deeper = 0;
    for (std::int32_t i = 0; i < a.rows(); ++i) {
        if (cf[i] == aml::coarse_point) {
            CHECK(pass[i] == 0);
            continue;
        }
        // The first pass after one of its strong couplings was assigned, none assigned sooner.
        std::int64_t nearest = -1;
        for (auto k = g.s_ptr[i]; k < g.s_ptr[i + 1]; ++k) {
            const auto q = pass[g.s[k]];
            if (q >= 0 && (nearest < 0 || q < nearest)) nearest = q;
        }
        if (pass[i] < 0) CHECK(nearest < 0);
        else CHECK(nearest == pass[i] - 1);
        deeper += pass[i] >= 2;
    }
    CHECK(deeper > 0); // the test reaches the multipass rows

    aml::multipass_interpolation::params untruncated;
    untruncated.max_elements = 0;
    const auto p = aml::multipass_interpolation::build(a, g, cf, untruncated);
    const auto d = aml::direct_interpolation::build(a, g, cf, {});
    REQUIRE(p.rows() == a.rows());
    REQUIRE(p.cols() == static_cast<std::int32_t>(aml::count_coarse(cf)));
    std::int64_t kept = 0;
    for (std::int32_t i = 0; i < a.rows(); ++i) {
        const auto b = p.row_ptr()[i], e = p.row_ptr()[i + 1];
        if (pass[i] <= 1) { // C rows and pass 1 equal direct interpolation's, entry for entry
            REQUIRE(e - b == d.row_ptr()[i + 1] - d.row_ptr()[i]);
            for (auto k = b; k < e; ++k) {
                const auto kd = d.row_ptr()[i] + (k - b);
                CHECK(p.col_idx()[k] == d.col_idx()[kd]);
                CHECK(p.values()[k] == Approx(d.values()[kd]).epsilon(1e-13));
            }
        }
        // A row of A with zero sum interpolates constants, so P's row sums to one (C and F).
        if (pass[i] >= 0 && std::abs(row_sum(a, i)) < 1e-12 * a.diagonal_value(i) && pass[i] <= 2) {
            bool inner = true; // and so do the rows it builds on
            for (auto k = g.s_ptr[i]; k < g.s_ptr[i + 1]; ++k)
                inner = inner && std::abs(row_sum(a, g.s[k])) < 1e-12 * a.diagonal_value(g.s[k]);
            if (inner) {
                CHECK(row_sum(p, i) == Approx(1.0).epsilon(1e-12));
                ++kept;
            }
        }
    }
    CHECK(kept > 100);

    // Truncated to 4 weights a row (the default), the row sums are unchanged.
    const auto p4 = aml::multipass_interpolation::build(a, g, cf, {});
    for (std::int32_t i = 0; i < a.rows(); ++i) {
        CHECK(p4.row_ptr()[i + 1] - p4.row_ptr()[i] <= 4);
        if (pass[i] == 1) CHECK(row_sum(p4, i) == Approx(row_sum(p, i)).epsilon(1e-12));
    }
}

TEST_CASE("aggressive hierarchy: AML-CG equals a direct solve in 2D and 3D, with fewer coarse points, the same at 1 "
          "and 2 threads",
          "[aml][aggressive][3d]")
{
    using policies = aml::with_smoother<smoother::hybrid_gauss_seidel>;
    struct pmis_policies : policies {
        using split = aml::pmis_split;
        using interpolation = aml::extended_i_interpolation;
    };
    using hierarchy_t = aml::hierarchy<double, std::int32_t, pmis_policies>;
    auto solve = [](const matrix_t& a, const std::vector<double>& b, int aggressive_levels, int threads,
                    std::vector<double>& x) {
        const int before = omp_get_max_threads();
        omp_set_num_threads(threads);
        hierarchy_t::params prm;
        prm.aggressive_levels = aggressive_levels;
        prm.coarse_size = 16;
        const hierarchy_t h(a, prm);
        x.assign(b.size(), 0.0);
        solver::cg_params cp;
        cp.stopping.tolerance = 1e-12;
        const auto rep =
            solver::conjugate_gradient(a, b, x, solver::aml_preconditioner<hierarchy_t>{h, {aml::cycle_type::V, 1, 1, true}}, cp);
        omp_set_num_threads(before);
        REQUIRE(rep.converged());
        return std::make_pair(h.report(), rep.iterations);
    };
    auto check = [&](const sph::linear_system<double, std::int32_t>& sys) {
        const auto ref = test_support::direct_solve(sys.matrix, sys.rhs);
        std::vector<double> x0, x1;
        const auto [plain, plain_its] = solve(sys.matrix, sys.rhs, 0, 2, x0);
        const auto [agg, agg_its] = solve(sys.matrix, sys.rhs, 1, 2, x1);
        CHECK(test_support::relative_difference(x1, ref) < 1e-10);
        // The splitting and P do not depend on the thread count.
        hierarchy_t::params prm;
        prm.aggressive_levels = 1;
        const int before = omp_get_max_threads();
        omp_set_num_threads(1);
        const hierarchy_t h1(sys.matrix, prm);
        omp_set_num_threads(2);
        const hierarchy_t h2(sys.matrix, prm);
        omp_set_num_threads(before);
        CHECK(h1.prolongation(0).col_idx() == h2.prolongation(0).col_idx());
        CHECK(h1.prolongation(0).values() == h2.prolongation(0).values());
        REQUIRE(agg.levels.size() >= 2);
        CHECK(agg.levels[1].rows * 2 < plain.levels[1].rows);
        CHECK(agg.operator_complexity < plain.operator_complexity);
        CHECK(agg_its <= 3 * plain_its);
    };
    SECTION("3D Brookshaw, uniform and disordered")
    {
        check(brookshaw_cube(12, 0.0));
        check(brookshaw_cube(12, 0.499999));
    }
    SECTION("2D Brookshaw, disordered")
    {
        check(sph::assemble_poisson(test_support::particles(48, 0.499999), scene::c1_polynomial<>{},
                                    sph::brookshaw_laplacian<>{}));
    }
}

TEST_CASE("aggressive hierarchy: refresh with the same values reproduces the setup, and bad parameters are named",
          "[aml][aggressive][errors]")
{
    const auto sys = brookshaw_cube(10, 0.3);
    aml::hierarchy<double>::params prm;
    prm.aggressive_levels = 2;
    aml::hierarchy<double> h(sys.matrix, prm);
    const auto p0 = h.prolongation(0), p1 = h.prolongation(1);
    h.refresh(sys.matrix, true); // recomputes P by the aggressive levels' own policy
    CHECK(h.prolongation(0).values() == p0.values());
    CHECK(h.prolongation(1).col_idx() == p1.col_idx());
    CHECK(h.prolongation(1).values() == p1.values());

    prm.aggressive_levels = -1;
    REQUIRE_THROWS_AS(aml::hierarchy<double>(sys.matrix, prm), invalid_parameter);
    REQUIRE_THROWS_WITH(aml::hierarchy<double>(sys.matrix, prm), Catch::Matchers::Contains("aggressive_levels = -1"));
    prm.aggressive_levels = 1;
    prm.aggressive_interpolation.max_elements = -2;
    REQUIRE_THROWS_WITH(aml::hierarchy<double>(sys.matrix, prm),
                        Catch::Matchers::Contains("multipass_interpolation: max_elements = -2"));
}
