// PMIS and HMIS splittings: their defining properties, independence of the thread count,
// and AML with them reproducing the direct solve.

#include <catch2/catch.hpp>

#include <omp.h>

#include <algorithm>
#include <map>
#include <set>
#include <utility>
#include <vector>

#include "test_support.hpp"

using namespace sphaml;
using test_support::brookshaw_system;
using test_support::direct_solve;
using test_support::relative_difference;
using test_support::thread_count_guard;

namespace {


template <class Split>
aml::cf_splitting split_with(const sparse::csr_matrix<double, std::int32_t>& a,
                             const aml::strength_graph<std::int32_t>& g, const typename Split::params& prm, int threads)
{
    thread_count_guard guard;
    omp_set_num_threads(threads);
    return Split::split(a, g, prm);
}

/// Every point with strong couplings is C or depends strongly on a C point (what Eq. 27 and
/// extended+i interpolation need), and both kinds of point occur.
void check_every_f_has_a_strong_c(const aml::strength_graph<std::int32_t>& g, const aml::cf_splitting& cf)
{
    std::int64_t nc = 0;
    for (std::int64_t i = 0; i < g.size(); ++i) {
        nc += cf[i] == aml::coarse_point;
        REQUIRE((cf[i] == aml::coarse_point || cf[i] == aml::fine_point));
        if (cf[i] == aml::coarse_point || g.s_ptr[i + 1] == g.s_ptr[i]) continue;
        bool strong_c = false;
        for (auto k = g.s_ptr[i]; k < g.s_ptr[i + 1]; ++k) strong_c |= cf[g.s[k]] == aml::coarse_point;
        INFO("F point " << i);
        REQUIRE(strong_c);
    }
    CHECK(nc > 0);
    CHECK(nc < g.size());
}

} // namespace

TEST_CASE("PMIS: every F depends on a C, no C depends on a heavier C, same at 1 and 2 threads", "[aml][split][pmis]")
{
    for (const double eta : {0.0, 0.499999}) {
        INFO("eta = " << eta);
        const auto sys = brookshaw_system(64, eta, scene::c1_polynomial<double>{});
        const auto g = aml::classical_strength::build(sys.matrix, {});
        const auto cf = split_with<aml::pmis_split>(sys.matrix, g, {}, 1);
        REQUIRE(split_with<aml::pmis_split>(sys.matrix, g, {}, 2) == cf);
        check_every_f_has_a_strong_c(g, cf);
        // A C point i that depends strongly on a C point j was chosen first, while j was an
        // undecided neighbour: so its weight |S_i^T| + rand_i is the larger one.
        auto weight = [&](std::int64_t i) {
            return static_cast<double>(g.st_ptr[i + 1] - g.st_ptr[i]) + aml::detail::pmis_tie_breaker(i);
        };
        for (std::int64_t i = 0; i < g.size(); ++i) {
            if (cf[i] != aml::coarse_point) continue;
            for (auto k = g.s_ptr[i]; k < g.s_ptr[i + 1]; ++k)
                if (cf[g.s[k]] == aml::coarse_point) REQUIRE(weight(i) > weight(g.s[k]));
        }
        // PMIS coarsens harder than Ruge-Stueben
        const auto rs = aml::ruge_stueben_split::split(sys.matrix, g, {});
        CHECK(aml::count_coarse(cf) < aml::count_coarse(rs));
    }
}

TEST_CASE("HMIS: one block keeps the Ruge-Stueben first pass; blocks give the same result at any thread count",
          "[aml][split][hmis]")
{
    for (const double eta : {0.0, 0.499999}) {
        INFO("eta = " << eta);
        const auto sys = brookshaw_system(64, eta, scene::c1_polynomial<double>{});
        const auto g = aml::classical_strength::build(sys.matrix, {});
        const auto first = aml::ruge_stueben_split::first_pass(g, aml::ruge_stueben_split::tie_break::last_changed);
        aml::hmis_split::params one_block;
        one_block.block_rows = sys.matrix.rows();
        const auto whole = split_with<aml::hmis_split>(sys.matrix, g, one_block, 1);
        for (std::size_t i = 0; i < whole.size(); ++i)
            if (first[i] == aml::coarse_point) REQUIRE(whole[i] == aml::coarse_point);
        check_every_f_has_a_strong_c(g, whole);
        aml::hmis_split::params blocks;
        blocks.block_rows = 500;
        const auto cf = split_with<aml::hmis_split>(sys.matrix, g, blocks, 1);
        REQUIRE(split_with<aml::hmis_split>(sys.matrix, g, blocks, 2) == cf);
        check_every_f_has_a_strong_c(g, cf);
    }
}

namespace {
template <class Split>
struct split_policies : aml::paper_policies {
    using split = Split;
    using interpolation = aml::extended_i_interpolation;
};
} // namespace

TEMPLATE_TEST_CASE("AML with PMIS or HMIS and extended+i interpolation reproduces the direct solve", "[aml][split]",
                   aml::pmis_split, aml::hmis_split)
{
    for (const double eta : {0.0, 0.499999}) {
        INFO("eta = " << eta);
        const auto sys = brookshaw_system(64, eta, scene::c1_polynomial<double>{});
        const aml::hierarchy<double, std::int32_t, split_policies<TestType>> h(sys.matrix);
        std::vector<double> x(sys.rhs.size(), 0.0);
        const auto rep = test_support::aml_solve_to_residual(h, sys.rhs, x, 1e-10);
        INFO(rep.iterations << " cycles, factor " << rep.convergence_factor);
        REQUIRE(rep.converged());
        CHECK(rep.convergence_factor < 0.5);
        CHECK(relative_difference(x, direct_solve(sys.matrix, sys.rhs)) < 1e-8);
    }
}

TEST_CASE("run-time selectable policies build the same hierarchy as the static ones", "[aml][policies]")
{
    const auto sys = brookshaw_system(32, 0.499999, scene::c1_polynomial<double>{});
    using selectable = aml::selectable_policies<smoother::gauss_seidel>;
    aml::hierarchy<double, std::int32_t, selectable>::params prm;
    prm.split.kind = aml::split_kind::hmis;
    prm.split.hmis.block_rows = 300;
    prm.interpolation.kind = aml::interpolation_kind::extended_i;
    const aml::hierarchy<double, std::int32_t, selectable> chosen(sys.matrix, prm);
    aml::hierarchy<double, std::int32_t, split_policies<aml::hmis_split>>::params fixed_prm;
    fixed_prm.split.block_rows = 300;
    const aml::hierarchy<double, std::int32_t, split_policies<aml::hmis_split>> fixed(sys.matrix, fixed_prm);
    REQUIRE(chosen.levels() == fixed.levels());
    REQUIRE(chosen.levels() > 2);
    for (std::size_t l = 0; l < chosen.levels(); ++l) {
        CHECK(chosen.level_matrix(l).col_idx() == fixed.level_matrix(l).col_idx());
        CHECK(chosen.level_matrix(l).values() == fixed.level_matrix(l).values());
    }
    // and a different choice gives a different hierarchy
    prm.split.kind = aml::split_kind::ruge_stueben;
    const aml::hierarchy<double, std::int32_t, selectable> rs(sys.matrix, prm);
    CHECK(rs.level_matrix(1).rows() != chosen.level_matrix(1).rows());
}

namespace {
/// Extended+i weights evaluated from their definition (De Sterck et al. 2008, Eq. in the
/// header of extended_i_interpolation.hpp) with dense look-ups and nothing shared with the
/// library's implementation: the oracle for its row-by-row assembly. Returns P with fine
/// column indices (C point j ↦ column j), untruncated.
std::vector<std::vector<std::pair<std::int32_t, double>>> extended_i_by_definition(
    const sparse::csr_matrix<double, std::int32_t>& a, const aml::strength_graph<std::int32_t>& g,
    const aml::cf_splitting& cf)
{
    const std::int32_t n = a.rows();
    auto is_c = [&](std::int32_t j) { return cf[j] == aml::coarse_point; };
    auto bar = [&](std::int32_t k, std::int32_t l) {
        const double x = a.coeff(k, l);
        return (x < 0.0) != (a.coeff(k, k) < 0.0) ? x : 0.0;
    };
    std::vector<std::vector<std::pair<std::int32_t, double>>> p(static_cast<std::size_t>(n));
    for (std::int32_t i = 0; i < n; ++i) {
        if (is_c(i)) {
            p[i].emplace_back(i, 1.0);
            continue;
        }
        std::set<std::int32_t> c_hat, f_strong;
        for (auto k = g.s_ptr[i]; k < g.s_ptr[i + 1]; ++k) {
            const auto j = g.s[k];
            if (is_c(j)) c_hat.insert(j);
            else {
                f_strong.insert(j);
                for (auto m = g.s_ptr[j]; m < g.s_ptr[j + 1]; ++m)
                    if (is_c(g.s[m])) c_hat.insert(g.s[m]);
            }
        }
        if (c_hat.empty()) continue;
        std::map<std::int32_t, double> numerator;
        double diag = a.coeff(i, i);
        for (std::int32_t j = 0; j < n; ++j) { // every column of row i, stored or not
            const double aij = a.coeff(i, j);
            if (j == i || aij == 0.0) continue;
            if (c_hat.count(j)) numerator[j] += aij;
            else if (f_strong.count(j)) {
                double denom = bar(j, i);
                for (const auto l : c_hat) denom += bar(j, l);
                if (denom == 0.0) {
                    diag += aij;
                    continue;
                }
                for (const auto l : c_hat) numerator[l] += aij * bar(j, l) / denom;
                diag += aij * bar(j, i) / denom;
            } else {
                diag += aij; // weak and outside Ĉ_i
            }
        }
        if (diag == 0.0) continue;
        for (const auto& [j, w] : numerator)
            if (w != 0.0) p[i].emplace_back(j, -w / diag);
    }
    return p;
}
} // namespace

TEST_CASE("extended+i weights equal their definition evaluated densely", "[aml][interpolation]")
{
    const auto c1 = scene::c1_polynomial<double>{};
    struct named {
        const char* name;
        sph::linear_system<double, std::int32_t> sys;
    };
    const named cases[] = {
        {"Brookshaw, eta 0.499999 (symmetric)", brookshaw_system(20, 0.499999, c1)},
        {"Brookshaw, uniform", brookshaw_system(20, 0.0, c1)},
        {"least squares, eta 0.3 (not symmetric, entries of both signs)",
         sph::assemble_poisson(test_support::particles(20, 0.3), c1, sph::least_squares_laplacian<>{})},
    };
    for (const auto& c : cases) {
        INFO(c.name);
        const auto& a = c.sys.matrix;
        const auto g = aml::classical_strength::build(a, {});
        for (const bool hmis : {false, true}) {
            INFO((hmis ? "HMIS" : "Ruge-Stueben"));
            const auto cf = hmis ? aml::hmis_split::split(a, g, {}) : aml::ruge_stueben_split::split(a, g, {});
            aml::extended_i_interpolation::params prm;
            prm.truncation = 0.0;
            const auto p = aml::extended_i_interpolation::build(a, g, cf, prm);
            const auto ref = extended_i_by_definition(a, g, cf);
            const auto coarse = aml::detail::coarse_numbering<std::int32_t>(cf);
            REQUIRE(p.rows() == a.rows());
            std::int64_t f_rows_beyond_s = 0;
            for (std::int32_t i = 0; i < a.rows(); ++i) {
                INFO("row " << i);
                const auto begin = p.row_ptr()[i], end = p.row_ptr()[i + 1];
                REQUIRE(end - begin == static_cast<std::int64_t>(ref[i].size()));
                std::size_t m = 0;
                for (auto k = begin; k < end; ++k, ++m) {
                    CHECK(p.col_idx()[k] == coarse[ref[i][m].first]);
                    CHECK(p.values()[k] == Approx(ref[i][m].second).epsilon(1e-12).margin(1e-15));
                }
                // rows that interpolate from a C point outside S_i, reached through a strong F
                // neighbour: the part that is not standard interpolation is exercised
                if (cf[i] == aml::fine_point)
                    for (const auto& [j, w] : ref[i]) {
                        (void)w;
                        if (!std::binary_search(g.s.begin() + g.s_ptr[i], g.s.begin() + g.s_ptr[i + 1], j)) {
                            ++f_rows_beyond_s;
                            break;
                        }
                    }
            }
            CHECK(f_rows_beyond_s > 0);
        }
    }
}
