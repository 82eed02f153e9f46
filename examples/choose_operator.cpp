// Tutorial 3: choosing operator and solver. On disordered particles (η = 0.499999) the
// Brookshaw operator stops converging near 1e-2 while the least-squares operator is second
// order; auto picks AML-CG for the first (symmetric) and AML-GMRES for the second. The
// paper's solver, one option away, gives the same answer more slowly.

#include <cstdio>

#include <sphaml/sphaml.hpp>

int main()
{
    using namespace sphaml;
    auto particles = sph::make_uniform_lattice<double>(256);
    sph::apply_canonical_disorder(particles, {0.499999, /*seed=*/1});
    const scene::c2_trigonometric<double> c2;
    const auto brookshaw = sph::assemble_poisson(particles, c2, sph::brookshaw_laplacian<>{});
    const auto lsq2 = sph::assemble_poisson(particles, c2, sph::least_squares_laplacian<>{});

    auto run = [&](const char* label, const sph::linear_system<double>& sys, solver::configuration method) {
        poisson_solver_options opt;
        opt.method = method;
        opt.paper_criterion = solver::stopping_criterion::relative_residual; // the same rule for all
        std::vector<double> psi;
        const auto rep = poisson_solver<double>(sys.matrix, opt).solve(sys.rhs, psi);
        const double err = scene::measure_error(particles, sys, c2, psi).linf;
        std::printf("%-26s %-11s %-10s %3d its  setup %.3f s  solve %.3f s  L-inf error %.2e\n", label,
                    rep.configuration.c_str(), solver::to_string(rep.status), rep.iterations, rep.setup_seconds,
                    rep.solve_seconds, err);
        return rep.converged() ? err : 1.0;
    };
    const double e_brookshaw = run("Brookshaw, auto", brookshaw, solver::configuration::automatic);
    const double e_paper = run("Brookshaw, the paper's AML", brookshaw, solver::configuration::paper);
    const double e_lsq2 = run("least squares, auto", lsq2, solver::configuration::automatic);
    // The same discrete solution from both solvers; the operator decides the accuracy.
    const bool same = std::abs(e_brookshaw - e_paper) < 1e-6 * e_brookshaw;
    return same && e_lsq2 < 0.01 * e_brookshaw ? 0 : 1;
}
