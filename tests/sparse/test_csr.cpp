// CSR + AD (Section 3.1, Algorithm 1): the paper's 5x5 example, validation errors, SpMV.

#include <catch2/catch.hpp>

#include <omp.h>

#include <algorithm>
#include <cmath>

#include <sphaml/core/error.hpp>
#include <sphaml/core/prefault.hpp>
#include <sphaml/sparse/csr_matrix.hpp>
#include <sphaml/sparse/spmv.hpp>
#include <sphaml/sparse/vector_ops.hpp>

using namespace sphaml;
using Catch::Matchers::Contains;

TEST_CASE("Algorithm 1 on the paper's example matrix (Eqs. 12-16)", "[csr][paper]")
{
    const std::vector<double> a = {3, 4, 0, 0, 0, 2, 5, 2, 0, 0, 0, 7, 9, 3, 0, 0, 0, 6, 1, 8, 0, 0, 0, 7, 3};
    const auto m = sparse::from_dense<double, std::int32_t>(5, 5, a);
    // zero-based versions of AA, JA, IA of Eqs. (13)-(15)
    CHECK(m.values() == std::vector<double>{3, 4, 2, 5, 2, 7, 9, 3, 6, 1, 8, 7, 3});
    CHECK(m.col_idx() == std::vector<std::int32_t>{0, 1, 0, 1, 2, 1, 2, 3, 2, 3, 4, 3, 4});
    CHECK(m.row_ptr() == std::vector<std::int64_t>{0, 2, 5, 8, 11, 13});
    std::vector<double> ad;
    for (int i = 0; i < 5; ++i) ad.push_back(m.diagonal_value(i));
    CHECK(ad == std::vector<double>{3, 5, 9, 1, 3}); // Eq. (16)
    CHECK(m.sparsity_percent() == Approx(100.0 * 12.0 / 25.0));

    std::vector<double> x{1, 2, 3, 4, 5}, y, r;
    sparse::spmv(m, x, y);
    CHECK(y == std::vector<double>{11, 18, 53, 62, 43});
    sparse::residual(m, std::vector<double>{11, 18, 53, 62, 44}, x, r);
    CHECK(r == std::vector<double>{0, 0, 0, 0, 1});
}

TEST_CASE("CSR validation names what is wrong", "[csr][errors]")
{
    using csr = sparse::csr_matrix<double, std::int32_t>;
    // missing diagonal in row 1
    CHECK_THROWS_WITH(csr(2, 2, {0, 1, 2}, {0, 0}, {1.0, 1.0}), Contains("row 1 has no diagonal"));
    // zero diagonal
    CHECK_THROWS_WITH(csr(2, 2, {0, 1, 2}, {0, 1}, {1.0, 0.0}), Contains("diagonal a_ii of row 1 is zero"));
    // unsorted and duplicate columns
    CHECK_THROWS_WITH(csr(2, 2, {0, 2, 3}, {1, 0, 1}, {1.0, 1.0, 1.0}), Contains("unsorted"));
    CHECK_THROWS_WITH(csr(2, 2, {0, 2, 3}, {0, 0, 1}, {1.0, 1.0, 1.0}), Contains("duplicate"));
    // non-square
    CHECK_THROWS_WITH(csr(2, 3, {0, 1, 2}, {0, 1}, {1.0, 1.0}), Contains("expected a square matrix"));
    // inconsistent row pointers
    CHECK_THROWS_WITH(csr(2, 2, {0, 1}, {0}, {1.0}), Contains("row_ptr has 2 entries"));
    CHECK_THROWS_WITH(csr(2, 2, {0, 2, 1}, {0, 1}, {1.0, 1.0}), Contains("row_ptr"));
    CHECK_THROWS_WITH(csr(2, 2, {0, 1, 3}, {0, 1}, {1.0, 1.0}), Contains("row_ptr[rows] = 3"));
    CHECK_THROWS_WITH(csr(2, 2, {1, 1, 2}, {0, 1}, {1.0, 1.0}), Contains("row_ptr[0] = 1"));
    // column out of range, non-finite value
    CHECK_THROWS_WITH(csr(2, 2, {0, 1, 2}, {0, 2}, {1.0, 1.0}), Contains("column 2"));
    CHECK_THROWS_WITH(csr(2, 2, {0, 1, 2}, {0, 1}, {1.0, NAN}), Contains("expected a finite value"));
    // a valid one passes
    CHECK_NOTHROW(csr(2, 2, {0, 2, 3}, {0, 1, 1}, {2.0, -1.0, 2.0}));
    CHECK_THROWS_AS((sparse::from_dense<double, std::int32_t>(2, 2, {1.0, 2.0, 3.0})), invalid_matrix);
}

TEST_CASE("reductions are independent of the thread count", "[csr]")
{
    std::vector<double> v(100000);
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = std::sin(0.37 * static_cast<double>(i)) * 1e-3;
    omp_set_num_threads(1);
    const double a = sparse::dot(v, v);
    omp_set_num_threads(2);
    const double b = sparse::dot(v, v);
    omp_set_num_threads(omp_get_num_procs());
    CHECK(a == b);
    double serial = 0.0;
    for (double e : v) serial += e * e;
    CHECK(a == Approx(serial).epsilon(1e-13));
}

TEST_CASE("resize_prefaulted keeps the old elements and zero-fills the new ones", "[sparse][memory]")
{
    // above the threshold, so the pages are faulted in by all threads first
    const std::size_t big = sphaml::detail::prefault_threshold / sizeof(double) + 12345;
    for (const bool spare : {false, true}) {
        INFO((spare ? "with spare capacity" : "fresh allocation"));
        std::vector<double> v{1.5, -2.5, 3.5};
        if (spare) v.reserve(big + 10);
        const auto* before = v.data();
        sphaml::detail::resize_prefaulted(v, big);
        REQUIRE(v.size() == big);
        if (spare) CHECK(v.data() == before); // no reallocation into the reserve
        CHECK(v[0] == 1.5);
        CHECK(v[1] == -2.5);
        CHECK(v[2] == 3.5);
        CHECK(std::all_of(v.begin() + 3, v.end(), [](double x) { return x == 0.0; }));
    }
    auto small = sphaml::detail::prefaulted_vector<std::int32_t>(1000);
    CHECK(small.size() == 1000);
    CHECK(std::all_of(small.begin(), small.end(), [](std::int32_t x) { return x == 0; }));
    sphaml::detail::resize_prefaulted(small, 10); // shrinking is a plain resize
    CHECK(small.size() == 10);
}
