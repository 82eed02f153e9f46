// Tutorial 1: your own scene with non-zero Dirichlet values. Ψ = eˣ sin y + x² on the unit
// square: ∇²Ψ = 2, and the walls carry Ψ itself. The least-squares operator is second order,
// so halving Δx divides the error by about 4; the program checks both the error and the order.

#include <cmath>
#include <cstdio>

#include <sphaml/sphaml.hpp>

int main()
{
    using namespace sphaml;
    using point = sph::point<double, 2>; // x[0], x[1]
    auto exact = [](const point& x) { return std::exp(x[0]) * std::sin(x[1]) + x[0] * x[0]; };
    const scene::function_scene<double> mine("exp-sin", [](const point&) { return 2.0; }, // f = ∇²Ψ
                                             exact,  // Dirichlet values on the boundary particles
                                             exact); // the exact solution, for measure_error
    double previous = 0.0;
    bool ok = true;
    for (int np : {32, 64, 128}) {
        auto particles = sph::make_uniform_lattice<double>(np);
        sph::apply_canonical_disorder(particles, {0.3, /*seed=*/4});
        const auto sys = sph::assemble_poisson(particles, mine, sph::least_squares_laplacian<>{});
        std::vector<double> psi;
        const auto report = solve(sys, psi);
        const double err = scene::measure_error(particles, sys, mine, psi).linf;
        const double order = previous > 0.0 ? std::log2(previous / err) : NAN;
        std::printf("Np %4d: %s in %2d iterations, L-inf error %.3e, observed order %.2f\n", np,
                    solver::to_string(report.status), report.iterations, err, order);
        ok = ok && report.converged() && err < 1e-3 && (previous == 0.0 || order > 1.5);
        previous = err;
    }
    return ok ? 0 : 1;
}
