// How large is the discretization error when the exact solution is unknown? Solve the scene at
// Np = 16, 32, 64, 128, extrapolate the values at the 49 fixed sensors (repeated Richardson
// extrapolation), and read the estimate. The scene: ∇²Ψ = 1 on the unit square with Ψ = 0 on
// the walls, which has no closed form; the program checks the estimate against the centre value
// of its Fourier series, Ψ(½, ½) = −0.0736713532814…

#include <cmath>
#include <cstdio>
#include <vector>

#include <sphaml/sphaml.hpp>

int main()
{
    using namespace sphaml;
    const scene::function_scene<double, 2> unit_source(
        "unit-source", [](double, double) { return 1.0; }, [](double, double) { return 0.0; });

    std::vector<scene::sensor_values<double, 2>> sensors;
    for (std::int64_t np = 16; np <= 128; np *= 2) {
        const auto particles = sph::make_uniform_lattice<double>(np); // the same 49 sensors at every Np
        const auto sys = sph::assemble_poisson(particles, unit_source, sph::least_squares_laplacian<>{});
        std::vector<double> psi;
        if (!sphaml::solve(sys, psi).converged()) return 1;
        sensors.push_back(scene::sample_sensors(particles, sys, psi));
    }
    scene::richardson_params prm; // orders 2, 3, 4, …: the least-squares operator's expansion
    const auto rre = scene::richardson_extrapolate(sensors, prm);

    std::printf("error estimate of the Np = 128 solution at the sensors: %.2e (uncertainty %.2e)\n",
                rre.estimate_linf, rre.uncertainty_linf);
    for (const auto& w : rre.warnings) std::printf("warning: %s\n", w.c_str());

    // The centre sensor, against the Fourier series (independent of sphaml).
    const double pi = math::pi<double>();
    double series = 0.0;
    for (int n = 1; n < 60; n += 2) series += ((n / 2) % 2 ? -1.0 : 1.0) / (n * n * n * std::cosh(n * pi / 2));
    const double centre = -(0.125 - 4.0 / (pi * pi * pi) * series);
    for (std::size_t s = 0; s < sensors.back().points.size(); ++s) {
        const auto& p = sensors.back().points[s];
        if (p[0] != 0.5 || p[1] != 0.5) continue;
        const double error = std::abs(sensors.back().values[s] - centre);
        std::printf("centre: plain %.10f, series %.10f, true error %.2e, estimated %.2e +- %.2e\n",
                    sensors.back().values[s], centre, error, std::abs(rre.estimate[s]), rre.uncertainty[s]);
        return error <= rre.uncertainty[s] ? 0 : 1; // the uncertainty brackets the true error
    }
    return 1;
}
