// Tutorial 2: your own particle layout on a non-square domain. The rectangle [0, 2] x [0, 1]
// holds jittered free particles; three layers of Dirichlet particles outside each wall fill
// the kernel's support (3h at h = dx), as SPH codes place wall particles. The field is the
// harmonic Ψ = eˣ sin y (no source), given on the wall particles.

#include <cmath>
#include <cstdio>
#include <random>

#include <sphaml/sphaml.hpp>

int main()
{
    using namespace sphaml;
    const int nx = 128, ny = 64, layers = 3; // dx = 1/64
    const double dx = 1.0 / ny;
    std::vector<double> x, y;
    std::vector<bool> wall;
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> jitter(-0.2 * dx, 0.2 * dx);
    for (int j = -layers; j <= ny + layers; ++j)
        for (int i = -layers; i <= nx + layers; ++i) {
            const bool inside = i > 0 && i < nx && j > 0 && j < ny;
            x.push_back(i * dx + (inside ? jitter(rng) : 0.0));
            y.push_back(j * dx + (inside ? jitter(rng) : 0.0));
            wall.push_back(!inside);
        }
    const sph::particle_set<double> particles(x, y, wall, dx);

    auto exact = [](double px, double py) { return std::exp(px) * std::sin(py); };
    const scene::function_scene<double> harmonic("harmonic", [](double, double) { return 0.0; }, exact, exact);
    const auto sys = sph::assemble_poisson(particles, harmonic, sph::least_squares_laplacian<>{});

    std::vector<double> psi;
    const auto report = solve(sys, psi);
    const double err = scene::measure_error(particles, sys, harmonic, psi).linf;
    std::printf("%zu particles, %d unknowns: %s by %s in %d iterations, L-inf error %.3e\n", particles.size(),
                sys.unknowns(), solver::to_string(report.status), report.configuration.c_str(), report.iterations,
                err);
    return report.converged() && err < 1e-5 ? 0 : 1;
}
