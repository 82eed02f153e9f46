// The smallest program: particles -> scene -> solve -> error (the README shows it whole).
#include <cstdio>
#include <sphaml/sphaml.hpp>

int main()
{
    using namespace sphaml;
    auto particles = sph::make_uniform_lattice<double>(128);          // 129 x 129 particles on [0,1]^2
    sph::apply_canonical_disorder(particles, {0.499999, /*seed=*/1}); // each moved up to dx/2
    const scene::c1_polynomial<double> c1;                            // the paper's C1: source, walls, exact
    const auto sys = sph::assemble_poisson(particles, c1, sph::least_squares_laplacian<>{});

    std::vector<double> psi;
    const auto report = solve(sys, psi); // picks the configuration from the matrix
    const auto err = scene::measure_error(particles, sys, c1, psi);
    std::printf("%s by %s in %d iterations, L-inf error %.2e\n", solver::to_string(report.status),
                report.configuration.c_str(), report.iterations, err.linf);
    return report.converged() && err.linf < 2e-5 ? 0 : 1;
}
