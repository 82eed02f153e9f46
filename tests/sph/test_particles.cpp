// Lattice, canonical disorder and fixed sensors (Section 4.1, Definition 2).

#include <catch2/catch.hpp>

#include <cmath>
#include <set>

#include <sphaml/core/error.hpp>
#include <sphaml/sph/canonical_disorder.hpp>
#include <sphaml/sph/lattice.hpp>

using sphaml::sph::apply_canonical_disorder;
using sphaml::sph::make_uniform_lattice;

TEST_CASE("uniform lattice: (Np+1)^2 particles in lexicographic order with boundary flags", "[particles]")
{
    const auto p = make_uniform_lattice<double>(8);
    REQUIRE(p.size() == 81);
    CHECK(p.count_boundary() == 32);
    CHECK(p.spacing() == 0.125);
    // particle (i, j) = j*(Np+1) + i
    CHECK(p.x()[3] == 0.375);
    CHECK(p.y()[3] == 0.0);
    CHECK(p.x()[9 * 2 + 5] == 0.625);
    CHECK(p.y()[9 * 2 + 5] == 0.25);
    CHECK(p.is_boundary(0));
    CHECK(p.is_boundary(9 * 4 + 8));
    CHECK_FALSE(p.is_boundary(9 * 4 + 4));
}

TEST_CASE("fixed sensors: the 7x7 interior particles of the 8x8 level, identical at every Np", "[particles]")
{
    const auto coarse = make_uniform_lattice<double>(8);
    const auto s8 = coarse.sensors();
    REQUIRE(s8.size() == 49);
    // Sensor 25 of the 8x8 level in the paper's numbering of inner particles is (1/2, 1/2).
    const std::size_t p25 = s8[24];
    CHECK(coarse.x()[p25] == 0.5);
    CHECK(coarse.y()[p25] == 0.5);
    for (std::int64_t np : {16, 32, 64, 128, 256}) {
        auto fine = make_uniform_lattice<double>(np);
        apply_canonical_disorder(fine, {0.499999, 11});
        const auto s = fine.sensors();
        REQUIRE(s.size() == 49);
        for (std::size_t k = 0; k < 49; ++k) {
            CHECK(fine.x()[s[k]] == coarse.x()[s8[k]]); // bit-identical coordinates
            CHECK(fine.y()[s[k]] == coarse.y()[s8[k]]);
        }
    }
}

TEST_CASE("canonical disorder: every moved particle within R = eta*dx, boundary and sensors fixed", "[particles]")
{
    const std::int64_t np = 64;
    const auto ref = make_uniform_lattice<double>(np);
    auto p = ref;
    const double eta = 0.499999;
    apply_canonical_disorder(p, {eta, 3});
    const double R = eta * ref.spacing();
    std::size_t moved = 0;
    double max_r = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double r = std::hypot(p.x()[i] - ref.x()[i], p.y()[i] - ref.y()[i]);
        if (ref.is_boundary(i) || ref.is_sensor(i)) {
            CHECK(r == 0.0);
        } else {
            CHECK(r <= R * (1 + 1e-12));
            moved += r > 0.0;
            max_r = std::max(max_r, r);
        }
    }
    CHECK(moved == (63u * 63u - 49u));
    // uniform by area: the largest of ~3900 draws comes within 1% of R
    CHECK(max_r > 0.99 * R);
}

TEST_CASE("canonical disorder is reproducible from its seed and differs between seeds", "[particles]")
{
    auto a = make_uniform_lattice<double>(32), b = a, c = a;
    apply_canonical_disorder(a, {0.3, 42});
    apply_canonical_disorder(b, {0.3, 42});
    apply_canonical_disorder(c, {0.3, 43});
    CHECK(a.x() == b.x());
    CHECK(a.y() == b.y());
    CHECK(a.x() != c.x());
}

TEST_CASE("disorder is uniform over the disc area", "[particles]")
{
    // The fraction of displacements with r < R/2 is 1/4 for an area-uniform law (1/2 if r were uniform).
    const auto ref = make_uniform_lattice<double>(256);
    auto p = ref;
    apply_canonical_disorder(p, {0.4, 5});
    const double R = 0.4 * ref.spacing();
    std::size_t inner = 0, moved = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (ref.is_boundary(i) || ref.is_sensor(i)) continue;
        ++moved;
        inner += std::hypot(p.x()[i] - ref.x()[i], p.y()[i] - ref.y()[i]) < 0.5 * R;
    }
    const double frac = static_cast<double>(inner) / static_cast<double>(moved);
    CHECK(frac == Approx(0.25).margin(0.01)); // 65k samples: standard deviation 0.0017
}

TEST_CASE("bad lattice and disorder parameters raise sphaml errors naming the value", "[particles][errors]")
{
    using Catch::Matchers::Contains;
    CHECK_THROWS_WITH(make_uniform_lattice<double>(1), Contains("np = 1"));
    CHECK_THROWS_AS(make_uniform_lattice<double>(-4), sphaml::invalid_parameter);
    CHECK_THROWS_WITH((make_uniform_lattice<double, 2, std::int32_t>(50000)), Contains("np = 50000"));
    auto p = make_uniform_lattice<double>(8);
    CHECK_THROWS_WITH(apply_canonical_disorder(p, {0.5, 1}), Contains("eta = 0.5"));
    CHECK_THROWS_AS(apply_canonical_disorder(p, {-0.1, 1}), sphaml::invalid_parameter);
    CHECK_THROWS_AS(apply_canonical_disorder(p, {std::nan(""), 1}), sphaml::invalid_parameter);
}
