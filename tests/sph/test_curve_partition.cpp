// The pieces of the space-filling-curve partition that need no MPI: the Morton keys of the
// cells, the cut of a histogram into ranks balanced by count, and the assembly of only the rows
// a rank owns when its owned and halo particles are interleaved (row_mask).

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cstdint>
#include <numeric>
#include <set>
#include <vector>

#include <sphaml/mpi/space_filling_curve.hpp>
#include <sphaml/sphaml.hpp>

using namespace sphaml;

TEST_CASE("Morton keys interleave the cell coordinates and visit every cell once", "[partition]")
{
    const auto g = mpi::make_curve_grid<2>({0.0, 0.0}, {1.0, 0.75}, 0.25, 1);
    CHECK(g.cells == std::array<std::int64_t, 2>{5, 4});
    CHECK(g.bits == 3);
    // (x, y) = (1, 0) → 0b01, (0, 1) → 0b10, (1, 1) → 0b11, (2, 3) → x bits 010, y bits 011 → 0b001110.
    CHECK(g.key({1, 0}) == 1);
    CHECK(g.key({0, 1}) == 2);
    CHECK(g.key({1, 1}) == 3);
    CHECK(g.key({2, 3}) == 0b001110);
    std::set<std::uint64_t> keys;
    for (std::int64_t j = 0; j < 4; ++j)
        for (std::int64_t i = 0; i < 5; ++i) keys.insert(g.key({i, j}));
    CHECK(keys.size() == 20);
    // A point on the box's upper face lies in the last cell, not past it.
    CHECK(g.cell_of({1.0, 0.75}) == std::array<std::int64_t, 2>{4, 3});
    const auto g3 = mpi::make_curve_grid<3>({0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}, 0.1, 4);
    CHECK(g3.bits == 4);
    CHECK(g3.key({0, 0, 1}) == 4);
    CHECK(g3.histogram_bits == std::min(3 * g3.bits, 12)); // 1024 bins a rank for 4 ranks
    CHECK_THROWS_AS(mpi::make_curve_grid<2>({0.0, 0.0}, {1.0, 1.0}, 0.0, 1), invalid_parameter);
    CHECK_THROWS_WITH(mpi::make_curve_grid<2>({0.0, 0.0}, {1e30, 1.0}, 1e-3, 1), Catch::Contains("support radii along axis 0"));
}

TEST_CASE("the curve is cut where each rank's share of the count ends", "[partition]")
{
    // 10 bins of 10: 3 ranks get bins 0-3, 4-6, 7-9 (the middle of bin 3 is at 35 > 33.3).
    const std::vector<std::int64_t> even(10, 10);
    const auto first = mpi::split_curve(even, 3);
    CHECK(first == std::vector<std::size_t>{0, 3, 7, 10});
    CHECK(mpi::owner_of_bin(first, 0) == 0);
    CHECK(mpi::owner_of_bin(first, 3) == 1);
    CHECK(mpi::owner_of_bin(first, 9) == 2);
    // One heavy bin: the ranks whose share it covers own nothing; owners stay monotone.
    const std::vector<std::int64_t> heavy{1, 100, 1, 1};
    const auto h = mpi::split_curve(heavy, 4);
    REQUIRE(h.size() == 5);
    CHECK(std::is_sorted(h.begin(), h.end()));
    for (std::size_t bin = 0; bin < heavy.size(); ++bin) {
        const int r = mpi::owner_of_bin(h, bin);
        CHECK(h[static_cast<std::size_t>(r)] <= bin);
        CHECK(bin < h[static_cast<std::size_t>(r) + 1]);
    }
    // Random counts: every rank's total within one bin of count/ranks.
    std::vector<std::int64_t> hist(4096);
    std::uint64_t z = 12345;
    for (auto& c : hist) c = static_cast<std::int64_t>((z = z * 6364136223846793005ULL + 1442695040888963407ULL) >> 59);
    const std::int64_t total = std::accumulate(hist.begin(), hist.end(), std::int64_t{0});
    const int ranks = 7;
    const auto cut = mpi::split_curve(hist, ranks);
    for (int r = 0; r < ranks; ++r) {
        const std::int64_t mine = std::accumulate(hist.begin() + static_cast<std::ptrdiff_t>(cut[static_cast<std::size_t>(r)]),
                                                  hist.begin() + static_cast<std::ptrdiff_t>(cut[static_cast<std::size_t>(r) + 1]),
                                                  std::int64_t{0});
        CHECK(std::abs(static_cast<double>(mine) - static_cast<double>(total) / ranks) <= 31.0); // a bin holds at most 31
    }
    CHECK_THROWS_WITH(mpi::split_curve(std::vector<std::int64_t>(4, 0), 2), Catch::Contains("counts no particle"));
}

TEST_CASE("row_mask assembles only the flagged rows, the others become identity rows", "[partition]")
{
    auto p = sph::make_uniform_lattice<double, 2>(12);
    sph::apply_canonical_disorder(p, {0.3, 3});
    const scene::c1_polynomial<double, 2> sc;
    const sph::least_squares_laplacian<sph::quintic_spline<double, 2>> lap({1.0, 1e-10});
    const auto full = sph::assemble_poisson(p, sc, lap);
    sph::assembly_params prm;
    const auto n = static_cast<std::size_t>(full.unknowns());
    for (std::size_t k = 0; k < n; ++k) prm.row_mask.push_back(k % 3 == 1 ? 1 : 0);
    const auto part = sph::assemble_poisson(p, sc, lap, prm);
    const auto& a = full.matrix;
    const auto& b = part.matrix;
    std::size_t wrong = 0;
    for (std::size_t k = 0; k < n; ++k) {
        const auto i = static_cast<std::int32_t>(k);
        if (prm.row_mask[k]) {
            const bool same = a.row_ptr()[i + 1] - a.row_ptr()[i] == b.row_ptr()[i + 1] - b.row_ptr()[i] &&
                              std::equal(a.values().begin() + a.row_ptr()[i], a.values().begin() + a.row_ptr()[i + 1],
                                         b.values().begin() + b.row_ptr()[i]) &&
                              std::equal(a.col_idx().begin() + a.row_ptr()[i], a.col_idx().begin() + a.row_ptr()[i + 1],
                                         b.col_idx().begin() + b.row_ptr()[i]) &&
                              full.rhs[k] == part.rhs[k];
            wrong += same ? 0 : 1;
        } else {
            wrong += b.row_ptr()[i + 1] - b.row_ptr()[i] == 1 && b.diagonal_value(i) == 1.0 && part.rhs[k] == 0.0 ? 0 : 1;
        }
    }
    CHECK(wrong == 0);
    prm.row_mask.pop_back();
    CHECK_THROWS_AS(sph::assemble_poisson(p, sc, lap, prm), invalid_parameter);
    CHECK_THROWS_WITH(sph::assemble_poisson(p, sc, lap, prm),
                      Catch::Contains("row_mask has " + std::to_string(n - 1) + " flags for " + std::to_string(n)));
}
