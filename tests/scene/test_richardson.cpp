// Repeated Richardson extrapolation at the sensors: synthetic sequences whose limit and orders
// are known, the error estimate against a known error, the flags on sequences that are not a
// power series, the refusals of mismatched sensor sets, and the sensors of a real solve.

#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <vector>

#include "test_support.hpp"

using namespace sphaml;
using Catch::Matchers::Contains;
using scene::richardson_orders;
using scene::richardson_params;
using samples = std::vector<scene::sensor_values<double, 2>>;

namespace {

/// Solutions on h = 1/8, 1/16, … at three sensors; sensor k has the value u(h, k).
samples sequence(int solutions, const std::function<double(double, int)>& u)
{
    samples seq;
    double h = 0.125;
    for (int g = 0; g < solutions; ++g, h /= 2.0) {
        scene::sensor_values<double, 2> s;
        s.spacing = h;
        for (int k = 0; k < 3; ++k) {
            s.points.push_back({0.25 * (k + 1), 0.5});
            s.values.push_back(u(h, k));
        }
        seq.push_back(s);
    }
    return seq;
}

const double limit[3] = {0.3, -1.7, 2.5};

} // namespace

TEST_CASE("given orders 2, 4, 6 recover the limit of an h^2, h^4, h^6 series after three levels", "[richardson]")
{
    // u(h) = u* + c1 h^2 + c2 h^4 + c3 h^6, different coefficients at each sensor.
    const auto u = [](double h, int k) {
        const double h2 = h * h;
        return limit[k] + (1.0 + k) * h2 - (3.0 - k) * h2 * h2 + 7.0 * h2 * h2 * h2;
    };
    richardson_params even;
    even.order_step = 2.0;
    const auto res = scene::richardson_extrapolate(sequence(5, u), even);
    REQUIRE(res.levels.size() == 5);
    CHECK(res.ratio == 2.0);
    for (int k = 0; k < 3; ++k) {
        // Three levels remove the three terms: the limit to round-off at every solution that has level 3.
        for (std::size_t g = 3; g < 5; ++g) CHECK(std::abs(res.levels[3].values[g][k] - limit[k]) < 1e-14);
        // Before that, each level leaves its next term: the error drops by about r^p each level.
        const double e0 = std::abs(res.levels[0].values[4][k] - limit[k]);
        const double e1 = std::abs(res.levels[1].values[4][k] - limit[k]);
        const double e2 = std::abs(res.levels[2].values[4][k] - limit[k]);
        CHECK(e1 < e0 / 50.0);
        CHECK(e2 < e1 / 50.0);
        // Level 2 is u* + c h^6 exactly, so its apparent order is 6; level 0 tends to 2.
        CHECK(res.levels[2].apparent_order[4][k] == Approx(6.0).margin(1e-6));
        CHECK(res.levels[0].apparent_order[4][k] == Approx(2.0).margin(0.01));
        CHECK(res.levels[1].orders_used[k] == 2.0);
        CHECK(res.levels[3].orders_used[k] == 6.0);
    }
    // Level 0 has its two last orders near 2, so it is steady; level 1 too (4 values).
    CHECK(res.levels[0].steady_sensors == 3);
    CHECK(res.levels[1].steady_sensors == 3);
    CHECK(res.trusted_levels == 2); // level 2 has only 3 values: its order cannot be judged
    REQUIRE(res.warnings.size() == 1);
    CHECK_THAT(res.warnings[0], Contains("above level 2 are not trusted") && Contains("cannot be judged"));
}

TEST_CASE("apparent orders find an order nobody gave and remove its term", "[richardson]")
{
    // u(h) = u* + c h^1.7: no integer order, and the apparent order is exactly 1.7 at every triple.
    const auto u = [](double h, int k) { return limit[k] + (0.5 + k) * std::pow(h, 1.7); };
    richardson_params prm;
    prm.orders = richardson_orders::apparent;
    const auto res = scene::richardson_extrapolate(sequence(5, u), prm);
    REQUIRE(res.levels.size() == 3); // two solutions per level
    for (int k = 0; k < 3; ++k) {
        for (std::size_t g = 2; g < 5; ++g) CHECK(res.levels[0].apparent_order[g][k] == Approx(1.7).margin(1e-9));
        CHECK(res.levels[1].orders_used[k] == Approx(1.7).margin(1e-9));
        for (std::size_t g = 2; g < 5; ++g) CHECK(std::abs(res.levels[1].values[g][k] - limit[k]) < 1e-14);
        CHECK(res.estimate_order[k] == Approx(1.7).margin(1e-9));
        CHECK(res.estimate_reliable[k]);
    }
    // The given order 2 would have been wrong: that is an unsteady level, flagged.
    const auto wrong = scene::richardson_extrapolate(sequence(5, u));
    CHECK(wrong.levels[0].steady_sensors == 0);
    CHECK_FALSE(wrong.reliable);
    CHECK(wrong.trusted_levels == 0);
    CHECK_THAT(wrong.warnings[0], Contains("not steady or differs from the given order at 3 of the 3 significant sensors"));
}

TEST_CASE("the error estimate brackets a known error", "[richardson]")
{
    // u(h) = u* + c1 h^2 + c2 h^4: the error of the finest solution is known exactly.
    const auto u = [](double h, int k) { return limit[k] - (2.0 + k) * h * h + 40.0 * h * h * h * h; };
    const auto seq = sequence(6, u);
    for (const auto orders : {richardson_orders::given, richardson_orders::apparent}) {
        richardson_params prm;
        prm.orders = orders;
        prm.order_step = 2.0;
        const auto res = scene::richardson_extrapolate(seq, prm);
        CHECK(res.reliable);
        for (int k = 0; k < 3; ++k) {
            const double truth = limit[k] - seq.back().values[static_cast<std::size_t>(k)];
            CHECK(res.estimate[k] * truth > 0.0);                    // the same sign
            CHECK(res.uncertainty[k] >= std::abs(truth));            // brackets it
            CHECK(res.uncertainty[k] <= 3.0 * std::abs(truth));      // and not by much
            CHECK(res.uncertainty[k] == Approx(1.25 * std::abs(res.estimate[k])));
        }
    }
}

TEST_CASE("sequences that are not a power series are flagged, never trusted", "[richardson]")
{
    SECTION("differences that change sign")
    {
        // An oscillating error: ψ_g = u* + (−1)^g c h^2.
        int g = 0;
        const auto u = [&g](double h, int k) { return limit[k] + ((g++ / 3) % 2 ? 1.0 : -1.0) * h * h; };
        const auto res = scene::richardson_extrapolate(sequence(5, u));
        CHECK(std::isnan(res.levels[0].apparent_order[4][0]));
        CHECK(res.levels[0].steady_sensors == 0);
        CHECK_FALSE(res.reliable);
        CHECK(res.trusted_levels == 0);
        CHECK(res.uncertainty[0] == Approx(3.0 * std::abs(res.estimate[0]))); // the unsteady safety factor
        richardson_params prm;
        prm.orders = richardson_orders::apparent;
        const auto app = scene::richardson_extrapolate(sequence(5, u), prm);
        bool fell_back = false;
        for (const auto& w : app.warnings) fell_back = fell_back || w.find("used the given order") != std::string::npos;
        CHECK(fell_back);
    }
    SECTION("differences that do not shrink monotonically")
    {
        // A random-looking error of the size of h^2: apparent orders wander.
        const auto u = [](double h, int k) { return limit[k] + h * h * std::sin(1.0 / h + k); };
        const auto res = scene::richardson_extrapolate(sequence(6, u));
        CHECK(res.levels[0].steady_sensors < 3);
        CHECK_FALSE(res.reliable);
        CHECK(res.trusted_levels == 0);
        CHECK_THAT(res.warnings[0], Contains("unreliable"));
    }
    SECTION("three solutions cannot show a steady order")
    {
        const auto u = [](double h, int k) { return limit[k] + h * h; };
        const auto res = scene::richardson_extrapolate(sequence(3, u));
        CHECK_FALSE(res.reliable);
        CHECK_THAT(res.warnings[0], Contains("fewer than 4 solutions"));
    }
}

TEST_CASE("mismatched sensor sets and bad sequences are refused by name", "[richardson][bad-input]")
{
    const auto u = [](double h, int k) { return limit[k] + h * h; };
    SECTION("a missing sensor")
    {
        auto seq = sequence(4, u);
        seq[2].points.pop_back();
        seq[2].values.pop_back();
        CHECK_THROWS_WITH(scene::richardson_extrapolate(seq),
                          Contains("solution 2 has 2 sensors, solution 0 has 3: the sensor sets differ"));
    }
    SECTION("a sensor that moved")
    {
        auto seq = sequence(4, u);
        seq[3].points[1][0] += 1e-3;
        CHECK_THROWS_AS(scene::richardson_extrapolate(seq), invalid_parameter);
        CHECK_THROWS_WITH(scene::richardson_extrapolate(seq), Contains("solution 3 sensor 1 coordinate 0"));
    }
    SECTION("a ratio that changes")
    {
        auto seq = sequence(4, u);
        seq[3].spacing = seq[2].spacing / 3.0;
        CHECK_THROWS_WITH(scene::richardson_extrapolate(seq), Contains("spacing ratio 3.000000 between solutions 2 and 3"));
    }
    SECTION("fine to coarse")
    {
        auto seq = sequence(4, u);
        std::reverse(seq.begin(), seq.end());
        CHECK_THROWS_WITH(scene::richardson_extrapolate(seq), Contains("give the solutions coarse to fine"));
    }
    SECTION("too few solutions, a value that is not finite, params out of range")
    {
        CHECK_THROWS_WITH(scene::richardson_extrapolate(sequence(1, u)), Contains("1 solutions given, expected at least 2"));
        richardson_params app;
        app.orders = richardson_orders::apparent;
        CHECK_THROWS_WITH(scene::richardson_extrapolate(sequence(2, u), app), Contains("apparent orders need at least 3"));
        auto seq = sequence(4, u);
        seq[1].values[2] = std::nan("");
        CHECK_THROWS_WITH(scene::richardson_extrapolate(seq), Contains("solution 1 has the non-finite value nan at sensor 2"));
        richardson_params bad;
        bad.first_order = 0.0;
        CHECK_THROWS_WITH(scene::richardson_extrapolate(sequence(4, u), bad), Contains("first_order = 0.000000"));
        bad = {};
        bad.safety_factor = 0.5;
        CHECK_THROWS_WITH(scene::richardson_extrapolate(sequence(4, u), bad), Contains("safety_factor = 0.500000"));
    }
}

TEST_CASE("the sensors of the least-squares C1 solutions extrapolate towards the exact values", "[richardson]")
{
    // Np = 8 … 64 on the uniform lattice, each solved directly: sample_sensors takes the same 49
    // sensors in the same order, and extrapolation with the orders 2, 3 lowers their error.
    const scene::c1_polynomial<double> c1;
    samples seq;
    std::vector<double> exact;
    for (std::int64_t np = 8; np <= 64; np *= 2) {
        const auto particles = sph::make_uniform_lattice<double>(np);
        const auto sys = sph::assemble_poisson(particles, c1, sph::least_squares_laplacian<>{});
        const auto psi = test_support::direct_solve(sys.matrix, sys.rhs);
        seq.push_back(scene::sample_sensors(particles, sys, psi));
        if (exact.empty())
            for (const auto& p : seq.back().points) exact.push_back(c1.exact({p[0], p[1]}));
    }
    REQUIRE(seq.back().points.size() == 49);
    const auto res = scene::richardson_extrapolate(seq);
    auto sensor_error = [&](int m) {
        double e = 0.0;
        for (std::size_t s = 0; s < 49; ++s) e = std::max(e, std::abs(res.levels[m].values[3][s] - exact[s]));
        return e;
    };
    INFO("sensor Linf: plain " << sensor_error(0) << ", level 1 " << sensor_error(1) << ", level 2 " << sensor_error(2));
    CHECK(sensor_error(1) < sensor_error(0) / 10.0);
    CHECK(sensor_error(2) < sensor_error(1));
    CHECK_THROWS_WITH(scene::sample_sensors(sph::make_uniform_lattice<double>(8),
                                            sph::assemble_poisson(sph::make_uniform_lattice<double>(8), c1,
                                                                  sph::least_squares_laplacian<>{}),
                                            std::vector<double>(3)),
                      Contains("psi has 3 entries, expected 49"));
}
