// Tutorial 6: two materials. Heat conducts with k = 1 left of x = 1/2 and k = 1000 right of it;
// sphaml::scene::two_materials gives the exact Psi (continuous, with a continuous flux k dPsi/dx).
// At the interface the node means of k lose the least-squares operator's order; the series
// conductivity of each pair across the located interface keeps it. The program solves both
// on disordered particles and checks that the interface treatment is second order.

#include <cmath>
#include <cstdio>

#include <sphaml/sphaml.hpp>

int main()
{
    using namespace sphaml;
    const scene::two_materials<double, 2> materials(1000.0); // k2 = 1000
    bool ok = true;
    for (const auto treatment : {sph::conductivity_treatment::harmonic_mean, sph::conductivity_treatment::interface_series}) {
        sph::least_squares_laplacian<>::params prm;
        prm.conductivity = treatment;
        double previous = 0.0, order = NAN;
        for (int np : {32, 64, 128}) {
            auto particles = sph::make_uniform_lattice<double>(np);
            sph::apply_canonical_disorder(particles, {0.499999, /*seed=*/1});
            const auto sys = sph::assemble_poisson(particles, materials, sph::least_squares_laplacian<>(prm));
            std::vector<double> psi;
            const auto report = solve(sys, psi);
            const double err = scene::measure_error(particles, sys, materials, psi).linf;
            order = previous > 0.0 ? std::log2(previous / err) : NAN;
            std::printf("%-9s Np %4d: %s in %2d iterations, L-inf error %.3e, observed order %.2f\n",
                        sph::to_string(treatment), np, solver::to_string(report.status), report.iterations, err, order);
            ok = ok && report.converged();
            previous = err;
        }
        if (treatment == sph::conductivity_treatment::interface_series) ok = ok && order > 1.5 && previous < 2e-3;
    }
    return ok ? 0 : 1;
}
