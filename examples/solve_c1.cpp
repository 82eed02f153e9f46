// The smallest complete use of sphaml: the paper's C1 scene on disordered particles,
// assembled with the Brookshaw Laplacian and solved with serial Gauss-Seidel.

#include <cstdio>

#include <sphaml/sphaml.hpp>

int main()
{
    using namespace sphaml;
    auto particles = sph::make_uniform_lattice<double>(32);          // 33 x 33 particles
    sph::apply_canonical_disorder(particles, {0.499999, /*seed=*/7}); // R = eta * dx

    const scene::c1_polynomial<double> c1;
    auto sys = sph::assemble_poisson(particles, c1, sph::brookshaw_laplacian<>{}); // A psi = b, CSR + AD

    std::vector<double> psi(sys.rhs.size(), 0.0);
    solver::single_level_params prm;
    prm.stopping.criterion = solver::stopping_criterion::relative_residual;
    const auto report = solver::single_level_solve<smoother::gauss_seidel>(sys.matrix, sys.rhs, psi, prm);

    const auto err = scene::measure_error(particles, sys, c1, psi);
    std::printf("%s after %d iterations; Linf error %.3e, L2 error %.3e\n", solver::to_string(report.status),
                report.iterations, err.linf, err.l2);
    return report.converged() ? 0 : 1;
}
