// Tutorial 6: heat conduction. First two materials. Heat conducts with k = 1 left of x = 1/2 and k = 1000 right of it;
// sphaml::scene::two_materials gives the exact Psi (continuous, with a continuous flux k dPsi/dx).
// At the interface the node means of k lose the least-squares operator's order; the series
// conductivity of each pair across the located interface keeps it for this field (its flux is
// normal to the interface), and the interface fit (the neighbours across modelled by the jump
// conditions; two_materials gives the interface as its level set) keeps it for any field. The
// program solves all three on disordered particles and checks that the interface treatments
// are second order. Then a
// heated wall: heat flows in through x = 1 and out through x = 0 (Neumann data), the other walls
// hold Psi (Dirichlet); the least-squares operator's wall rows keep its second order.

#include <cmath>
#include <cstdio>

#include <sphaml/sphaml.hpp>

int main()
{
    using namespace sphaml;
    const scene::two_materials<double, 2> materials(1000.0); // k2 = 1000
    bool ok = true;
    for (const auto treatment : {sph::conductivity_treatment::harmonic_mean, sph::conductivity_treatment::interface_series,
                                 sph::conductivity_treatment::interface_fit}) {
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
        if (treatment != sph::conductivity_treatment::harmonic_mean) ok = ok && order > 1.5 && previous < 2e-3;
    }
    const scene::heated_wall<double, 2> heated; // Psi = e^x sin y, dPsi/dn given on x = 0 and 1
    double previous = 0.0, order = NAN;
    for (int np : {32, 64, 128}) {
        auto particles = sph::make_uniform_lattice<double>(np);
        sph::apply_canonical_disorder(particles, {0.499999, /*seed=*/1});
        // the wall particles of x = 0 and x = 1 are unknowns: (np - 1) (np + 1) of them in all
        const auto sys = sph::assemble_poisson(particles, heated, sph::least_squares_laplacian<>{});
        std::vector<double> psi;
        const auto report = solve(sys, psi);
        const double err = scene::measure_error(particles, sys, heated, psi).linf;
        order = previous > 0.0 ? std::log2(previous / err) : NAN;
        std::printf("heated wall Np %4d: %d unknowns, %s in %2d iterations, L-inf error %.3e, observed order %.2f\n", np,
                    sys.unknowns(), solver::to_string(report.status), report.iterations, err, order);
        ok = ok && report.converged() && sys.unknowns() == (np - 1) * (np + 1);
        previous = err;
    }
    ok = ok && order > 1.5;
    return ok ? 0 : 1;
}
