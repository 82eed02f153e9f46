// Implicit heat steps on fixed and moving particles: the temporal orders of implicit Euler and
// BDF2 against manufactured solutions, the steady limit against a direct solve of the steady
// system, conservation of heat in an insulated box, every reuse policy against fresh setups,
// a hierarchy kept across a changed sparsity pattern, and the refusals.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "test_support.hpp"

#include <sphaml/transient/heat_stepper.hpp>
#include <sphaml/transient/manufactured_heat.hpp>

using namespace sphaml;
using Catch::Matchers::Contains;

namespace {

/// Quadratic in space at every time, which the least-squares operator reproduces exactly, so
/// that the error left is the time discretisation's alone.
struct quadratic_field {
    template <class X, class T>
    T operator()(const X& x, T t) const
    {
        using std::cos;
        return cos(3.0 * t) * (x[0] * x[0] + 2.0 * x[1] * x[1] + x[0] * x[1]) + x[0];
    }
};
struct unit_conductivity {
    template <class X>
    auto operator()(const X& x) const { return x[0] * 0.0 + 1.0; }
};
struct varying_conductivity {
    template <class X>
    auto operator()(const X& x) const { return 1.0 + 0.5 * x[0] * x[1]; }
};
/// The slowest cosine mode of an insulated box: Ψ = e^{−Dπ²t} Π cos(π x_a), q = 0, ∂Ψ/∂n = 0.
template <int Dim>
struct decaying_mode {
    template <class X, class T>
    T operator()(const X& x, T t) const
    {
        using std::cos;
        using std::exp;
        const double pi = 3.14159265358979323846;
        T v = exp(-Dim * pi * pi * t);
        for (int a = 0; a < Dim; ++a) v = v * cos(pi * x[static_cast<std::size_t>(a)]);
        return v;
    }
};

template <int Dim, class Psi, class K, class Motion>
using heat = transient::manufactured_heat<double, Dim, Psi, K, Motion>;

/// A field without time dependence.
struct steady_field {
    template <class X, class T>
    T operator()(const X& x, T t) const
    {
        using std::sin;
        return sin(2.0 * x[0]) * x[1] + x[1] * x[1] + 0.0 * t;
    }
};
using steady_scene = heat<2, steady_field, varying_conductivity, transient::fixed_particles<double, 2>>;
/// The steady field's scene from ψ = 0.
struct from_zero : steady_scene {
    using steady_scene::steady_scene;
    double initial_value(const std::array<double, 2>&) const { return 0.0; }
};

/// max |ψ − Ψ| at t = T after T/dt steps; `insulated`: Neumann walls all round (the least-squares
/// wall rows, whose time weight is their factor of f).
template <class Laplacian, class Motion>
double error_at_end(transient::time_scheme scheme, double dt, double end, const Motion& motion, bool insulated)
{
    heat<2, quadratic_field, unit_conductivity, Motion> s("quadratic", {}, {}, motion, false);
    if (insulated) s.set_neumann([](const std::array<double, 2>&) { return true; });
    transient::heat_stepper_params prm;
    prm.dt = dt;
    prm.scheme = scheme;
    transient::heat_stepper<double, 2, decltype(s), Laplacian, Motion> stepper(sph::make_uniform_lattice<double>(12), s,
                                                                              {}, prm, motion);
    transient::step_report r;
    const int steps = static_cast<int>(std::lround(end / dt));
    for (int n = 0; n < steps; ++n) {
        r = stepper.step();
        REQUIRE(r.solve.converged());
    }
    CHECK(std::abs(r.time - end) < 1e-12);
    return r.error_max;
}

} // namespace

TEST_CASE("temporal order: implicit Euler 1 and BDF2 2, on fixed and on moving particles", "[transient][order]")
{
    using lsq = sph::least_squares_laplacian<>;
    auto orders = [](auto motion, bool insulated, const std::string& what) {
        for (const auto scheme : {transient::time_scheme::implicit_euler, transient::time_scheme::bdf2}) {
            std::vector<double> e;
            for (const double dt : {0.05, 0.025, 0.0125})
                e.push_back(error_at_end<lsq>(scheme, dt, 0.5, motion, insulated));
            const double expected = scheme == transient::time_scheme::bdf2 ? 2.0 : 1.0;
            for (std::size_t k = 0; k + 1 < e.size(); ++k) {
                const double order = std::log2(e[k] / e[k + 1]);
                INFO(what << ", " << transient::to_string(scheme) << ": errors " << e[k] << " -> " << e[k + 1]
                          << ", order " << order);
                CHECK(order > expected - 0.15);
                CHECK(order < expected + 0.25);
            }
        }
    };
    for (const double speed : {0.0, 0.5}) {
        orders(transient::vortex<double, 2>{speed}, false, "Dirichlet walls, vortex U = " + std::to_string(speed));
        orders(transient::single_vortex<double, 2>{speed}, true, "insulated, single vortex U = " + std::to_string(speed));
    }
}

TEST_CASE("the time weights: the rows' own scaling, and a least-squares wall row's factor of f",
          "[transient][weights]")
{
    sph::assembly_params prm;
    prm.time_dependent = true;
    const auto lattice = sph::make_uniform_lattice<double>(8);
    scene::insulated_box<double> box; // Neumann on every wall
    // Brookshaw mirrors across the walls: a wall particle's row is halved per wall it lies on.
    const auto b = sph::assemble_poisson(lattice, box, sph::brookshaw_laplacian<>{}, prm);
    REQUIRE_FALSE(b.mean_zero); // the time term makes the box regular: no pinned row
    REQUIRE(b.time_weight.size() == b.particle_of_unknown.size());
    for (std::size_t k = 0; k < b.time_weight.size(); ++k) {
        const auto x = lattice.point(b.particle_of_unknown[k]);
        double expected = 1.0;
        for (const double c : x)
            if (c == 0.0 || c == 1.0) expected /= 2.0;
        CHECK(b.time_weight[k] == expected);
    }
    // Least squares: the wall rows are constraint rows, Σ c (ψ_j − ψ_i) = −(flux g_N + source f_i);
    // their weight −source is positive (ψ_i ≈ mean − f ⟨x²⟩ / 2), the equation rows' is 1.
    const auto l = sph::assemble_poisson(lattice, box, sph::least_squares_laplacian<>{}, prm);
    for (std::size_t k = 0; k < l.time_weight.size(); ++k) {
        const std::size_t p = l.particle_of_unknown[k];
        if (lattice.is_boundary(p)) {
            CHECK(l.time_weight[k] > 0.0);
            CHECK(l.time_weight[k] < 1.0);
        } else {
            CHECK(l.time_weight[k] == 1.0);
        }
    }
    // Without the flag the box asks mean_zero(): its first row is pinned and weighs nothing.
    const auto steady = sph::assemble_poisson(lattice, box, sph::least_squares_laplacian<>{});
    REQUIRE(steady.mean_zero);
    CHECK(steady.time_weight[0] == 0.0);
}

TEST_CASE("one step against a direct solve of (A + W/dt) psi = b + W psi0/dt built here", "[transient][step]")
{
    using motionless = transient::fixed_particles<double, 2>;
    heat<2, steady_field, varying_conductivity, motionless> s("k", {}, {}, {});
    s.set_neumann([](const std::array<double, 2>& x) { return x[0] == 1.0; });
    auto particles = sph::make_uniform_lattice<double>(16);
    sph::apply_canonical_disorder(particles, {0.3, 2});
    const double dt = 0.01;
    transient::heat_stepper_params prm;
    prm.dt = dt;
    prm.scheme = transient::time_scheme::implicit_euler;
    transient::heat_stepper<double, 2, decltype(s), sph::least_squares_laplacian<>> stepper(particles, s, {}, prm);
    const std::vector<double> psi0 = stepper.field();
    REQUIRE(stepper.step().solve.converged());

    sph::assembly_params ap;
    ap.time_dependent = true;
    auto sys = sph::assemble_poisson(particles, transient::frozen_scene<decltype(s), double, 2>(s, dt),
                                     sph::least_squares_laplacian<>{}, ap);
    for (std::size_t k = 0; k < sys.particle_of_unknown.size(); ++k) {
        sys.matrix.values()[static_cast<std::size_t>(sys.matrix.diagonal()[k])] += sys.time_weight[k] / dt;
        sys.rhs[k] += sys.time_weight[k] * psi0[sys.particle_of_unknown[k]] / dt;
    }
    const auto direct = sys.full_field(test_support::direct_solve(sys.matrix, sys.rhs));
    double d = 0.0, size = 0.0, change = 0.0;
    for (std::size_t p = 0; p < direct.size(); ++p) {
        d = std::max(d, std::abs(stepper.field()[p] - direct[p]));
        size = std::max(size, std::abs(direct[p]));
        change = std::max(change, std::abs(direct[p] - psi0[p]));
    }
    INFO("max |step - direct| " << d << ", max |psi1 - psi0| " << change);
    CHECK(d <= 1e-9 * size);
    CHECK(change > 1e-4 * size); // the step did move ψ: the comparison is not of two copies of ψ0
}

TEST_CASE("the steady limit: one Euler step of dt = 1e8 from zero is the steady system's direct solve",
          "[transient][steady]")
{
    // Ψ without time dependence (q = −∇·(k ∇Ψ)) from an initial value of zero, so that the step
    // has to carry the whole solution.
    auto run = [](auto laplacian, bool conductive, bool neumann) {
        from_zero s("steady", {}, {}, {}, conductive);
        if (neumann) s.set_neumann([](const std::array<double, 2>& x) { return x[0] == 0.0 || x[1] == 1.0; });
        auto particles = sph::make_uniform_lattice<double>(16);
        sph::apply_canonical_disorder(particles, {0.3, 5});
        transient::heat_stepper_params prm;
        prm.dt = 1e8;
        prm.scheme = transient::time_scheme::implicit_euler;
        transient::heat_stepper<double, 2, from_zero, decltype(laplacian)> stepper(particles, s, laplacian, prm);
        const auto r = stepper.step();
        REQUIRE(r.solve.converged());
        const auto sys = sph::assemble_poisson(particles, transient::frozen_scene<from_zero, double, 2>(s, 1e8), laplacian);
        const auto direct = sys.full_field(test_support::direct_solve(sys.matrix, sys.rhs));
        double d = 0.0, size = 0.0;
        for (std::size_t p = 0; p < direct.size(); ++p) {
            d = std::max(d, std::abs(stepper.field()[p] - direct[p]));
            size = std::max(size, std::abs(direct[p]));
        }
        INFO(laplacian.name() << (conductive ? ", k = 1 + xy/2" : ", k = 1") << (neumann ? ", Neumann on x = 0 and y = 1" : ""));
        CHECK(d <= 1e-7 * size);
    };
    for (const bool conductive : {false, true})
        for (const bool neumann : {false, true}) {
            run(sph::least_squares_laplacian<>{}, conductive, neumann);
            if (!neumann || !conductive) run(sph::brookshaw_laplacian<>{}, conductive, neumann); // mirrors on the lattice
        }
}

TEST_CASE("an insulated box without Dirichlet particles: heat conserved, the decaying mode to second order",
          "[transient][neumann]")
{
    // Brookshaw with mirrors across the walls: A is symmetric with zero row sums, so the time
    // weights' sum Σ w_k ψ_k is conserved to the solver's tolerance.
    using motionless = transient::fixed_particles<double, 2>;
    heat<2, decaying_mode<2>, unit_conductivity, motionless> s("decaying", {}, {}, {}, false);
    s.set_neumann([](const std::array<double, 2>&) { return true; });
    auto decay = [&](auto laplacian, double dt, int steps) {
        transient::heat_stepper_params prm;
        prm.dt = dt;
        transient::heat_stepper<double, 2, decltype(s), decltype(laplacian)> stepper(sph::make_uniform_lattice<double>(24),
                                                                                    s, laplacian, prm);
        transient::step_report r;
        for (int n = 0; n < steps; ++n) {
            r = stepper.step();
            REQUIRE(r.solve.converged());
        }
        return std::pair{stepper.field(), r.error_relative};
    };
    // The mean of Ψ is zero at every time; a Brookshaw step keeps the weighted sum of its ψ.
    {
        transient::heat_stepper_params prm;
        prm.dt = 0.002;
        transient::heat_stepper<double, 2, decltype(s), sph::brookshaw_laplacian<>> stepper(
            sph::make_uniform_lattice<double>(24), s, {}, prm);
        auto weighted = [&](const std::vector<double>& psi) {
            const auto sys = sph::assemble_poisson(stepper.particles(),
                                                   transient::frozen_scene<decltype(s), double, 2>(s, 0.0),
                                                   sph::brookshaw_laplacian<>{}, [] {
                                                       sph::assembly_params a;
                                                       a.time_dependent = true;
                                                       return a;
                                                   }());
            double sum = 0.0, size = 0.0;
            for (std::size_t k = 0; k < sys.particle_of_unknown.size(); ++k) {
                sum += sys.time_weight[k] * psi[sys.particle_of_unknown[k]];
                size += sys.time_weight[k] * std::abs(psi[sys.particle_of_unknown[k]]);
            }
            return std::pair{sum, size};
        };
        const auto [sum0, size0] = weighted(stepper.field());
        for (int n = 0; n < 5; ++n) REQUIRE(stepper.step().solve.converged());
        const auto [sum5, size5] = weighted(stepper.field());
        INFO("sum w psi: " << sum0 << " -> " << sum5 << " (sum w |psi| " << size0 << " -> " << size5 << ")");
        CHECK(std::abs(sum5 - sum0) <= 1e-10 * size0);
        CHECK(size5 < 0.95 * size0); // it decays
    }
    // The decaying mode itself, least squares with constraint rows on the walls (∂ψ/∂t enters
    // them through their factor of f): BDF2's fields at dt, dt/2, dt/4 on the same particles
    // converge to second order (their differences remove the spatial error), and the error
    // against Ψ is the spatial one of Np 24.
    const auto [f1, e1] = decay(sph::least_squares_laplacian<>{}, 0.01, 5);
    const auto [f2, e2] = decay(sph::least_squares_laplacian<>{}, 0.005, 10);
    const auto [f4, e4] = decay(sph::least_squares_laplacian<>{}, 0.0025, 20);
    double d12 = 0.0, d24 = 0.0;
    for (std::size_t p = 0; p < f1.size(); ++p) {
        d12 = std::max(d12, std::abs(f1[p] - f2[p]));
        d24 = std::max(d24, std::abs(f2[p] - f4[p]));
    }
    INFO("max |psi(dt) - psi(dt/2)| " << d12 << ", then " << d24 << "; relative errors " << e1 << ", " << e2 << ", "
                                      << e4);
    CHECK(std::log2(d12 / d24) > 1.8);
    CHECK(std::log2(d12 / d24) < 2.3);
    CHECK(e4 < 0.02);
}

TEST_CASE("every reuse policy reaches the fresh setup's field on a moving vortex with walls and a conductivity",
          "[transient][reuse]")
{
    using motion = transient::single_vortex<double, 2>; // no slip: the Neumann wall's particles stay
    heat<2, quadratic_field, varying_conductivity, motion> s("vortex", {}, {}, motion{0.8});
    s.set_neumann([](const std::array<double, 2>& x) { return x[0] == 1.0; });
    auto run = [&](transient::reuse_policy policy, std::vector<transient::step_report>& reports) {
        transient::heat_stepper_params prm;
        prm.dt = 0.02;
        prm.reuse = policy;
        transient::heat_stepper<double, 2, decltype(s), sph::least_squares_laplacian<>, motion> stepper(
            sph::make_uniform_lattice<double>(16), s, {}, prm, motion{0.8});
        for (int n = 0; n < 8; ++n) {
            reports.push_back(stepper.step());
            // "converged" against the step system's residual recomputed here from the field
            const auto& sys = *stepper.last_system();
            std::vector<double> x(sys.particle_of_unknown.size()), r;
            for (std::size_t k = 0; k < x.size(); ++k) x[k] = stepper.field()[sys.particle_of_unknown[k]];
            sparse::residual(sys.matrix, sys.rhs, x, r);
            const double relative = sparse::norm2(r) / sparse::norm2(sys.rhs);
            INFO("policy " << transient::to_string(policy) << ", step " << reports.back().step << ": |b - A psi|/|b| = "
                           << relative);
            if (reports.back().solve.converged()) CHECK(relative <= prm.solver.tolerance);
        }
        return stepper.field();
    };
    std::vector<transient::step_report> fresh_reports;
    const auto fresh = run(transient::reuse_policy::fresh, fresh_reports);
    for (const auto& r : fresh_reports) {
        REQUIRE(r.solve.converged());
        CHECK(r.reuse == solver::hierarchy_reuse::none);
    }
    for (const auto policy : {transient::reuse_policy::interpolation, transient::reuse_policy::splitting,
                              transient::reuse_policy::hierarchy, transient::reuse_policy::automatic}) {
        std::vector<transient::step_report> reports;
        const auto field = run(policy, reports);
        INFO("policy " << transient::to_string(policy));
        double d = 0.0, size = 0.0;
        for (std::size_t p = 0; p < field.size(); ++p) {
            d = std::max(d, std::abs(field[p] - fresh[p]));
            size = std::max(size, std::abs(fresh[p]));
        }
        CHECK(d <= 1e-9 * size);
        CHECK(reports.front().reuse == solver::hierarchy_reuse::none);
        CHECK(reports.front().reason == "the first step: nothing to reuse");
        if (policy == transient::reuse_policy::automatic)
            CHECK(std::any_of(reports.begin(), reports.end(),
                              [](const auto& r) { return r.reuse == solver::hierarchy_reuse::hierarchy; }));
        for (std::size_t n = 1; n < reports.size(); ++n) {
            INFO("step " << reports[n].step << ": " << reports[n].reason);
            CHECK(reports[n].solve.converged());
            if (policy == transient::reuse_policy::automatic) CHECK(reports[n].reason.rfind("auto: ", 0) == 0);
            else CHECK(reports[n].reuse != solver::hierarchy_reuse::none);
            // the same field at every step: the same error as the fresh setups' (k varies, so the
            // operator is not exact on the quadratic Ψ: about 0.3 % at Np 16)
            CHECK(std::abs(reports[n].error_max - fresh_reports[n].error_max) <= 1e-8 * fresh_reports[n].error_max);
            CHECK(reports[n].error_relative < 1e-2);
        }
    }
}

TEST_CASE("a hierarchy kept across moved particles preconditions the new matrix", "[transient][refresh]")
{
    auto system = [](unsigned seed) {
        auto particles = sph::make_uniform_lattice<double>(20);
        sph::apply_canonical_disorder(particles, {0.4, seed});
        return sph::assemble_poisson(particles, scene::c1_polynomial<double>{}, sph::brookshaw_laplacian<>{});
    };
    const auto before = system(3), after = system(4);
    REQUIRE(before.matrix.rows() == after.matrix.rows());
    REQUIRE(before.matrix.col_idx() != after.matrix.col_idx()); // another pattern on the same unknowns
    const auto direct = test_support::direct_solve(after.matrix, after.rhs);
    std::vector<solver::poisson_solver_options> configurations(4);
    configurations[1].precision = solver::precision_mode::mixed;
    configurations[2].precision = solver::precision_mode::coarse_float;
    configurations[3].method = solver::configuration::paper;
    configurations[3].max_iterations = 200;
    for (const auto& opt : configurations)
    for (const auto reuse : {solver::hierarchy_reuse::none, solver::hierarchy_reuse::splitting,
                             solver::hierarchy_reuse::interpolation, solver::hierarchy_reuse::hierarchy}) {
        INFO("reuse " << solver::to_string(reuse) << ", precision " << solver::to_string(opt.precision) << ", "
                      << solver::to_string(opt.method));
        solver::poisson_solver<double> s(before.matrix, opt);
        const auto done = s.refresh(after.matrix, reuse);
        const bool rebuilt = opt.precision == solver::precision_mode::coarse_float &&
                             reuse != solver::hierarchy_reuse::hierarchy;
        CHECK(done == (rebuilt ? solver::hierarchy_reuse::none : reuse));
        std::vector<double> x;
        const auto r = s.solve(after.rhs, x);
        REQUIRE(r.converged());
        double d = 0.0, size = 0.0;
        for (std::size_t k = 0; k < x.size(); ++k) {
            d = std::max(d, std::abs(x[k] - direct[k]));
            size = std::max(size, std::abs(direct[k]));
        }
        CHECK(d <= 1e-9 * size);
        CHECK(r.iterations < (opt.method == solver::configuration::paper ? 200 : 40));
    }
}

TEST_CASE("3D: a vortex that keeps the particles in the cube, BDF2 on the quadratic field", "[transient][three-d]")
{
    using motion = transient::vortex<double, 3>;
    const heat<3, quadratic_field, unit_conductivity, motion> s("vortex-3D", {}, {}, motion{0.5}, false);
    transient::heat_stepper_params prm;
    prm.dt = 0.02;
    transient::heat_stepper<double, 3, decltype(s), sph::least_squares_laplacian<sph::quintic_spline<double, 3>>, motion>
        stepper(sph::make_uniform_lattice<double, 3>(8), s, {}, prm, motion{0.5});
    for (int n = 0; n < 5; ++n) {
        const auto r = stepper.step();
        REQUIRE(r.solve.converged());
        CHECK(r.error_relative < 1e-3);
    }
    // The free particles moved, the boundary particles stayed.
    const auto start = sph::make_uniform_lattice<double, 3>(8);
    double moved = 0.0, wall = 0.0;
    for (std::size_t p = 0; p < start.size(); ++p)
        for (int a = 0; a < 3; ++a) {
            const double d = std::abs(stepper.particles().coordinate(a)[p] - start.coordinate(a)[p]);
            (start.is_boundary(p) ? wall : moved) = std::max(start.is_boundary(p) ? wall : moved, d);
        }
    CHECK(moved > 0.01);
    CHECK(wall == 0.0);
}

TEST_CASE("transient bad input: the step, a velocity through a wall, a replaced layout", "[transient][bad-input]")
{
    using motionless = transient::fixed_particles<double, 2>;
    const heat<2, quadratic_field, unit_conductivity, motionless> s("q", {}, {}, {}, false);
    using stepper_t = transient::heat_stepper<double, 2, decltype(s), sph::least_squares_laplacian<>>;
    for (const double dt : {0.0, -1.0, std::numeric_limits<double>::infinity(), std::nan("")}) {
        transient::heat_stepper_params prm;
        prm.dt = dt;
        CHECK_THROWS_AS(stepper_t(sph::make_uniform_lattice<double>(8), s, {}, prm), invalid_parameter);
        CHECK_THROWS_WITH(stepper_t(sph::make_uniform_lattice<double>(8), s, {}, prm),
                          Contains("heat_stepper: dt = ") && Contains("expected a positive finite step"));
    }
    transient::heat_stepper_params prm;
    prm.dt = 0.1;
    prm.automatic.cost_fraction = 0.0;
    CHECK_THROWS_WITH(stepper_t(sph::make_uniform_lattice<double>(8), s, {}, prm), Contains("cost_fraction = 0"));

    struct drift { // u = (2, 0): through the wall x = 1 within a step of 0.1
        sph::point<double, 2> velocity(const sph::point<double, 2>&, double) const { return {2.0, 0.0}; }
        bool moves() const { return true; }
        std::string name() const { return "drift"; }
    };
    const heat<2, quadratic_field, unit_conductivity, drift> ds("drift", {}, {}, {}, false);
    prm.automatic = {};
    transient::heat_stepper<double, 2, decltype(ds), sph::least_squares_laplacian<>, drift> drifting(
        sph::make_uniform_lattice<double>(8), ds, {}, prm);
    CHECK_THROWS_AS(drifting.step(), invalid_particles);
    transient::heat_stepper<double, 2, decltype(ds), sph::least_squares_laplacian<>, drift> again(
        sph::make_uniform_lattice<double>(8), ds, {}, prm);
    CHECK_THROWS_WITH(again.step(), Contains("motion 'drift' carries particle") && Contains("outside the walls"));

    // A vortex that slips along a Neumann wall, whose particles stay: refused, naming the particle.
    using slip = transient::vortex<double, 2>;
    heat<2, quadratic_field, unit_conductivity, slip> ns("slip", {}, {}, slip{0.5}, false);
    ns.set_neumann([](const std::array<double, 2>& x) { return x[1] == 0.0; });
    transient::heat_stepper<double, 2, decltype(ns), sph::least_squares_laplacian<>, slip> slipping(
        sph::make_uniform_lattice<double>(8), ns, {}, prm, slip{0.5});
    CHECK_THROWS_AS(slipping.step(), invalid_parameter);
    CHECK_THROWS_WITH(slipping.step(), Contains("motion 'vortex' moves at") &&
                                           Contains("past the Neumann wall particle 1 at (0.125, 0)") &&
                                           Contains("single_vortex"));

    stepper_t stepper(sph::make_uniform_lattice<double>(8), s, {}, prm);
    REQUIRE(stepper.step().solve.converged());
    auto larger = sph::make_uniform_lattice<double>(10);
    std::vector<double> psi(larger.size(), 1.0);
    CHECK_THROWS_WITH(stepper.replace_particles(larger, std::vector<double>(3, 1.0)),
                      Contains("3 values for " + std::to_string(larger.size()) + " particles"));
    psi[4] = std::nan("");
    CHECK_THROWS_WITH(stepper.replace_particles(larger, psi), Contains("value of particle 4 is nan"));
    psi[4] = 1.0;
    stepper.replace_particles(larger, psi);
    const auto r = stepper.step();
    CHECK(r.reuse == solver::hierarchy_reuse::none);
    CHECK_THAT(r.reason, Contains("the layout was replaced (81 particles, now 121)") && Contains("a fresh setup"));
    CHECK(r.scheme == transient::time_scheme::implicit_euler); // the history did not survive the new layout
    CHECK(r.solve.converged());
}
