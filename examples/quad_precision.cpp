// The paper computed in quadruple precision and drove the iteration error to ~1e-32
// (Fig. 5b). The whole pipeline is templated on the scalar, so the same code runs in
// GCC's __float128: kernel, particles, assembly, AML hierarchy, Eigen's dense coarse LU.

#include <cstdio>

#include <sphaml/sphaml.hpp>

int main(int argc, char** argv)
{
#ifdef SPHAML_HAS_FLOAT128
    using namespace sphaml;
    using quad = float128;
    const std::int64_t np = argc > 1 ? std::atoi(argv[1]) : 32;
    auto particles = sph::make_uniform_lattice<quad>(np);
    const scene::c1_polynomial<quad> c1;
    const auto sys = sph::assemble_poisson(particles, c1, sph::brookshaw_laplacian<sph::quintic_spline<quad, 2>>{});
    const aml::hierarchy<quad> h(sys.matrix);
    solver::aml_solve_params prm;
    prm.stopping.tolerance = 1e-32;
    prm.stopping.max_iterations = 60;
    std::vector<quad> psi(sys.rhs.size(), quad(0));
    const auto rep = solver::aml_solve(h, sys.rhs, psi, prm);
    std::printf("C1 uniform, Np = %lld, __float128, AML V(2,2): %s after %d cycles\n", static_cast<long long>(np),
                solver::to_string(rep.status), rep.iterations);
    std::printf("cycle  iteration error (Eq. 21)  relative residual\n");
    for (std::size_t k = 0; k < rep.history.size(); ++k)
        std::printf("%5zu  %24.3e  %17.3e\n", k + 1, rep.history[k], rep.residual_history[k]);
    return rep.converged() ? 0 : 1;
#else
    (void)argc;
    (void)argv;
    std::printf("this compiler has no __float128\n");
    return 0;
#endif
}
