// A downstream project: find_package(sphaml), #include <sphaml/sphaml.hpp>, solve C2.
#include <cstdio>

#include <sphaml/sphaml.hpp>

int main()
{
    auto particles = sphaml::sph::make_uniform_lattice<double>(16);
    const sphaml::scene::c2_trigonometric<double> c2;
    auto sys = sphaml::sph::assemble_poisson(particles, c2, sphaml::sph::brookshaw_laplacian<>{});
    std::vector<double> psi(sys.rhs.size(), 0.0);
    const auto rep = sphaml::solver::single_level_solve<sphaml::smoother::gauss_seidel>(sys.matrix, sys.rhs, psi);
    const auto err = sphaml::scene::measure_error(particles, sys, c2, psi);
    std::printf("consumer: %s, %d iterations, Linf error %.3e\n", sphaml::solver::to_string(rep.status),
                rep.iterations, err.linf);
    return rep.converged() && err.linf < 2e-3 ? 0 : 1;
}
