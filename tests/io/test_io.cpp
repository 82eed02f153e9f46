// The HDF5 layer round-trips datasets and attributes and reports failures as io_error;
// the study fits recover known exponents.

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

#include <sphaml/io/hdf5_file.hpp>
#include <sphaml/io/xdmf.hpp>

#include "../bench/study_fits.hpp"

using namespace sphaml;

TEST_CASE("HDF5 round trip of one run", "[io]")
{
    const auto path = (std::filesystem::temp_directory_path() / "sphaml_test_io.h5").string();
    const std::vector<double> x{0.0, 0.25, 0.5}, hist{1.0, 0.1, 0.01};
    const std::vector<std::uint8_t> flags{1, 0, 1};
    const std::vector<std::int64_t> rows{961, 240, 60};
    {
        io::file f(path, io::file::mode::create);
        const auto run = f.root().create_group("runs").create_group("C1_np32_aml");
        run.write("x", x);
        run.write("boundary", flags);
        run.write("level_rows", rows);
        run.write("history", hist);
        std::vector<double> big(10000);
        for (std::size_t i = 0; i < big.size(); ++i) big[i] = std::sin(static_cast<double>(i));
        run.write("big", big); // chunked and deflated
        run.attribute("case", "C1");
        run.attribute("eta", 0.499999);
        run.attribute("np", 32);
        run.attribute("empty", std::string());
        f.close();
    }
    const io::file f(path, io::file::mode::read);
    const auto run = f.root().open_group("runs").open_group("C1_np32_aml");
    CHECK(run.read<double>("x") == x);
    CHECK(run.read<std::uint8_t>("boundary") == flags);
    CHECK(run.read<std::int64_t>("level_rows") == rows);
    CHECK(run.read<double>("history") == hist);
    const auto big = run.read<double>("big");
    REQUIRE(big.size() == 10000);
    CHECK(big[1234] == std::sin(1234.0));
    CHECK(run.attribute_string("case") == "C1");
    CHECK(run.attribute_string("empty").empty());
    CHECK(run.attribute_double("eta") == 0.499999);
    CHECK(run.attribute_int("np") == 32);
    CHECK(f.root().open_group("runs").children() == std::vector<std::string>{"C1_np32_aml"});
    CHECK_THROWS_AS(run.read<double>("missing"), io_error);
    CHECK_THROWS_AS(run.attribute_double("missing"), io_error);
    std::filesystem::remove(path);
}

TEST_CASE("HDF5 and XDMF report unwritable paths as io_error", "[io][errors]")
{
    using Catch::Matchers::Contains;
    CHECK_THROWS_WITH(io::file("/nonexistent-dir/x.h5", io::file::mode::create), Contains("/nonexistent-dir/x.h5"));
    CHECK_THROWS_AS(io::file("/nonexistent-dir/x.h5", io::file::mode::read), io_error);
    CHECK_THROWS_AS(io::write_xdmf("/nonexistent-dir/x.xdmf", "x.h5", {}), io_error);
}

TEST_CASE("complexity-order fit recovers p from t = c N^p exactly", "[fits]")
{
    std::vector<double> n, t;
    for (double v : {81.0, 289.0, 1089.0, 4225.0, 16641.0}) {
        n.push_back(v);
        t.push_back(2.5e-6 * std::pow(v, 1.227));
    }
    const auto fit = sphaml_tools::fit_power_law(n, t);
    CHECK(fit.points == 5);
    CHECK(fit.p == Approx(1.227).epsilon(1e-12));
    CHECK(fit.c == Approx(2.5e-6).epsilon(1e-10));
}

TEST_CASE("Amdahl fit recovers the parallel fraction from synthetic speed-ups", "[fits]")
{
    const double fp = 0.9;
    std::vector<double> threads, speedup;
    for (double tau : {1.0, 2.0, 4.0, 8.0, 28.0}) {
        threads.push_back(tau);
        speedup.push_back(sphaml_tools::amdahl_speedup(fp, tau));
    }
    CHECK(sphaml_tools::fit_amdahl(threads, speedup) == Approx(fp).epsilon(1e-12));
    CHECK(sphaml_tools::amdahl_speedup(0.9, 28.0) == Approx(7.568).epsilon(1e-3)); // the paper's S_28 ≈ 8
}
