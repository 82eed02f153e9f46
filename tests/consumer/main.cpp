// A downstream project: find_package(sphaml), #include <sphaml/sphaml.hpp>, solve C2 in 2D
// and C2-3D on the unit cube.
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
    std::printf("consumer 2D: %s, %d iterations, Linf error %.3e\n", sphaml::solver::to_string(rep.status),
                rep.iterations, err.linf);

    // 3D: 17³ particles with canonical disorder, the least-squares operator, AML-GMRES.
    auto cube = sphaml::sph::make_uniform_lattice<double, 3>(16);
    sphaml::sph::apply_canonical_disorder(cube, {0.499999, 1});
    const sphaml::scene::c2_trigonometric<double, 3> c2_3d;
    auto sys3 = sphaml::sph::assemble_poisson(cube, c2_3d,
                                              sphaml::sph::least_squares_laplacian<sphaml::sph::quintic_spline<double, 3>>{});
    const sphaml::aml::hierarchy<double> amg(sys3.matrix);
    std::vector<double> psi3(sys3.rhs.size(), 0.0);
    const auto rep3 = sphaml::solver::gmres(sys3.matrix, sys3.rhs, psi3,
                                            sphaml::solver::aml_preconditioner<sphaml::aml::hierarchy<double>>{amg});
    const auto err3 = sphaml::scene::measure_error(cube, sys3, c2_3d, psi3);
    std::printf("consumer 3D: %s, %d iterations, Linf error %.3e\n", sphaml::solver::to_string(rep3.status),
                rep3.iterations, err3.linf);
    const bool ok = rep.converged() && err.linf < 2e-3 && rep3.converged() && err3.linf < 1e-3;
    if (ok) std::printf("consumer: converged\n");
    return ok ? 0 : 1;
}
