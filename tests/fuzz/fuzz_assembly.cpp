// libFuzzer target: arbitrary bytes become a particle set (2D or 3D, any coordinates, flags and
// normals, non-finite values included) and a scene (source, wall values, conductivity, Neumann
// walls, heat-flux datum, mean-zero request), assembled by either operator with any
// conductivity treatment and solved by the one-call solver. The contract under test: every
// input ends in a result or a sphaml::error; a solve that says `converged` has a recomputed
// residual within the rule it states and a finite ψ. A crash, a sanitizer report, any other
// exception, a hang or a false `converged` is a bug (the target aborts, so libFuzzer keeps the
// input).
//
// Byte layout (read front to back; a missing byte reads as 0, so every input is valid):
//   [0] bit 0 dimension (2 / 3), bit 1 operator (Brookshaw / least squares), bit 2 conductivity,
//       bit 3 Neumann walls, bit 4 heat-flux datum, bit 5 mean_zero, bit 6 normals, bit 7 level set
//   [1] particles (at most 40)  [2] spacing  [3] treatment % 5  [4] kappa
//   [5..12] coefficients of f, g, k and g_N
//   then per particle: each coordinate as two bytes (0xffff NaN, 0xfffe infinity, else
//   [-0.25, 1.25]), a flag byte (bit 0 wall, bit 1 Neumann), a normal byte (an angle).
// Build and run (preset fuzz, clang 14):
//   cmake --preset fuzz && cmake --build --preset fuzz
//   mkdir -p /tmp/fuzz-assembly && build/fuzz/tests/fuzz/fuzz_assembly -max_total_time=600 /tmp/fuzz-assembly

#include <omp.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <sphaml/core/error.hpp>
#include <sphaml/scene/scene.hpp>
#include <sphaml/solver/poisson_solver.hpp>
#include <sphaml/sph/brookshaw_laplacian.hpp>
#include <sphaml/sph/least_squares_laplacian.hpp>
#include <sphaml/sph/poisson_assembly.hpp>
#include <sphaml/sph/quintic_spline.hpp>

namespace {

constexpr std::size_t max_particles = 40;

[[noreturn]] void bug(const std::string& what)
{
    std::fprintf(stderr, "fuzz_assembly: %s\n", what.c_str());
    std::abort();
}

struct reader {
    const std::uint8_t* data;
    std::size_t size, at = 0;
    std::uint8_t byte() { return at < size ? data[at++] : 0; }
    double coordinate()
    {
        const unsigned v = static_cast<unsigned>(byte()) << 8 | byte();
        if (v == 0xffffu) return std::numeric_limits<double>::quiet_NaN();
        if (v == 0xfffeu) return std::numeric_limits<double>::infinity();
        return -0.25 + 1.5 * static_cast<double>(v) / 65533.0;
    }
    double coefficient() { return (static_cast<double>(byte()) - 128.0) / 32.0; }
};

/// A scene of polynomial data, Neumann where the particle's flag said so (looked up by position).
template <int D>
struct fuzz_scene {
    using point = std::array<double, static_cast<std::size_t>(D)>;
    double cf = 0, cg = 0, ck = 1, cn = 0;
    bool conductive = false, heat_flux = false, zero_mean = false, level_set = false;
    std::map<point, bool> neumann;

    template <class... C>
    double source(C... c) const { return cf * (1.0 + (c + ...)); }
    template <class... C>
    double boundary_value(C... c) const { return cg * (c * ...); }
    bool has_exact() const { return false; }
    template <class... C>
    double exact(C...) const { return 0.0; }
    bool has_conductivity() const { return conductive; }
    // k may be zero, negative or jump: the assembly must say so by name
    template <class... C>
    double conductivity(double x, C...) const { return x < 0.5 ? ck : 1.0; }
    double material_level_set(const point& x) const { return x[0] - 0.5; }
    bool has_material_interface() const { return level_set; }
    bool is_neumann(const point& x) const
    {
        const auto it = neumann.find(x);
        return it != neumann.end() && it->second;
    }
    double normal_flux(const point& x, const point& n) const { return cn * (x[0] + n[0]); }
    sphaml::scene::flux_datum flux_kind() const
    {
        return heat_flux ? sphaml::scene::flux_datum::heat_flux : sphaml::scene::flux_datum::normal_derivative;
    }
    bool mean_zero() const { return zero_mean; }
    std::string name() const { return "fuzz"; }
};

template <int D, class Laplacian>
void solve_and_check(const sphaml::sph::particle_set<double, D>& p, const fuzz_scene<D>& s, Laplacian lap)
{
    sphaml::sph::linear_system<double, std::int32_t> sys;
    try {
        sys = sphaml::sph::assemble_poisson(p, s, lap);
    } catch (const sphaml::error&) {
        return;
    }
    for (double v : sys.rhs)
        if (!std::isfinite(v)) bug("the assembly passed a non-finite right-hand side on silently");
    for (double v : sys.matrix.values())
        if (!std::isfinite(v)) bug("the assembly passed a non-finite matrix entry on silently");
    std::vector<double> psi;
    sphaml::poisson_solver_options opt;
    opt.max_iterations = 200;
    sphaml::solver::solve_report rep;
    try {
        rep = sphaml::solve(sys, psi, opt);
    } catch (const sphaml::error&) {
        return;
    }
    for (double v : psi)
        if (!std::isfinite(v)) bug("the solve returned a non-finite psi");
    if (!rep.converged()) return;
    std::vector<double> r;
    sphaml::sparse::residual(sys.matrix, sys.rhs, psi, r);
    double rn = 0.0, bn = 0.0;
    for (double v : r) rn += v * v;
    for (double v : sys.rhs) bn += v * v;
    const double rel = bn > 0.0 ? std::sqrt(rn / bn) : std::sqrt(rn);
    const bool by_tolerance = rel <= opt.tolerance * (1.0 + 1e-9);
    const bool by_attainable = rep.message.find("attainable accuracy") != std::string::npos &&
                               rep.residual_reduction <= opt.attainable_reduction;
    if (!by_tolerance && !by_attainable)
        bug("false converged: |b - A psi|/|b| = " + std::to_string(rel) + ", residual reduction " +
            std::to_string(rep.residual_reduction) + ": " + rep.message);
}

template <int D>
void run(reader& in, std::uint8_t mode)
{
    using point = std::array<double, static_cast<std::size_t>(D)>;
    const std::size_t n = 1 + in.byte() % max_particles;
    const double spacing = 0.02 + 0.5 * in.byte() / 255.0;
    const auto treatment = static_cast<sphaml::sph::conductivity_treatment>(in.byte() % 5);
    const double kappa = 0.2 + 2.0 * in.byte() / 255.0;
    fuzz_scene<D> s;
    s.cf = in.coefficient();
    s.cg = in.coefficient();
    s.ck = in.coefficient();
    s.cn = in.coefficient();
    s.conductive = (mode & 4) != 0;
    s.heat_flux = (mode & 16) != 0;
    s.zero_mean = (mode & 32) != 0;
    s.level_set = (mode & 128) != 0;
    for (int skip = 0; skip < 4; ++skip) (void)in.byte();
    std::array<std::vector<double>, static_cast<std::size_t>(D)> xs, ns;
    std::vector<bool> wall;
    for (std::size_t i = 0; i < n; ++i) {
        point x{};
        for (auto& c : x) c = in.coordinate();
        const std::uint8_t flags = in.byte();
        const double angle = in.byte() * 0.0246;
        for (int a = 0; a < D; ++a) {
            xs[static_cast<std::size_t>(a)].push_back(x[static_cast<std::size_t>(a)]);
            ns[static_cast<std::size_t>(a)].push_back(a == 0 ? std::cos(angle) : a == 1 ? std::sin(angle) : 0.5);
        }
        wall.push_back((flags & 1) != 0);
        if ((mode & 8) != 0) s.neumann[x] = (flags & 2) != 0;
    }
    sphaml::sph::particle_set<double, D> p;
    try {
        p = sphaml::sph::particle_set<double, D>(xs, wall, spacing);
        if ((mode & 64) != 0) p.set_normals(ns);
    } catch (const sphaml::error&) {
        return;
    }
    try {
        if ((mode & 2) != 0) {
            typename sphaml::sph::least_squares_laplacian<sphaml::sph::quintic_spline<double, D>>::params prm;
            prm.kappa = kappa;
            prm.conductivity = treatment;
            solve_and_check(p, s, sphaml::sph::least_squares_laplacian<sphaml::sph::quintic_spline<double, D>>(prm));
        } else {
            typename sphaml::sph::brookshaw_laplacian<sphaml::sph::quintic_spline<double, D>>::params prm;
            prm.kappa = kappa;
            prm.conductivity = treatment;
            solve_and_check(p, s, sphaml::sph::brookshaw_laplacian<sphaml::sph::quintic_spline<double, D>>(prm));
        }
    } catch (const sphaml::error&) {
        // a Laplacian refusing its parameters (a treatment it does not have)
    }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    static const bool one_thread = [] {
        omp_set_num_threads(1);
        return true;
    }();
    (void)one_thread;
    reader in{data, size};
    const std::uint8_t mode = in.byte();
    try {
        if ((mode & 1) != 0) run<3>(in, mode);
        else run<2>(in, mode);
    } catch (const sphaml::error&) {
        return 0;
    } catch (const std::exception& e) {
        bug(std::string("an exception that is not a sphaml::error: ") + e.what());
    }
    return 0;
}
