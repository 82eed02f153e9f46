// Particles as SPH codes hold them: per-particle volumes and smoothing lengths (uniform ones
// give the uniform matrices bit for bit; refined layouts keep the least-squares operator's
// order), and the user's own neighbour lists (the same system as sphaml's search; bad lists
// refused by name).

#include <catch2/catch.hpp>

#include <cmath>
#include <numeric>

#include "test_support.hpp"

using namespace sphaml;

namespace {

auto smooth_psi = [](const auto& x) {
    using std::cos;
    using std::sin;
    return sin(2.0 * x[0] + 0.5) * cos(1.5 * x[1]) + x[0] * x[1];
};
auto unit_k = [](const auto&) { return 1.0; };
using smooth_scene = scene::manufactured_solution<double, 2, decltype(smooth_psi), decltype(unit_k)>;

template <class Scalar, class Index>
bool same_matrix(const sparse::csr_matrix<Scalar, Index>& a, const sparse::csr_matrix<Scalar, Index>& b)
{
    return a.row_ptr() == b.row_ptr() && a.col_idx() == b.col_idx() && a.values() == b.values();
}

template <int Dim>
sph::particle_set<double, Dim> with_uniform_fields(sph::particle_set<double, Dim> p, double kappa)
{
    double v = 1.0;
    for (int a = 0; a < Dim; ++a) v *= p.spacing();
    p.set_volumes(std::vector<double>(p.size(), v));
    p.set_smoothing_lengths(std::vector<double>(p.size(), kappa * p.spacing()));
    return p;
}

double l_inf_error_refined(std::int64_t np, int ratio, double eta, bool lsq, int* iterations = nullptr)
{
    sph::refined_lattice_params prm;
    prm.ratio = ratio;
    prm.eta = eta;
    const auto p = sph::make_refined_lattice<double, 2>(np, prm);
    const smooth_scene s("refined", smooth_psi, unit_k, false);
    const auto sys = lsq ? sph::assemble_poisson(p, s, sph::least_squares_laplacian<>{})
                         : sph::assemble_poisson(p, s, sph::brookshaw_laplacian<>{});
    std::vector<double> psi;
    const auto rep = solve(sys, psi);
    REQUIRE(rep.converged());
    if (iterations) *iterations = rep.iterations;
    // the stated rule, on the residual recomputed here
    std::vector<double> r;
    sparse::residual(sys.matrix, sys.rhs, psi, r);
    const bool by_tolerance = sparse::norm2(r) <= poisson_solver_options{}.tolerance * sparse::norm2(sys.rhs) * (1 + 1e-9);
    CHECK((by_tolerance || rep.message.find("attainable accuracy") != std::string::npos));
    return scene::measure_error(p, sys, s, psi).linf;
}

} // namespace

TEST_CASE("uniform per-particle volumes and smoothing lengths give the uniform matrices bit for bit",
          "[sph][fields]")
{
    const smooth_scene s("smooth", smooth_psi, unit_k, false);
    for (const double eta : {0.0, 0.3}) {
        const auto plain = test_support::particles(24, eta, 3);
        const auto fielded = with_uniform_fields(plain, 1.0);
        CHECK(same_matrix(sph::assemble_poisson(plain, s, sph::brookshaw_laplacian<>{}).matrix,
                          sph::assemble_poisson(fielded, s, sph::brookshaw_laplacian<>{}).matrix));
        CHECK(same_matrix(sph::assemble_poisson(plain, s, sph::least_squares_laplacian<>{}).matrix,
                          sph::assemble_poisson(fielded, s, sph::least_squares_laplacian<>{}).matrix));
        // κ = 1.2 set as the particles' h equals the operator's κ = 1.2
        const auto wide = with_uniform_fields(plain, 1.2);
        CHECK(same_matrix(sph::assemble_poisson(plain, s, sph::brookshaw_laplacian<>({1.2, 0.0})).matrix,
                          sph::assemble_poisson(wide, s, sph::brookshaw_laplacian<>{}).matrix));
    }
    auto cube = sph::make_uniform_lattice<double, 3>(8);
    sph::apply_canonical_disorder(cube, {0.3, 2});
    const auto psi3 = [](const auto& x) { using std::sin; return sin(x[0] + 2.0 * x[1]) * x[2]; };
    const scene::manufactured_solution<double, 3, decltype(psi3), decltype(unit_k)> s3("3D", psi3, unit_k, false);
    const auto cube_fields = with_uniform_fields(cube, 1.0);
    CHECK(same_matrix(sph::assemble_poisson(cube, s3, sph::brookshaw_laplacian<sph::quintic_spline<double, 3>>{}).matrix,
                      sph::assemble_poisson(cube_fields, s3, sph::brookshaw_laplacian<sph::quintic_spline<double, 3>>{}).matrix));
    CHECK(same_matrix(
        sph::assemble_poisson(cube, s3, sph::least_squares_laplacian<sph::quintic_spline<double, 3>>{}).matrix,
        sph::assemble_poisson(cube_fields, s3, sph::least_squares_laplacian<sph::quintic_spline<double, 3>>{}).matrix));
}

TEST_CASE("Brookshaw with per-particle volumes and smoothing lengths stays a symmetric M-matrix", "[sph][fields]")
{
    sph::refined_lattice_params prm;
    prm.eta = 0.3;
    const auto p = sph::make_refined_lattice<double, 2>(16, prm);
    const smooth_scene s("refined", smooth_psi, unit_k, false);
    const auto sys = sph::assemble_poisson(p, s, sph::brookshaw_laplacian<>{});
    const auto a = test_support::to_eigen(sys.matrix);
    const Eigen::SparseMatrix<double> at = a.transpose();
    CHECK((a - at).norm() <= 1e-13 * a.norm());
    for (std::int32_t i = 0; i < sys.matrix.rows(); ++i) {
        CHECK(sys.matrix.diagonal_value(i) > 0.0);
        double off = 0.0;
        bool couples_to_wall = false;
        for (auto k = sys.matrix.row_ptr()[i]; k < sys.matrix.row_ptr()[i + 1]; ++k)
            if (sys.matrix.col_idx()[k] != i) {
                CHECK(sys.matrix.values()[k] <= 0.0);
                off += sys.matrix.values()[k];
            }
        // a row without wall neighbours sums to zero (the operator annihilates constants)
        const std::size_t pi = sys.particle_of_unknown[static_cast<std::size_t>(i)];
        const auto x = p.point(pi);
        couples_to_wall = std::min({x[0], x[1], 1.0 - x[0], 1.0 - x[1]}) < 3.5 * p.spacing();
        if (!couples_to_wall) CHECK(std::abs(sys.matrix.diagonal_value(i) + off) <= 1e-12 * sys.matrix.diagonal_value(i));
    }
}

TEST_CASE("the least-squares operator is exact for quadratics on a refined layout with per-particle h",
          "[sph][fields]")
{
    auto quadratic = [](const auto& x) { return 1.0 + x[0] - 2.0 * x[1] + 3.0 * x[0] * x[0] + x[0] * x[1] - x[1] * x[1]; };
    const scene::manufactured_solution<double, 2, decltype(quadratic), decltype(unit_k)> s("quadratic", quadratic,
                                                                                             unit_k, false);
    for (const int ratio : {2, 4}) {
        sph::refined_lattice_params prm;
        prm.ratio = ratio;
        prm.eta = 0.3;
        const auto p = sph::make_refined_lattice<double, 2>(16, prm);
        const auto sys = sph::assemble_poisson(p, s, sph::least_squares_laplacian<>{});
        INFO("ratio " << ratio);
        CHECK(test_support::scaled_residual(p, sys, s) < 1e-11);
    }
}

TEST_CASE("the least-squares rows of particles with volumes are scaled by V_i / mean V, the solution unchanged",
          "[sph][fields]")
{
    sph::refined_lattice_params prm;
    prm.eta = 0.3;
    const auto p = sph::make_refined_lattice<double, 2>(12, prm);
    std::vector<bool> wall(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) wall[i] = p.is_boundary(i);
    sph::particle_set<double, 2> h_only(p.coordinates(), wall, p.spacing());
    h_only.set_smoothing_lengths(p.smoothing_lengths());
    const smooth_scene s("refined", smooth_psi, unit_k, false);
    const auto scaled = sph::assemble_poisson(p, s, sph::least_squares_laplacian<>{});
    const auto plain = sph::assemble_poisson(h_only, s, sph::least_squares_laplacian<>{});
    REQUIRE(scaled.matrix.row_ptr() == plain.matrix.row_ptr());
    REQUIRE(scaled.matrix.col_idx() == plain.matrix.col_idx());
    const auto& v = p.volumes();
    const double mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
    double worst = 0.0;
    for (std::int32_t k = 0; k < scaled.matrix.rows(); ++k) {
        const double f = v[scaled.particle_of_unknown[static_cast<std::size_t>(k)]] / mean;
        for (auto q = scaled.matrix.row_ptr()[k]; q < scaled.matrix.row_ptr()[k + 1]; ++q)
            worst = std::max(worst, std::abs(scaled.matrix.values()[q] - f * plain.matrix.values()[q]) /
                                        std::abs(f * plain.matrix.values()[q]));
        worst = std::max(worst, std::abs(scaled.rhs[k] - f * plain.rhs[k]) / (std::abs(f * plain.rhs[k]) + 1e-300));
    }
    CHECK(worst < 1e-14);
    CHECK(v.front() != v.back()); // a real test: two volumes
    const auto a = test_support::direct_solve(scaled.matrix, scaled.rhs);
    const auto b = test_support::direct_solve(plain.matrix, plain.rhs);
    double diff = 0.0, size = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k) {
        diff = std::max(diff, std::abs(a[k] - b[k]));
        size = std::max(size, std::abs(b[k]));
    }
    CHECK(diff <= 1e-12 * size);
}

TEST_CASE("refined layouts: least squares second order in Linf at 2:1 and 4:1 with disorder", "[sph][fields][order]")
{
    for (const int ratio : {2, 4}) {
        const double e16 = l_inf_error_refined(16, ratio, 0.3, true), e32 = l_inf_error_refined(32, ratio, 0.3, true);
        INFO("ratio " << ratio << ": Linf " << e16 << " -> " << e32);
        CHECK(std::log2(e16 / e32) > 1.8);
    }
}

TEST_CASE("the user's neighbour lists give the system of sphaml's search", "[sph][neighbours]")
{
    const smooth_scene s("smooth", smooth_psi, unit_k, false);
    const auto p = test_support::particles(20, 0.3, 5);
    const sph::brookshaw_laplacian<> op{};
    auto prepared = op;
    prepared.prepare(p.spacing());
    // a Verlet list with a skin of 20 %: the pairs beyond the support are dropped
    const auto lists = sph::find_neighbour_lists(p, 1.2 * prepared.support_radius());
    for (const bool lsq : {false, true}) {
        const auto searched = lsq ? sph::assemble_poisson(p, s, sph::least_squares_laplacian<>{})
                                  : sph::assemble_poisson(p, s, op);
        const auto given = lsq ? sph::assemble_poisson(p, s, sph::least_squares_laplacian<>{}, {}, lists)
                               : sph::assemble_poisson(p, s, op, {}, lists);
        REQUIRE(searched.matrix.row_ptr() == given.matrix.row_ptr());
        REQUIRE(searched.matrix.col_idx() == given.matrix.col_idx());
        double diff = 0.0, size = 0.0;
        for (std::size_t k = 0; k < searched.matrix.values().size(); ++k) {
            diff = std::max(diff, std::abs(searched.matrix.values()[k] - given.matrix.values()[k]));
            size = std::max(size, std::abs(searched.matrix.values()[k]));
        }
        CHECK(diff <= 1e-12 * size); // the sums run in the lists' order
    }
    // per-particle h with lists: the same as the search
    sph::refined_lattice_params rp;
    const auto refined = sph::make_refined_lattice<double, 2>(12, rp);
    const double reach = 3.0 * *std::max_element(refined.smoothing_lengths().begin(), refined.smoothing_lengths().end());
    const auto refined_lists = sph::find_neighbour_lists(refined, reach);
    const auto a = sph::assemble_poisson(refined, s, op);
    const auto b = sph::assemble_poisson(refined, s, op, {}, refined_lists);
    CHECK(a.matrix.col_idx() == b.matrix.col_idx());
}

TEST_CASE("bad neighbour lists and per-particle fields are refused by name", "[sph][neighbours][errors]")
{
    const smooth_scene s("smooth", smooth_psi, unit_k, false);
    const auto p = test_support::particles(10, 0.0);
    auto op = sph::brookshaw_laplacian<>{};
    op.prepare(p.spacing());
    const auto lists = sph::find_neighbour_lists(p, op.support_radius());
    using Catch::Matchers::Contains;

    auto short_lists = lists;
    short_lists.offsets.pop_back();
    CHECK_THROWS_WITH(sph::assemble_poisson(p, s, op, {}, short_lists), Contains("offsets for"));

    auto out_of_range = lists;
    out_of_range.indices[3] = static_cast<std::int64_t>(p.size());
    CHECK_THROWS_WITH(sph::assemble_poisson(p, s, op, {}, out_of_range), Contains("index " + std::to_string(p.size())));

    // drop one pair from one side only: not symmetric
    auto one_sided = lists;
    const std::size_t i = 60;
    const auto j = one_sided.indices[static_cast<std::size_t>(one_sided.offsets[i])];
    one_sided.indices[static_cast<std::size_t>(one_sided.offsets[i])] = static_cast<std::int64_t>(i); // i itself: skipped
    CHECK_THROWS_WITH(sph::assemble_poisson(p, s, op, {}, one_sided),
                      Contains("is in the list of " + std::to_string(j)) && Contains("expected symmetric lists"));

    // drop the pair from both sides: symmetric but incomplete
    sph::neighbour_lists missing;
    missing.offsets.push_back(0);
    for (std::size_t a = 0; a < p.size(); ++a) {
        lists.for_each(a, [&](std::size_t b) {
            if (!((a == i && b == static_cast<std::size_t>(j)) || (b == i && a == static_cast<std::size_t>(j))))
                missing.indices.push_back(static_cast<std::int64_t>(b));
        });
        missing.offsets.push_back(static_cast<std::int64_t>(missing.indices.size()));
    }
    CHECK_THROWS_WITH(sph::assemble_poisson(p, s, op, {}, missing), Contains("is not in the neighbour list of"));
    sph::assembly_params trusting;
    trusting.check_neighbour_lists = false;
    CHECK_NOTHROW(sph::assemble_poisson(p, s, op, trusting, missing));

    auto q = p;
    CHECK_THROWS_WITH(q.set_volumes(std::vector<double>(p.size() - 1, 0.01)), Contains("values for"));
    std::vector<double> v(p.size(), 0.01);
    v[7] = -1.0;
    CHECK_THROWS_WITH(q.set_volumes(v), Contains("volume of particle 7 is -1"));
    std::vector<double> h(p.size(), 0.1);
    h[4] = std::nan("");
    CHECK_THROWS_WITH(q.set_smoothing_lengths(h), Contains("smoothing length of particle 4 is nan"));
    CHECK_THROWS_AS((sph::make_refined_lattice<double, 2>(10, {2, 0.3, 0.75})), invalid_parameter); // 0.3 * 10 not a line
    CHECK_THROWS_AS((sph::make_refined_lattice<double, 2>(8, {0, 0.25, 0.75})), invalid_parameter);
}
