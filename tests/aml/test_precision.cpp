// The scalar type runs through the whole pipeline: long double and __float128 (the paper
// computed in quadruple precision and drove the iteration error to ~1e-32, Fig. 5b).

#include <catch2/catch.hpp>

#include <sphaml/sphaml.hpp>

using namespace sphaml;

namespace {

template <class Scalar>
struct run_result {
    solver::solve_report report;
    std::vector<double> psi;
};

template <class Scalar>
run_result<Scalar> solve_in(double tol)
{
    auto particles = sph::make_uniform_lattice<Scalar>(16);
    sph::apply_canonical_disorder(particles, {0.3, 5});
    const scene::c2_trigonometric<Scalar> c2;
    const auto sys = sph::assemble_poisson(particles, c2, sph::brookshaw_laplacian<sph::quintic_spline<Scalar, 2>>{});
    const aml::hierarchy<Scalar> h(sys.matrix);
    solver::aml_solve_params sp;
    sp.stopping.tolerance = tol;
    sp.stopping.max_iterations = 60;
    std::vector<Scalar> x(sys.rhs.size(), Scalar(0));
    run_result<Scalar> r{solver::aml_solve(h, sys.rhs, x, sp), {}};
    for (const auto& v : x) r.psi.push_back(static_cast<double>(v));
    return r;
}

} // namespace

TEST_CASE("AML in long double converges past double precision", "[aml][precision]")
{
    const auto d = solve_in<double>(1e-14);
    const auto ld = solve_in<long double>(1e-17);
    CHECK(d.report.status == solver::solve_status::converged);
    REQUIRE(ld.report.status == solver::solve_status::converged);
    CHECK(ld.report.final_measure < 1e-17);
    for (std::size_t i = 0; i < d.psi.size(); ++i) CHECK(ld.psi[i] == Approx(d.psi[i]).epsilon(1e-11));
}

#ifdef SPHAML_HAS_FLOAT128
TEST_CASE("AML in __float128 drives the update measure (Eq. 21) to ~1e-32 as in Fig. 5b", "[aml][precision]")
{
    const auto q = solve_in<float128>(1e-32);
    const auto d = solve_in<double>(1e-14);
    INFO("quad precision history: " << Catch::Detail::stringify(q.report.history));
    REQUIRE(q.report.status == solver::solve_status::converged);
    CHECK(q.report.final_measure < 1e-32);
    CHECK(q.report.relative_residual < 1e-30);
    for (std::size_t i = 0; i < d.psi.size(); ++i) CHECK(q.psi[i] == Approx(d.psi[i]).epsilon(1e-11));
}
#endif
