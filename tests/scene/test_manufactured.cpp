// Manufactured solutions: the second-order dual numbers against derivatives worked by hand and
// by finite differences, the manufactured scene's source against div(k grad Psi) by
// differences, and the scenes users wrote that once came back wrong while the solver said
// `converged`: Neumann walls in a conducting medium (least squares), the heat-flux datum, and
// a mean-zero box with a conductivity.

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "test_support.hpp"

using namespace sphaml;

namespace {

using dual2 = math::second_order_dual<double, 2>;

std::array<dual2, 2> point2(double x, double y) { return {math::variable<2>(x, 0), math::variable<2>(y, 1)}; }

// Neumann walls on x = 0 and x = 1, Dirichlet elsewhere.
bool on_x_walls(const auto& x) { return x[0] == 0.0 || x[0] == 1.0; }

// L∞ error of the least-squares solve of s on Np particles (η = 0.49, seed 1).
// The least-squares system of s on p with the conductivity treatment t.
template <class Scene>
sph::linear_system<double, std::int32_t> lsq_system(const sph::particle_set<double>& p, const Scene& s,
                                                    sph::conductivity_treatment t)
{
    sph::least_squares_laplacian<>::params prm;
    prm.conductivity = t;
    return sph::assemble_poisson(p, s, sph::least_squares_laplacian<>(prm));
}

template <class Scene>
double lsq_error(const Scene& s, std::int64_t np, sph::conductivity_treatment t = sph::conductivity_treatment::harmonic_mean)
{
    const auto p = test_support::particles(np, 0.49, 1);
    const auto sys = lsq_system(p, s, t);
    std::vector<double> psi;
    const auto rep = solve(sys, psi);
    REQUIRE(rep.converged());
    return scene::measure_error(p, sys, s, psi).linf;
}

} // namespace

TEST_CASE("second-order duals: value, gradient and Hessian as worked by hand", "[manufactured][dual]")
{
    // v = sin(x) y² + exp(x y) / (1 + x²)
    const double x = 0.37, y = -1.21;
    const auto d = point2(x, y);
    using std::exp, std::sin, std::cos;
    const dual2 v = sin(d[0]) * d[1] * d[1] + exp(d[0] * d[1]) / (1.0 + d[0] * d[0]);
    const double e = std::exp(x * y), q = 1.0 + x * x;
    // ∂x (e/q) = (y e q − 2x e)/q², ∂y (e/q) = x e / q
    const double ex = (y * e * q - 2 * x * e) / (q * q), ey = x * e / q;
    CHECK(v.value == Approx(std::sin(x) * y * y + e / q).epsilon(1e-14));
    CHECK(v.gradient[0] == Approx(std::cos(x) * y * y + ex).epsilon(1e-14));
    CHECK(v.gradient[1] == Approx(2 * std::sin(x) * y + ey).epsilon(1e-14));
    // ∂yy = 2 sin x + x² e / q; ∂xy = 2 y cos x + ∂x(x e / q) = 2y cos x + (e + x y e) / q − 2x² e / q²
    CHECK(v.hessian[1][1] == Approx(2 * std::sin(x) + x * x * e / q).epsilon(1e-13));
    CHECK(v.hessian[0][1] == Approx(2 * y * std::cos(x) + (e + x * y * e) / q - 2 * x * x * e / (q * q)).epsilon(1e-13));
    CHECK(v.hessian[1][0] == v.hessian[0][1]);
}

TEST_CASE("second-order duals: every function against finite differences", "[manufactured][dual]")
{
    auto f = [](const auto& p) {
        using std::sqrt, std::log, std::tanh, std::atan, std::cos, std::pow;
        return sqrt(1.0 + p[0] * p[0]) * log(2.0 + p[1]) - tanh(p[0] - p[1]) + atan(p[0] * p[1]) * cos(p[1]) +
               pow(1.5 + p[0], 2.5) - p[1] / (3.0 - p[0]);
    };
    std::mt19937 gen(7);
    std::uniform_real_distribution<double> u(-0.9, 0.9);
    const double h = 1e-4;
    for (int t = 0; t < 20; ++t) {
        const std::array<double, 2> x{u(gen), u(gen)};
        const dual2 v = f(point2(x[0], x[1]));
        auto at = [&](double dx, double dy) { return f(std::array<double, 2>{x[0] + dx, x[1] + dy}); };
        INFO("at (" << x[0] << ", " << x[1] << ")");
        CHECK(v.value == Approx(f(x)).epsilon(1e-14));
        CHECK(v.gradient[0] == Approx((at(h, 0) - at(-h, 0)) / (2 * h)).epsilon(1e-7).margin(1e-7));
        CHECK(v.gradient[1] == Approx((at(0, h) - at(0, -h)) / (2 * h)).epsilon(1e-7).margin(1e-7));
        CHECK(v.hessian[0][0] == Approx((at(h, 0) - 2 * f(x) + at(-h, 0)) / (h * h)).epsilon(1e-5).margin(1e-5));
        CHECK(v.hessian[1][1] == Approx((at(0, h) - 2 * f(x) + at(0, -h)) / (h * h)).epsilon(1e-5).margin(1e-5));
        CHECK(v.hessian[0][1] ==
              Approx((at(h, h) - at(h, -h) - at(-h, h) + at(-h, -h)) / (4 * h * h)).epsilon(1e-5).margin(1e-5));
    }
}

TEST_CASE("manufactured scenes satisfy div(k grad Psi) = f and their wall data, 2D and 3D", "[manufactured][scene]")
{
    auto psi2 = [](const auto& x) { using std::sin, std::exp; return sin(3 * x[0]) * exp(x[1]) + x[0] * x[1]; };
    auto k2 = [](const auto& x) { using std::cos; return 2.0 + cos(x[0] + 2 * x[1]); };
    const scene::manufactured_solution<double, 2, decltype(psi2), decltype(k2)> s2("2D", psi2, k2);
    auto psi3 = [](const auto& x) { using std::cos; return cos(x[0] * x[1]) + x[2] * x[2] * x[0]; };
    auto k3 = [](const auto& x) { return 1.0 + x[0] * x[0] + x[1] * x[2]; };
    const scene::manufactured_solution<double, 3, decltype(psi3), decltype(k3)> s3("3D", psi3, k3);
    const scene::manufactured_solution<double, 3, decltype(psi3), decltype(k3)> plain("3D, k off", psi3, k3, false);
    std::mt19937 gen(5);
    std::uniform_real_distribution<double> u(0.05, 0.95);
    for (int t = 0; t < 20; ++t) {
        const std::array<double, 2> x{u(gen), u(gen)};
        const std::array<double, 3> y{u(gen), u(gen), u(gen)};
        CHECK(scene::source_at(s2, x) == Approx(test_support::divergence_of_flux(s2, x, 1e-4)).epsilon(1e-6).margin(1e-6));
        CHECK(scene::source_at(s3, y) == Approx(test_support::divergence_of_flux(s3, y, 1e-4)).epsilon(1e-6).margin(1e-6));
        CHECK(scene::source_at(plain, y) == Approx(test_support::divergence_of_flux(plain, y, 1e-4)).epsilon(1e-6).margin(1e-6));
        // g_N = ∇Ψ · n on the wall y = 1 (outward +y), by a one-sided difference
        const std::array<double, 2> w{x[0], 1.0}, n{0.0, 1.0};
        const double fd = (3 * psi2(w) - 4 * psi2(std::array<double, 2>{x[0], 1.0 - 1e-5}) +
                           psi2(std::array<double, 2>{x[0], 1.0 - 2e-5})) / 2e-5;
        CHECK(s2.normal_flux(w, n) == Approx(fd).epsilon(1e-6));
    }
    CHECK_FALSE(s2.is_neumann({0.0, 0.5})); // no Neumann walls until set_neumann
}

TEST_CASE("least-squares wall rows see the conductive equation: exact for quadratic Psi, linear k",
          "[manufactured][neumann][conductivity]")
{
    // Every wall Neumann but y = 0; the constrained fit imposes k∇²ψ + ∇k·∇ψ = f at the wall.
    auto psi = [](const auto& x) { return 0.3 + x[0] - 0.7 * x[1] + 1.5 * x[0] * x[0] - 0.8 * x[0] * x[1] + 0.6 * x[1] * x[1]; };
    auto k = [](const auto& x) { return 2.0 + x[0] + 0.5 * x[1]; };
    scene::manufactured_solution<double, 2, decltype(psi), decltype(k)> s("quadratic, linear k", psi, k);
    s.set_neumann([](const std::array<double, 2>& x) { return x[1] != 0.0; });
    auto psi3 = [](const auto& x) { return x[0] * x[2] - 0.4 * x[1] * x[1] + 0.9 * x[2] * x[2] + x[1]; };
    auto k3 = [](const auto& x) { return 1.5 - 0.5 * x[0] + x[2]; };
    scene::manufactured_solution<double, 3, decltype(psi3), decltype(k3)> s3("3D quadratic, linear k", psi3, k3);
    s3.set_neumann([](const std::array<double, 3>& x) { return x[2] == 1.0 || x[0] == 0.0; });
    for (const double eta : {0.0, 0.499999}) {
        INFO("eta = " << eta);
        for (const auto t : {sph::conductivity_treatment::gradient_fit, sph::conductivity_treatment::harmonic_mean}) {
            sph::least_squares_laplacian<>::params prm;
            prm.conductivity = t;
            const auto p = test_support::particles(14, eta, 3);
            const auto sys = sph::assemble_poisson(p, s, sph::least_squares_laplacian<>(prm));
            std::vector<double> exact(sys.unknowns()), r;
            double scale = 0.0;
            for (std::size_t q = 0; q < exact.size(); ++q) exact[q] = scene::exact_at(s, p.point(sys.particle_of_unknown[q]));
            sparse::residual(sys.matrix, sys.rhs, exact, r);
            for (std::int32_t q = 0; q < sys.matrix.rows(); ++q) scale = std::max(scale, sys.matrix.diagonal_value(q));
            // the wall rows are exact whatever the interior's treatment
            double worst = 0.0;
            for (std::size_t q = 0; q < r.size(); ++q)
                if (p.is_boundary(sys.particle_of_unknown[q])) worst = std::max(worst, std::abs(r[q]));
            INFO("treatment " << sph::to_string(t));
            CHECK(worst / scale <= 1e-11);
        }
        auto p3 = sph::make_uniform_lattice<double, 3>(6);
        sph::apply_canonical_disorder(p3, {eta, 4});
        sph::least_squares_laplacian<sph::quintic_spline<double, 3>>::params prm3;
        prm3.conductivity = sph::conductivity_treatment::gradient_fit;
        const auto sys3 = sph::assemble_poisson(p3, s3, sph::least_squares_laplacian<sph::quintic_spline<double, 3>>(prm3));
        CHECK(test_support::scaled_residual(p3, sys3, s3) <= 1e-11);
    }
}

TEST_CASE("Neumann walls in a medium of k = 5 give the k = 1 field (the reported case, fixed)",
          "[manufactured][neumann][conductivity][regression]")
{
    // Reported: L∞ 0.44 / 0.21 at Np 32 / 64 for k = 5 (the wall rows imposed ∇²ψ = f), against
    // 3.0e-3 / 8.0e-4 for k = 1, every solve `converged`.
    auto psi = [](const auto& x) { using std::cos, std::sin; return cos(M_PI * x[0]) * sin(M_PI * x[1]) + x[1]; };
    auto one = [](const auto&) { return 1.0; };
    auto five = [](const auto&) { return 5.0; };
    scene::manufactured_solution<double, 2, decltype(psi), decltype(one)> s1("k = 1", psi, one);
    scene::manufactured_solution<double, 2, decltype(psi), decltype(five)> s5("k = 5", psi, five);
    s1.set_neumann([](const std::array<double, 2>& x) { return on_x_walls(x); });
    s5.set_neumann([](const std::array<double, 2>& x) { return on_x_walls(x); });
    for (const std::int64_t np : {32, 64}) {
        const double e1 = lsq_error(s1, np), e5 = lsq_error(s5, np);
        INFO("Np " << np << ": k = 1 " << e1 << ", k = 5 " << e5);
        CHECK(e5 == Approx(e1).epsilon(1e-6));
        CHECK(e5 < (np == 32 ? 3.5e-3 : 9e-4));
    }
    // the heat-flux datum q = −k ∂Ψ/∂n states the same walls
    scene::manufactured_solution<double, 2, decltype(psi), decltype(five)> q5("k = 5, heat flux", psi, five);
    q5.set_neumann([](const std::array<double, 2>& x) { return on_x_walls(x); }, false, scene::flux_datum::heat_flux);
    CHECK(q5.normal_flux({1.0, 0.3}, {1.0, 0.0}) == Approx(-5.0 * s5.normal_flux({1.0, 0.3}, {1.0, 0.0})));
    const auto p = test_support::particles(16, 0.3, 2);
    for (int op = 0; op < 2; ++op) {
        auto assemble = [&](const auto& s) {
            return op == 0 ? sph::assemble_poisson(p, s, sph::least_squares_laplacian<>{})
                           : sph::assemble_poisson(p, s, sph::brookshaw_laplacian<>{});
        };
        const auto a = assemble(s5), b = assemble(q5);
        REQUIRE(a.rhs.size() == b.rhs.size());
        for (std::size_t i = 0; i < a.rhs.size(); ++i) CHECK(b.rhs[i] == Approx(a.rhs[i]).epsilon(1e-13).margin(1e-13));
        CHECK(a.matrix.values() == b.matrix.values());
    }
}

TEST_CASE("a mean-zero box in a conducting medium balances its source with k dPsi/dn", "[manufactured][neumann][conductivity]")
{
    // Ψ = cos(πx) cos(πy): ∂Ψ/∂n = 0 on every wall, so ∫ f = ∫ ∇·(k∇Ψ) = 0 for any k. With
    // k = 3 + x the check compares ∫ f with ∮ k ∂Ψ/∂n.
    auto psi = [](const auto& x) { using std::cos; return cos(M_PI * x[0]) * cos(M_PI * x[1]); };
    auto k = [](const auto& x) { return 3.0 + x[0]; };
    scene::manufactured_solution<double, 2, decltype(psi), decltype(k)> s("insulated, k = 3 + x", psi, k);
    s.set_neumann([](const std::array<double, 2>&) { return true; }, /*mean_zero=*/true);
    // Ψ = x² + y² with k = 2: f = 8, ∂Ψ/∂n = 2 on x = 1 and y = 1, so ∮ k ∂Ψ/∂n = 8 balances
    // only with k in the surface integral (∮ ∂Ψ/∂n = 4 would not).
    auto bowl = [](const auto& x) { return x[0] * x[0] + x[1] * x[1]; };
    auto two = [](const auto&) { return 2.0; };
    scene::manufactured_solution<double, 2, decltype(bowl), decltype(two)> b("bowl, k = 2", bowl, two);
    b.set_neumann([](const std::array<double, 2>&) { return true; }, /*mean_zero=*/true);
    const auto p = test_support::particles(32, 0.3, 6);
    sph::least_squares_laplacian<>::params prm;
    prm.conductivity = sph::conductivity_treatment::gradient_fit;
    for (int c = 0; c < 2; ++c) {
        const auto sys = c == 0 ? sph::assemble_poisson(p, s, sph::least_squares_laplacian<>(prm))
                                : sph::assemble_poisson(p, b, sph::least_squares_laplacian<>(prm));
        REQUIRE(sys.mean_zero);
        std::vector<double> psi_h;
        REQUIRE(solve(sys, psi_h).converged());
        const double err = c == 0 ? scene::measure_error(p, sys, s, psi_h).linf : scene::measure_error(p, sys, b, psi_h).linf;
        INFO("scene " << c << ": Linf " << err);
        CHECK(err < 1e-2);
    }
}

TEST_CASE("across a conductivity jump the solve report carries the assembly's warning", "[manufactured][conductivity]")
{
    auto psi = [](const auto& x) { return x[0] + x[1]; };
    auto jump = [](const auto& x) { using T = std::decay_t<decltype(x[0])>; return x[0] < 0.5 ? T(1.0) : T(10.0); };
    auto smooth = [](const auto& x) { return 1.0 + x[0]; };
    const scene::manufactured_solution<double, 2, decltype(psi), decltype(jump)> materials("materials", psi, jump);
    const scene::manufactured_solution<double, 2, decltype(psi), decltype(smooth)> graded("graded", psi, smooth);
    const auto p = test_support::particles(16, 0.2, 3);
    for (const auto t : {sph::conductivity_treatment::interface_series, sph::conductivity_treatment::harmonic_mean}) {
        const auto sys = lsq_system(p, materials, t);
        std::vector<double> x;
        const auto rep = solve(sys, x);
        REQUIRE(rep.converged());
        REQUIRE(rep.warnings.size() == 1);
        CHECK_THAT(rep.warnings[0], Catch::Matchers::Contains("across a conductivity jump") &&
                                        Catch::Matchers::Contains(sph::to_string(t)));
    }
    CHECK(lsq_system(p, graded, sph::conductivity_treatment::gradient_fit).warnings.empty());
}

namespace {

// Ψ = U(t) + s V(t) / k_side + W s² across the plane s = (x − c)·m = 0 (t along it): continuous,
// with k ∂Ψ/∂s = V(t) on both sides. U quadratic and V linear make Ψ piecewise quadratic; the
// sines make it vary along the interface at every order.
template <int D>
struct layered {
    std::array<double, D> m{}, t{}; // unit normal of the plane and one tangent
    double k2 = 1000.0;
    bool quadratic = true;
    template <class P>
    auto coordinate(const P& x, const std::array<double, D>& dir) const
    {
        auto v = (x[0] - 0.5) * dir[0];
        for (int a = 1; a < D; ++a) v = v + (x[static_cast<std::size_t>(a)] - 0.5) * dir[static_cast<std::size_t>(a)];
        return v;
    }
    template <class P>
    auto psi(const P& x) const
    {
        using std::sin, std::cos;
        const auto s = coordinate(x, m), u = coordinate(x, t);
        const double k = s < 0.0 ? 1.0 : k2;
        if (quadratic) return 1.0 + u - 0.7 * u * u + s * (0.4 + 1.3 * u) / k + 0.6 * s * s;
        return sin(3.0 * u + 0.3) + s * (1.0 + 0.5 * cos(2.0 * u)) / k + 0.5 * s * s;
    }
};

template <int D, class L>
auto layered_scene(const L& layer)
{
    auto psi = [layer](const auto& x) { return layer.psi(x); };
    auto k = [layer](const auto& x) {
        using T = std::decay_t<decltype(x[0] * 1.0)>;
        return layer.coordinate(x, layer.m) < 0.0 ? T(1.0) : T(layer.k2);
    };
    scene::manufactured_solution<double, D, decltype(psi), decltype(k)> s("layered", psi, k);
    s.set_interface([layer](const std::array<double, static_cast<std::size_t>(D)>& x) { return layer.coordinate(x, layer.m); });
    return s;
}

template <class Scene, class Particles>
double worst_scaled_row(const Particles& p, const sph::linear_system<double, std::int32_t>& sys, const Scene& s)
{
    std::vector<double> exact(sys.unknowns()), r;
    for (std::size_t q = 0; q < exact.size(); ++q) exact[q] = scene::exact_at(s, p.point(sys.particle_of_unknown[q]));
    sparse::residual(sys.matrix, sys.rhs, exact, r);
    double worst = 0.0;
    for (std::size_t q = 0; q < r.size(); ++q)
        worst = std::max(worst, std::abs(r[q]) / sys.matrix.diagonal_value(static_cast<std::int32_t>(q)));
    return worst;
}

} // namespace

TEST_CASE("interface_fit is exact for piecewise quadratics across a plane at any angle, 2D and 3D",
          "[manufactured][conductivity][interface]")
{
    layered<2> plane2;
    plane2.m = {0.6, 0.8};
    plane2.t = {-0.8, 0.6};
    layered<3> plane3;
    plane3.m = {0.48, 0.6, 0.64};
    plane3.t = {0.0, 0.64, -0.6}; // orthogonal to m, not of unit length
    const auto s2 = layered_scene<2>(plane2);
    const auto s3 = layered_scene<3>(plane3);
    sph::least_squares_laplacian<>::params prm;
    prm.conductivity = sph::conductivity_treatment::interface_fit;
    sph::least_squares_laplacian<sph::quintic_spline<double, 3>>::params prm3;
    prm3.conductivity = sph::conductivity_treatment::interface_fit;
    for (const double eta : {0.0, 0.3, 0.499999}) {
        INFO("eta = " << eta);
        const auto p = test_support::particles(24, eta, 7);
        const auto sys = sph::assemble_poisson(p, s2, sph::least_squares_laplacian<>(prm));
        CHECK(worst_scaled_row(p, sys, s2) <= 1e-10);
        CHECK(sys.warnings.empty());
        auto p3 = sph::make_uniform_lattice<double, 3>(8);
        sph::apply_canonical_disorder(p3, {eta, 8});
        const auto sys3 = sph::assemble_poisson(p3, s3, sph::least_squares_laplacian<sph::quintic_spline<double, 3>>(prm3));
        CHECK(worst_scaled_row(p3, sys3, s3) <= 1e-10);
        // the series treatment is not exact here: the field varies along the interface
        prm.conductivity = sph::conductivity_treatment::interface_series;
        const auto series = sph::assemble_poisson(p, s2, sph::least_squares_laplacian<>(prm));
        CHECK(worst_scaled_row(p, series, s2) > 1e-4);
        prm.conductivity = sph::conductivity_treatment::interface_fit;
    }
}

TEST_CASE("interface_fit is second order for a field varying along the interface (the reported case, fixed)",
          "[manufactured][conductivity][interface][regression]")
{
    // Reported: interface_series across x = 1/2 on the uniform lattice, Np 32 -> 256,
    // 4.5e-2 -> 5.2e-3 (order 1.02-1.06) for a field that varies along the interface.
    layered<2> plane;
    plane.m = {1.0, 0.0};
    plane.t = {0.0, 1.0};
    plane.k2 = 10.0;
    plane.quadratic = false;
    const auto s = layered_scene<2>(plane);
    auto error = [&](std::int64_t np, double eta, sph::conductivity_treatment t) {
        sph::least_squares_laplacian<>::params prm;
        prm.conductivity = t;
        const auto p = test_support::particles(np, eta, 1);
        const auto sys = sph::assemble_poisson(p, s, sph::least_squares_laplacian<>(prm));
        std::vector<double> psi;
        const auto rep = solve(sys, psi);
        REQUIRE(rep.converged());
        CHECK(rep.warnings.empty() == (t == sph::conductivity_treatment::interface_fit));
        return scene::measure_error(p, sys, s, psi).linf;
    };
    for (const double eta : {0.0, 0.499999}) {
        const double e32 = error(32, eta, sph::conductivity_treatment::interface_fit);
        const double e64 = error(64, eta, sph::conductivity_treatment::interface_fit);
        const double series64 = error(64, eta, sph::conductivity_treatment::interface_series);
        INFO("eta = " << eta << ": interface_fit " << e32 << " -> " << e64 << ", interface_series at Np 64 " << series64);
        CHECK(std::log2(e32 / e64) > 1.8);
        CHECK(e64 < 0.1 * series64);
    }
}

TEST_CASE("interface_fit across a circle: second order on disordered particles", "[manufactured][conductivity][interface]")
{
    // k = 10 inside r0 = 1/4, 1 outside; Ψ a dipole solving the transmission problem plus a
    // radial part with a continuous flux (f = 4 k_in on both sides).
    const double r0 = 0.25, k_in = 10.0, alpha = 2.0 / (k_in + 1.0), big_b = (alpha - 1.0) * r0 * r0;
    auto psi = [=](const auto& x) {
        using std::sqrt;
        using T = std::decay_t<decltype(x[0] * 1.0)>;
        const T dx = x[0] - 0.5, dy = x[1] - 0.5, r2 = dx * dx + dy * dy;
        if (r2 < r0 * r0) return alpha * dx + r2;
        return dx * (1.0 + big_b / r2) + k_in * (r2 - r0 * r0) + r0 * r0;
    };
    auto k = [=](const auto& x) {
        using T = std::decay_t<decltype(x[0] * 1.0)>;
        const T dx = x[0] - 0.5, dy = x[1] - 0.5;
        return dx * dx + dy * dy < r0 * r0 ? T(k_in) : T(1.0);
    };
    scene::manufactured_solution<double, 2, decltype(psi), decltype(k)> s("inclusion", psi, k);
    s.set_interface([=](const std::array<double, 2>& x) { return std::hypot(x[0] - 0.5, x[1] - 0.5) - r0; });
    sph::least_squares_laplacian<>::params prm;
    prm.conductivity = sph::conductivity_treatment::interface_fit;
    double e[2];
    for (int m = 0; m < 2; ++m) {
        const auto p = test_support::particles(m == 0 ? 32 : 64, 0.499999, 3);
        const auto sys = sph::assemble_poisson(p, s, sph::least_squares_laplacian<>(prm));
        std::vector<double> x;
        REQUIRE(solve(sys, x).converged());
        e[m] = scene::measure_error(p, sys, s, x).linf;
    }
    INFO("Linf " << e[0] << " -> " << e[1]);
    CHECK(std::log2(e[0] / e[1]) > 1.8);
}

TEST_CASE("interface_fit needs the scene's level set and the least-squares operator", "[manufactured][conductivity][errors]")
{
    auto psi = [](const auto& x) { return x[0] + x[1]; };
    auto jump = [](const auto& x) { using T = std::decay_t<decltype(x[0])>; return x[0] < 0.5 ? T(1.0) : T(10.0); };
    const scene::manufactured_solution<double, 2, decltype(psi), decltype(jump)> no_level_set("materials", psi, jump);
    sph::least_squares_laplacian<>::params prm;
    prm.conductivity = sph::conductivity_treatment::interface_fit;
    const auto p = test_support::particles(16, 0.2, 3);
    CHECK_THROWS_WITH(sph::assemble_poisson(p, no_level_set, sph::least_squares_laplacian<>(prm)),
                      Catch::Matchers::Contains("interface-fit needs the interface as the scene's material_level_set"));
    sph::brookshaw_laplacian<>::params bp;
    bp.conductivity = sph::conductivity_treatment::interface_fit;
    CHECK_THROWS_WITH(sph::brookshaw_laplacian<>(bp),
                      Catch::Matchers::Contains("conductivity = interface-fit, expected harmonic, arithmetic or interface"));
    CHECK(sph::parse_conductivity_treatment("interface-fit") == sph::conductivity_treatment::interface_fit);
}
