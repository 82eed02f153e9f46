// sphaml-solve --particles: a layout written to a particle file (PySPH HDF5, legacy VTK, CSV,
// H5Part, VTK XML .vtu / .vtp), read back and solved by the tool's code, gives the solution of
// the same layout built in C++.

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

#include "../bench/particle_file_run.hpp"

using namespace sphaml;

namespace {

std::string temp(const std::string& name) { return (std::filesystem::temp_directory_path() / name).string(); }

auto psi2 = [](const auto& x) {
    using std::sin;
    return sin(2.0 * x[0] + 0.5) * x[1] + x[0] * x[0];
};
auto psi3 = [](const auto& x) {
    using std::sin;
    return sin(x[0] + 2.0 * x[1]) * x[2] + x[1];
};
auto unit_k = [](const auto&) { return 1.0; };

// The layout as a file holds it, and the C++ solution of the same layout.
template <int Dim, class Psi>
std::pair<io::particle_table, std::vector<double>> layout_and_solution(const sph::particle_set<double, Dim>& p, Psi psi)
{
    const scene::manufactured_solution<double, Dim, Psi, decltype(unit_k)> s("file", psi, unit_k, false);
    io::particle_table t;
    static const char* axes[] = {"x", "y", "z"};
    for (int a = 0; a < Dim; ++a) t.add(axes[a], p.coordinate(a));
    std::vector<double> wall(p.size()), value(p.size()), source(p.size()), exact(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
        wall[i] = p.is_boundary(i) ? 1.0 : 0.0;
        exact[i] = scene::exact_at(s, p.point(i));
        value[i] = p.is_boundary(i) ? scene::boundary_value_at(s, p.point(i)) : 0.0;
        source[i] = scene::source_at(s, p.point(i));
    }
    t.add("dirichlet", wall);
    t.add("value", value);
    t.add("source", source);
    t.add("exact", exact);
    if (p.has_volumes()) t.add("volume", p.volumes());
    if (p.has_smoothing_lengths()) t.add("h", p.smoothing_lengths());
    const auto sys = sph::assemble_poisson(p, s, sph::least_squares_laplacian<sph::quintic_spline<double, Dim>>{});
    std::vector<double> psi_cpp;
    REQUIRE(solve(sys, psi_cpp).converged());
    return {t, sys.full_field(psi_cpp)};
}

void check_file_solve(const io::particle_table& t, const std::vector<double>& expected, const std::string& in,
                      double spacing)
{
    sphaml_tools::particle_file_options o;
    o.path = in;
    o.out = in + ".out" + std::filesystem::path(in).extension().string();
    o.spacing = spacing;
    const std::string format = sphaml_tools::particle_format_of(in);
    sphaml_tools::write_particle_file(in, format, t);
    CHECK(sphaml_tools::run_particle_file(o) == 0);
    const auto back = sphaml_tools::read_particle_file(o.out, format, "");
    const auto& psi = back.column("psi");
    REQUIRE(psi.size() == expected.size());
    double diff = 0.0, size = 0.0;
    for (std::size_t i = 0; i < psi.size(); ++i) {
        diff = std::max(diff, std::abs(psi[i] - expected[i]));
        size = std::max(size, std::abs(expected[i]));
    }
    INFO(in << ": max difference " << diff);
    CHECK(diff <= 1e-12 * size);
}

} // namespace

TEST_CASE("sphaml-solve --particles on a file of every format equals the layout built in C++", "[io][particles][cli]")
{
    sph::refined_lattice_params prm;
    prm.eta = 0.3;
    const auto refined = sph::make_refined_lattice<double, 2>(16, prm);
    const auto [t2, psi_2d] = layout_and_solution<2>(refined, psi2);
    check_file_solve(t2, psi_2d, temp("sphaml_solve_in.h5"), refined.spacing());
    check_file_solve(t2, psi_2d, temp("sphaml_solve_in.vtk"), refined.spacing());
    check_file_solve(t2, psi_2d, temp("sphaml_solve_in.csv"), refined.spacing());
    check_file_solve(t2, psi_2d, temp("sphaml_solve_in.vtu"), refined.spacing());

    auto cube = sph::make_uniform_lattice<double, 3>(8);
    sph::apply_canonical_disorder(cube, {0.3, 4});
    const auto [t3, psi_3d] = layout_and_solution<3>(cube, psi3);
    check_file_solve(t3, psi_3d, temp("sphaml_solve_in3.vtk"), cube.spacing());
    check_file_solve(t3, psi_3d, temp("sphaml_solve_in3.h5part"), cube.spacing());
    check_file_solve(t3, psi_3d, temp("sphaml_solve_in3.vtp"), cube.spacing());
}
