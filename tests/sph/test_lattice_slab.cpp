// A lattice cut into slabs along its last axis: each slab's particles are the whole lattice's,
// and each rank's rows, assembled from its slab alone, are the serial system's rows.

#include <catch2/catch.hpp>

#include <cstdint>
#include <vector>

#include <sphaml/mpi/lattice_slab.hpp>
#include <sphaml/mpi/slab_assembly.hpp>
#include <sphaml/sphaml.hpp>

using namespace sphaml;

namespace {

template <int Dim>
void check_layers_match(std::int64_t np, std::int64_t first, std::int64_t last, double eta)
{
    auto whole = sph::make_uniform_lattice<double, Dim>(np);
    sph::apply_canonical_disorder(whole, {eta, 7});
    auto part = sph::make_lattice_layers<double, Dim>(np, first, last);
    const std::int64_t per_layer = Dim == 3 ? (np + 1) * (np + 1) : np + 1;
    const auto offset = static_cast<std::size_t>(first * per_layer);
    sph::apply_canonical_disorder(part, {eta, 7}, offset);
    REQUIRE(part.size() == static_cast<std::size_t>((last - first + 1) * per_layer));
    std::size_t mismatches = 0;
    for (std::size_t p = 0; p < part.size(); ++p) {
        const std::size_t g = p + offset;
        mismatches += part.point(p) == whole.point(g) ? 0 : 1;
        mismatches += part.is_boundary(p) == whole.is_boundary(g) && part.is_sensor(p) == whole.is_sensor(g) ? 0 : 1;
    }
    CHECK(mismatches == 0);
    CHECK(part.spacing() == whole.spacing());
}

// Every rank's owned rows of the slab assembly against the serial matrix and right-hand side:
// the same columns in the same order and the same values.
template <int Dim, class Laplacian>
void check_slab_rows(std::int64_t np, int ranks, double eta, Laplacian lap)
{
    auto whole = sph::make_uniform_lattice<double, Dim>(np);
    sph::apply_canonical_disorder(whole, {eta, 3});
    const scene::c2_trigonometric<double, Dim> scene;
    const auto serial = sph::assemble_poisson(whole, scene, lap);
    const auto& a = serial.matrix;
    std::int64_t covered = 0;
    double worst = 0.0; // largest |difference| / |serial value| over every entry and b
    std::size_t pattern_mismatches = 0;
    for (int rank = 0; rank < ranks; ++rank) {
        const auto s = mpi::assemble_lattice_slab<double, Dim>(np, ranks, rank, {eta, 3}, scene, lap);
        CHECK(s.slab.first_row == covered);
        covered = s.slab.end_row;
        const auto& l = s.local.matrix;
        for (std::int64_t g = s.slab.first_row; g < s.slab.end_row; ++g) {
            const auto u = static_cast<std::int32_t>(g - s.slab.first_unknown());
            const auto i = static_cast<std::int32_t>(g);
            const auto len = a.row_ptr()[i + 1] - a.row_ptr()[i];
            if (l.row_ptr()[u + 1] - l.row_ptr()[u] != len) {
                ++pattern_mismatches;
                continue;
            }
            for (std::int64_t k = 0; k < len; ++k) {
                const auto ps = a.row_ptr()[i] + k, pl = l.row_ptr()[u] + k;
                if (s.global_index(l.col_idx()[pl]) != a.col_idx()[ps]) ++pattern_mismatches;
                const double ref = a.values()[ps];
                worst = std::max(worst, std::abs(l.values()[pl] - ref) / std::abs(ref));
            }
            const double b_ref = serial.rhs[static_cast<std::size_t>(g)];
            const double b_loc = s.local.rhs[static_cast<std::size_t>(u)];
            worst = std::max(worst, b_ref == 0.0 ? std::abs(b_loc) : std::abs(b_loc - b_ref) / std::abs(b_ref));
        }
    }
    CHECK(covered == a.rows());
    CHECK(pattern_mismatches == 0);
    // The same weights in the same order: equal to the last bit on the lattice and the
    // disordered set alike (the neighbour lists are visited in the same order).
    CHECK(worst == 0.0);
}

} // namespace

TEST_CASE("a slab of lattice layers is that part of the whole lattice, disordered alike", "[slab]")
{
    check_layers_match<2>(16, 0, 16, 0.0);
    check_layers_match<2>(16, 3, 9, 0.499999);
    check_layers_match<2>(16, 12, 16, 0.3);
    check_layers_match<3>(8, 0, 4, 0.499999);
    check_layers_match<3>(8, 2, 8, 0.499999);
    CHECK_THROWS_AS((sph::make_lattice_layers<double, 2>(16, 5, 4)), invalid_parameter);
    CHECK_THROWS_WITH((sph::make_lattice_layers<double, 3>(8, 0, 9)), Catch::Contains("expected 0 <= first <= last <= np = 8"));
}

TEST_CASE("the slabs of a lattice own every row once, balanced by layers", "[slab]")
{
    for (int dim : {2, 3})
        for (int ranks : {1, 2, 3, 7}) {
            const std::int64_t np = 8;
            std::int64_t next = 0, fewest = np, most = 0;
            for (int r = 0; r < ranks; ++r) {
                const auto s = mpi::decompose_lattice(dim, np, ranks, r, 4);
                CHECK(s.first_row == next);
                next = s.end_row;
                const auto layers = s.last_owned_layer - s.first_owned_layer + 1;
                fewest = std::min(fewest, layers);
                most = std::max(most, layers);
                CHECK(s.first_layer == std::max<std::int64_t>(0, s.first_owned_layer - 4));
                CHECK(s.last_layer == std::min<std::int64_t>(np, s.last_owned_layer + 4));
                CHECK(s.owned_rows() == layers * s.unknowns_per_layer);
            }
            CHECK(next == (dim == 3 ? 7 * 7 * 7 : 7 * 7));
            CHECK(most - fewest <= 1);
        }
    // The quintic spline at kappa = 1 reaches 3 dx; disorder adds up to 2 eta dx.
    CHECK(mpi::halo_layers(3.0, 0.0) == 4);
    CHECK(mpi::halo_layers(3.0, 0.499999) == 4);
    CHECK(mpi::halo_layers(4.5, 0.499999) == 6); // |dk| < 5.499998, plus the spare layer
    CHECK_THROWS_WITH(mpi::decompose_lattice(3, 8, 8, 0, 4), Catch::Contains("ranks = 8 for np = 8, expected at most np - 1 = 7"));
    CHECK_THROWS_WITH(mpi::decompose_lattice(2, 8, 2, 2, 4), Catch::Contains("rank = 2, expected 0 <= rank < 2"));
    CHECK_THROWS_WITH(mpi::decompose_lattice(4, 8, 2, 0, 4), Catch::Contains("dim = 4"));
    CHECK_THROWS_WITH(mpi::halo_layers(3.0, 0.5), Catch::Contains("eta = 0.5"));
}

TEST_CASE("each rank's rows assembled from its slab are the serial system's rows", "[slab]")
{
    using quintic2 = sph::quintic_spline<double, 2>;
    using quintic3 = sph::quintic_spline<double, 3>;
    for (double eta : {0.0, 0.499999})
        for (int ranks : {1, 2, 3}) {
            check_slab_rows<2>(16, ranks, eta, sph::brookshaw_laplacian<quintic2>({1.0, 0.0}));
            check_slab_rows<2>(16, ranks, eta, sph::least_squares_laplacian<quintic2>({1.0, 1e-10}));
            check_slab_rows<3>(8, ranks, eta, sph::brookshaw_laplacian<quintic3>({1.0, 0.0}));
            check_slab_rows<3>(8, ranks, eta, sph::least_squares_laplacian<quintic3>({1.0, 1e-10}));
        }
    // kappa = 1.5 widens the support and the halo with it.
    check_slab_rows<2>(16, 3, 0.499999, sph::brookshaw_laplacian<quintic2>({1.5, 0.0}));
}
