// The cell list finds exactly the brute-force neighbour pairs (r < radius), on disordered
// particles and on a random cloud.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <utility>

#include <sphaml/core/error.hpp>
#include <sphaml/sph/canonical_disorder.hpp>
#include <sphaml/sph/cell_list.hpp>
#include <sphaml/sph/lattice.hpp>

namespace {

using pair_set = std::set<std::pair<std::size_t, std::size_t>>;

pair_set brute_force(const std::vector<double>& x, const std::vector<double>& y, double radius)
{
    pair_set s;
    for (std::size_t i = 0; i < x.size(); ++i)
        for (std::size_t j = 0; j < x.size(); ++j)
            if (i != j && (x[i] - x[j]) * (x[i] - x[j]) + (y[i] - y[j]) * (y[i] - y[j]) < radius * radius)
                s.emplace(i, j);
    return s;
}

pair_set cell_search(const std::vector<double>& x, const std::vector<double>& y, double radius)
{
    const sphaml::sph::cell_list<double> cells({x, y}, radius);
    pair_set s;
    for (std::size_t i = 0; i < x.size(); ++i)
        cells.for_each_neighbour({x[i], y[i]}, [&](std::size_t j, const sphaml::sph::point<double, 2>& d, double r2) {
            CHECK(d[0] == x[i] - x[j]);
            CHECK(d[1] == y[i] - y[j]);
            CHECK(r2 == d[0] * d[0] + d[1] * d[1]);
            CHECK(r2 < radius * radius);
            if (j != i) s.emplace(i, j);
        });
    return s;
}

} // namespace

TEST_CASE("cell list equals brute force on disordered particles", "[neighbours]")
{
    auto p = sphaml::sph::make_uniform_lattice<double>(16); // 289 particles
    sphaml::sph::apply_canonical_disorder(p, {0.499999, 9});
    for (double kappa : {1.0, 1.5, 2.0}) {
        const double radius = 3.0 * kappa * p.spacing();
        const auto expected = brute_force(p.x(), p.y(), radius);
        CHECK(cell_search(p.x(), p.y(), radius) == expected);
        CHECK(expected.size() > 20 * p.size()); // a real test: ~25+ neighbours each
    }
}

TEST_CASE("cell list equals brute force on a clustered random cloud", "[neighbours]")
{
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<double> x, y;
    for (int i = 0; i < 300; ++i) {
        const double s = i < 150 ? 0.05 : 3.0; // a dense cluster and a sparse spread
        x.push_back(s * u(rng));
        y.push_back(s * u(rng) - 1.0);
    }
    for (double radius : {0.01, 0.1, 0.7}) CHECK(cell_search(x, y, radius) == brute_force(x, y, radius));
}

TEST_CASE("cell list rejects a radius that is not positive and finite", "[neighbours][errors]")
{
    std::vector<double> x{0.0, 1.0}, y{0.0, 0.0};
    CHECK_THROWS_AS(sphaml::sph::cell_list<double>({x, y}, 0.0), sphaml::invalid_parameter);
    CHECK_THROWS_AS(sphaml::sph::cell_list<double>({x, y}, -1.0), sphaml::invalid_parameter);
    CHECK_THROWS_AS(sphaml::sph::cell_list<double>({x, y}, INFINITY), sphaml::invalid_parameter);
}
