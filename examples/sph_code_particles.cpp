// Tutorial 7: particles as an SPH code holds them. The unit square is filled at two
// resolutions, Δx = 1/32 for x < 1/2 and Δx/2 beyond (a 2:1 interface at x = 1/2); every
// particle carries its own volume V_i = Δx_i² and smoothing length h_i = Δx_i, and the code's
// own neighbour lists (a Verlet list with a 10 % skin, built here by brute force) replace
// sphaml's search. The field is Ψ = eˣ sin y + x y², f = ∇²Ψ = 2x, Dirichlet on the walls.

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <sphaml/sphaml.hpp>

int main()
{
    using namespace sphaml;
    const int n = 32; // coarse cells per unit length
    const double coarse = 1.0 / n, fine = coarse / 2;
    std::vector<double> x, y, volume, h;
    std::vector<bool> wall;
    auto add = [&](double px, double py, double spacing) {
        x.push_back(px);
        y.push_back(py);
        wall.push_back(px == 0.0 || px == 1.0 || py == 0.0 || py == 1.0);
        volume.push_back(spacing * spacing);
        h.push_back(spacing);
    };
    for (int j = 0; j <= n; ++j) // the coarse zone, x < 1/2
        for (int i = 0; i < n / 2; ++i) add(i * coarse, j * coarse, coarse);
    for (int j = 0; j <= 2 * n; ++j) // the fine zone, 1/2 <= x <= 1
        for (int i = n; i <= 2 * n; ++i) add(i * fine, j * fine, fine);
    sph::particle_set<double> particles(x, y, wall, coarse);
    particles.set_volumes(volume);
    particles.set_smoothing_lengths(h);

    // The code's neighbour lists: every pair closer than 1.1 × the largest support (3h).
    const double reach = 1.1 * 3.0 * coarse;
    sph::neighbour_lists lists;
    lists.offsets.push_back(0);
    for (std::size_t i = 0; i < x.size(); ++i) {
        for (std::size_t j = 0; j < x.size(); ++j)
            if (j != i && std::hypot(x[i] - x[j], y[i] - y[j]) < reach) lists.indices.push_back(static_cast<std::int64_t>(j));
        lists.offsets.push_back(static_cast<std::int64_t>(lists.indices.size()));
    }

    auto exact = [](double px, double py) { return std::exp(px) * std::sin(py) + px * py * py; };
    const scene::function_scene<double> field("two resolutions", [](double px, double) { return 2.0 * px; }, exact,
                                              exact);
    const auto sys = sph::assemble_poisson(particles, field, sph::least_squares_laplacian<>{}, {}, lists);

    std::vector<double> psi;
    const auto report = solve(sys, psi);
    const double err = scene::measure_error(particles, sys, field, psi).linf;
    std::printf("%zu particles (%d unknowns) at two resolutions, the code's neighbour lists: %s by %s in %d "
                "iterations, L-inf error %.3e\n",
                particles.size(), sys.unknowns(), solver::to_string(report.status), report.configuration.c_str(),
                report.iterations, err);
    return report.converged() && err < 1e-4 ? 0 : 1;
}
