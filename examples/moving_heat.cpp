// Heat conduction on particles that move (docs/tutorial.md, section 8): a vortex carries the
// particles of the unit square, the temperature travels with them and diffuses implicitly
// (BDF2), and each step keeps of the multigrid hierarchy what the automatic policy finds
// worth keeping. A manufactured solution gives the error at every step; the program exits
// non-zero when a step does not converge or the error at the end exceeds 1 %.

#include <cmath>
#include <cstdio>

#include <sphaml/sphaml.hpp>

using namespace sphaml;

// Ψ(x, t) = e^{−t} sin πx sin πy + x y (1 + t): written once for numbers and for the dual
// numbers that differentiate it, so the source q = ∂Ψ/∂t + u·∇Ψ − ∇²Ψ is not derived by hand.
struct temperature {
    template <class X, class T>
    T operator()(const X& x, T t) const
    {
        using std::exp;
        using std::sin;
        const double pi = 3.14159265358979323846;
        return exp(-1.0 * t) * sin(pi * x[0]) * sin(pi * x[1]) + x[0] * x[1] * (1.0 + t);
    }
};
struct unit_conductivity {
    template <class X>
    auto operator()(const X& x) const { return x[0] * 0.0 + 1.0; }
};

int main()
{
    using motion = transient::vortex<double, 2>;
    const motion vortex{0.5}; // u = U (sin πx cos πy, −cos πx sin πy): no flow through the walls
    const transient::manufactured_heat<double, 2, temperature, unit_conductivity, motion> scene(
        "moving-heat", {}, {}, vortex, /*uses_k=*/false);

    transient::heat_stepper_params prm;
    prm.dt = 2e-3;
    prm.scheme = transient::time_scheme::bdf2;
    prm.reuse = transient::reuse_policy::automatic;
    transient::heat_stepper<double, 2, decltype(scene), sph::least_squares_laplacian<>, motion> stepper(
        sph::make_uniform_lattice<double>(48), scene, {}, prm, vortex);

    transient::step_report r;
    for (int n = 0; n < 50; ++n) {
        r = stepper.step();
        if (!r.solve.converged()) {
            std::printf("step %lld: %s\n", static_cast<long long>(r.step), r.solve.message.c_str());
            return 1;
        }
        if (r.step % 10 == 0)
            std::printf("t = %.3f: %d iterations, hierarchy %s (%s), error %.2e\n", r.time, r.solve.iterations,
                        solver::to_string(r.reuse), r.reason.c_str(), r.error_relative);
    }
    return r.error_relative < 1e-2 ? 0 : 1;
}
