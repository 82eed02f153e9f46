// Bad input to the library, one case per test section: each raises the documented sphaml
// error type whose message names the value given and what was expected.

#include <catch2/catch.hpp>

#include <cmath>
#include <initializer_list>
#include <limits>
#include <string>

#include "test_support.hpp"

using namespace sphaml;

namespace {

const double nan_value = std::numeric_limits<double>::quiet_NaN();
const double inf_value = std::numeric_limits<double>::infinity();

/// Matches a sphaml::error whose message contains every one of the given parts.
class says : public Catch::MatcherBase<error> {
public:
    says(std::initializer_list<std::string> parts) : parts_(parts) {}
    bool match(const error& e) const override
    {
        const std::string what = e.what();
        for (const auto& p : parts_)
            if (what.find(p) == std::string::npos) return false;
        return true;
    }
    std::string describe() const override
    {
        std::string d = "has a message containing";
        for (const auto& p : parts_) d += " \"" + p + "\"";
        return d;
    }

private:
    std::vector<std::string> parts_;
};

using csr = sparse::csr_matrix<double, std::int32_t>;

const sph::linear_system<double, std::int32_t>& small_system()
{
    static const auto sys = test_support::brookshaw_system(8, 0.0, scene::c1_polynomial<double>{});
    return sys;
}

} // namespace

TEST_CASE("bad input: eta outside [0, 0.5)", "[bad_input][particles]")
{
    auto p = sph::make_uniform_lattice<double>(8);
    for (const double eta : {0.5, 0.75, -0.1, -0.0000001}) {
        INFO("eta = " << eta);
        REQUIRE_THROWS_MATCHES(sph::apply_canonical_disorder(p, {eta, 1}), invalid_parameter,
                               says({"eta = " + to_text(eta), "expected 0 <= eta < 0.5"}));
    }
    REQUIRE_THROWS_MATCHES(sph::apply_canonical_disorder(p, {nan_value, 1}), invalid_parameter,
                           says({"eta = nan", "expected 0 <= eta < 0.5"}));
    REQUIRE_THROWS_MATCHES(sph::apply_canonical_disorder(p, {inf_value, 1}), invalid_parameter,
                           says({"eta = inf", "expected 0 <= eta < 0.5"}));
    // The particles are untouched by a refused call, and the edges of the range are accepted.
    CHECK(p.x() == sph::make_uniform_lattice<double>(8).x());
    CHECK_NOTHROW(sph::apply_canonical_disorder(p, {0.0, 1}));
    CHECK_NOTHROW(sph::apply_canonical_disorder(p, {0.499999, 1}));
}

TEST_CASE("bad input: Np < 2", "[bad_input][particles]")
{
    for (const std::int64_t np : {1, 0, -4}) {
        INFO("np = " << np);
        REQUIRE_THROWS_MATCHES(sph::make_uniform_lattice<double>(np), invalid_parameter,
                               says({"np = " + std::to_string(np), "expected np >= 2"}));
    }
    REQUIRE_THROWS_MATCHES(sph::make_uniform_lattice<double>(8, {1}), invalid_parameter,
                           says({"sensor_np = 1", "expected >= 2"}));
}

TEST_CASE("bad input: Np so large that (Np+1)^2 overflows the index type, refused before allocating",
          "[bad_input][particles]")
{
    // 46340^2 > 2^31 - 1 >= 46339^2 ... (Np + 1)^2 must fit: Np <= 46339 for int32.
    CHECK(sph::max_lattice_np<std::int32_t>() == 46339);
    REQUIRE_THROWS_MATCHES((sph::make_uniform_lattice<double, 2, std::int32_t>(46340)), invalid_parameter,
                           says({"np = 46340", "more than the index type holds", "expected np <= 46339"}));
    // For 64-bit indices the refused sizes (> 3e9 per side, ~1e19 particles) could never be
    // allocated: a std::bad_alloc or a length_error here would mean the check came too late.
    CHECK(sph::max_lattice_np<std::int64_t>() == 3037000498);
    REQUIRE_THROWS_MATCHES((sph::make_uniform_lattice<double, 2, std::int64_t>(3037000499)), invalid_parameter,
                           says({"np = 3037000499", "expected np <= 3037000498"}));
    REQUIRE_THROWS_MATCHES(
        (sph::make_uniform_lattice<double, 2, std::int64_t>(std::numeric_limits<std::int64_t>::max())),
        invalid_parameter, says({"np = 9223372036854775807", "expected np <= 3037000498"}));
    // The unknowns of a system must fit its column index type too: 199^2 = 39601 > 32767.
    const auto p = sph::make_uniform_lattice<double>(200);
    REQUIRE_THROWS_MATCHES(
        (sph::assemble_poisson<std::int16_t>(p, scene::c1_polynomial<double>{}, sph::brookshaw_laplacian<>{})),
        invalid_parameter, says({"39601 unknowns do not fit the index type", "max 32767"}));
}

TEST_CASE("bad input: kappa <= 0 or non-finite", "[bad_input][assembly]")
{
    for (const double kappa : {0.0, -1.0, -1e-300, nan_value, inf_value, -inf_value}) {
        INFO("kappa = " << kappa);
        const auto expected = "kappa = " + to_text(kappa);
        REQUIRE_THROWS_MATCHES(sph::brookshaw_laplacian<>({kappa, 0.0}), invalid_parameter,
                               says({"brookshaw_laplacian: " + expected, "expected a positive finite"}));
        REQUIRE_THROWS_MATCHES(sph::least_squares_laplacian<>({kappa, 1e-10}), invalid_parameter,
                               says({"least_squares_laplacian: " + expected, "expected a positive finite"}));
    }
    REQUIRE_THROWS_MATCHES(sph::brookshaw_laplacian<>({1.0, -0.5}), invalid_parameter,
                           says({"volume = -0.5", "expected a finite value >= 0"}));
    // A default-constructed Laplacian whose parameters are edited later is checked at assembly.
    sph::brookshaw_laplacian<> lap;
    auto edited = lap.parameters();
    edited.kappa = -2.0;
    REQUIRE_THROWS_MATCHES(sph::brookshaw_laplacian<>(edited), invalid_parameter, says({"kappa = -2"}));
}

TEST_CASE("bad input: particles closer than the coincidence tolerance", "[bad_input][assembly]")
{
    const scene::c1_polynomial<double> c1;
    // Exactly coincident free particles 2 and 3 of a user layout.
    const sph::particle_set<double> same({0.0, 1.0, 0.5, 0.5}, {0.0, 0.0, 0.5, 0.5}, {true, true, false, false}, 0.25);
    REQUIRE_THROWS_MATCHES(sph::assemble_poisson(same, c1, sph::brookshaw_laplacian<>{}), invalid_particles,
                           says({"particles 2 and 3 are 0 apart", "expected at least " + to_text(1e-8 * 0.25), "coincident"}));
    // 1e-12 apart: closer than 1e-8 dx, the tolerance, but not identical.
    const sph::particle_set<double> close({0.0, 1.0, 0.5, 0.5 + 1e-12}, {0.0, 0.0, 0.5, 0.5},
                                          {true, true, false, false}, 0.25);
    REQUIRE_THROWS_MATCHES(sph::assemble_poisson(close, c1, sph::brookshaw_laplacian<>{}), invalid_particles,
                           says({"particles 2 and 3 are 9.9997", "e-13 apart, expected at least " + to_text(1e-8 * 0.25)}));
    // A lattice particle moved onto its neighbour after the layout was made.
    auto lattice = sph::make_uniform_lattice<double>(8);
    lattice.x()[40] = lattice.x()[41];
    REQUIRE_THROWS_MATCHES(sph::assemble_poisson(lattice, c1, sph::brookshaw_laplacian<>{}), invalid_particles,
                           says({"particles 40 and 41 are 0 apart", "coincident"}));
    // The tolerance is a parameter: 1e-3 dx refuses 1e-5 apart, the default accepts it.
    const sph::particle_set<double> near({0.0, 1.0, 0.5, 0.5 + 1e-5, 0.3}, {0.0, 0.0, 0.5, 0.5, 0.5},
                                         {true, true, false, false, false}, 0.25);
    CHECK_NOTHROW(sph::assemble_poisson(near, c1, sph::brookshaw_laplacian<>{}));
    REQUIRE_THROWS_MATCHES(sph::assemble_poisson(near, c1, sph::brookshaw_laplacian<>{}, {1e-3}), invalid_particles,
                           says({"particles 2 and 3", "expected at least 0.00025"}));
}

TEST_CASE("bad input: an isolated particle with no neighbours", "[bad_input][assembly]")
{
    const sph::particle_set<double> p({0.0, 0.1, 5.0}, {0.0, 0.0, 5.0}, {true, false, false}, 0.1);
    REQUIRE_THROWS_MATCHES(sph::assemble_poisson(p, scene::c1_polynomial<double>{}, sph::brookshaw_laplacian<>{}),
                           invalid_particles,
                           says({"particle 2 at (5, 5) has no neighbour within 0.3", "expected at least one",
                                 "isolated"}));
}

TEST_CASE("bad input: a source or boundary function returning NaN or infinity", "[bad_input][assembly]")
{
    const auto p = test_support::particles(8, 0.0);
    const auto zero = [](double, double) { return 0.0; };
    for (const double bad : {nan_value, inf_value, -inf_value}) {
        INFO("value " << bad);
        const auto text = to_text(bad);
        // Particle 40 is the centre (0.5, 0.5) of the 9x9 lattice, a free particle.
        const scene::function_scene<double> source(
            "bad source", [bad](double x, double y) { return x == 0.5 && y == 0.5 ? bad : 1.0; }, zero);
        REQUIRE_THROWS_MATCHES(sph::assemble_poisson(p, source, sph::brookshaw_laplacian<>{}), invalid_particles,
                               says({"source at particle 40 (0.5, 0.5) is " + text, "expected a finite value"}));
        // Particle 8 is the corner (1, 0), a boundary particle.
        const scene::function_scene<double> boundary(
            "bad boundary", zero, [bad](double x, double y) { return x == 1.0 && y == 0.0 ? bad : 0.0; });
        REQUIRE_THROWS_MATCHES(sph::assemble_poisson(p, boundary, sph::brookshaw_laplacian<>{}), invalid_particles,
                               says({"boundary value at particle 8 (1, 0) is " + text, "expected a finite value"}));
    }
    REQUIRE_THROWS_MATCHES(sph::particle_set<double>({0.0, nan_value}, {0.0, 0.0}, {true, false}, 0.1),
                           invalid_particles, says({"particle 1 has coordinates (nan, 0)", "expected finite values"}));
    REQUIRE_THROWS_MATCHES(sph::particle_set<double>({0.0}, {0.0}, {true}, 0.0), invalid_parameter,
                           says({"spacing = 0", "expected a positive finite mean spacing"}));
}

TEST_CASE("bad input: CSR with unsorted or duplicate columns", "[bad_input][csr]")
{
    REQUIRE_THROWS_MATCHES(csr(2, 2, {0, 2, 3}, {1, 0, 1}, {1.0, 1.0, 1.0}), invalid_matrix,
                           says({"row 0 has column 0 after column 1 (unsorted)", "expected strictly increasing"}));
    REQUIRE_THROWS_MATCHES(csr(2, 2, {0, 2, 4}, {0, 1, 1, 1}, {1.0, 1.0, 1.0, 1.0}), invalid_matrix,
                           says({"row 1 has column 1 after column 1 (duplicate)", "expected strictly increasing"}));
}

TEST_CASE("bad input: CSR with a missing or zero diagonal", "[bad_input][csr]")
{
    REQUIRE_THROWS_MATCHES(csr(3, 3, {0, 1, 2, 3}, {0, 1, 1}, {1.0, 1.0, 1.0}), invalid_matrix,
                           says({"row 2 has no diagonal entry", "expected a stored a_ii"}));
    REQUIRE_THROWS_MATCHES(csr(2, 2, {0, 1, 2}, {0, 1}, {1.0, 0.0}), invalid_matrix,
                           says({"diagonal a_ii of row 1 is zero", "expected a non-zero diagonal"}));
    // The hierarchy re-checks a matrix whose values were edited after validation.
    auto a = small_system().matrix;
    a.values()[static_cast<std::size_t>(a.diagonal()[4])] = 0.0;
    REQUIRE_THROWS_MATCHES(aml::hierarchy<double>(a), invalid_matrix,
                           says({"diagonal a_ii of row 4 is zero", "expected non-zero"}));
}

TEST_CASE("bad input: CSR with a non-square shape", "[bad_input][csr]")
{
    REQUIRE_THROWS_MATCHES(csr(2, 3, {0, 1, 2}, {0, 1}, {1.0, 1.0}), invalid_matrix,
                           says({"shape 2 x 3", "expected a square matrix"}));
    REQUIRE_THROWS_MATCHES(csr(-1, 2, {0}, {}, {}), invalid_matrix,
                           says({"shape -1 x 2", "expected non-negative sizes"}));
    // A rectangular matrix (allowed without the diagonal requirement) is refused by the solvers.
    const csr rect(2, 3, {0, 1, 2}, {0, 1}, {1.0, 1.0}, false);
    std::vector<double> b(2, 1.0), x;
    REQUIRE_THROWS_MATCHES(solver::single_level_solve<smoother::gauss_seidel>(rect, b, x), invalid_matrix,
                           says({"got 2 x 3", "expected a square matrix"}));
    REQUIRE_THROWS_MATCHES(aml::hierarchy<double>(rect), invalid_matrix, says({"got 2 x 3", "expected a square"}));
    REQUIRE_THROWS_MATCHES(solver::gmres(rect, b, x, solver::identity_preconditioner{}), invalid_matrix,
                           says({"matrix 2 x 3"}));
    REQUIRE_THROWS_MATCHES(solver::bicgstab(rect, b, x, solver::identity_preconditioner{}), invalid_matrix,
                           says({"matrix 2 x 3"}));
    REQUIRE_THROWS_MATCHES(solver::conjugate_gradient(rect, b, x, solver::identity_preconditioner{}), invalid_matrix,
                           says({"matrix 2 x 3"}));
}

TEST_CASE("bad input: CSR with inconsistent row pointers", "[bad_input][csr]")
{
    REQUIRE_THROWS_MATCHES(csr(2, 2, {0, 1}, {0}, {1.0}), invalid_matrix,
                           says({"row_ptr has 2 entries", "expected rows + 1 = 3"}));
    REQUIRE_THROWS_MATCHES(csr(2, 2, {1, 1, 2}, {0, 1}, {1.0, 1.0}), invalid_matrix,
                           says({"row_ptr[0] = 1", "expected 0"}));
    REQUIRE_THROWS_MATCHES(csr(2, 2, {0, 1, 3}, {0, 1}, {1.0, 1.0}), invalid_matrix,
                           says({"row_ptr[rows] = 3 but 2 column indices and 2 values", "expected all equal"}));
    REQUIRE_THROWS_MATCHES(csr(3, 3, {0, 2, 1, 3}, {0, 1, 2}, {1.0, 1.0, 1.0}), invalid_matrix,
                           says({"row_ptr decreases at row 1 (2 > 1)", "expected non-decreasing"}));
    REQUIRE_THROWS_MATCHES(csr(2, 2, {0, 1, 2}, {0, 1}, {1.0}), invalid_matrix,
                           says({"2 column indices and 1 values", "expected all equal"}));
    REQUIRE_THROWS_MATCHES(csr(2, 2, {0, 1, 2}, {0, 5}, {1.0, 1.0}), invalid_matrix,
                           says({"row 1 has column 5", "expected 0 <= column < 2"}));
    REQUIRE_THROWS_MATCHES(csr(2, 2, {0, 1, 2}, {0, 1}, {1.0, inf_value}), invalid_matrix,
                           says({"entry (1, 1) = inf", "expected a finite value"}));
    REQUIRE_THROWS_MATCHES(csr::from_trusted(2, 2, {0, 1, 5}, {0, 1}, {1.0, 1.0}), invalid_matrix,
                           says({"from_trusted: inconsistent array sizes"}));
}

TEST_CASE("bad input: theta, epsilon, nu, max-levels and the other AML parameters out of range", "[bad_input][aml]")
{
    const auto& sys = small_system();
    auto with = [&](auto edit) {
        aml::hierarchy<double>::params p;
        edit(p);
        return aml::hierarchy<double>(sys.matrix, p);
    };
    for (const double theta : {0.0, 1.0, -0.25, 1.5, nan_value}) {
        INFO("theta = " << theta);
        REQUIRE_THROWS_MATCHES(with([&](auto& p) { p.strength.theta = theta; }), invalid_parameter,
                               says({"theta = " + to_text(theta), "expected 0 < theta < 1"}));
    }
    for (const double eps : {-0.1, nan_value, inf_value}) {
        INFO("epsilon = " << eps);
        REQUIRE_THROWS_MATCHES(with([&](auto& p) { p.interpolation.epsilon = eps; }), invalid_parameter,
                               says({"epsilon = " + to_text(eps), "expected a finite value >= 0"}));
    }
    REQUIRE_THROWS_MATCHES(with([](auto& p) { p.interpolation.truncation = 1.0; }), invalid_parameter,
                           says({"truncation = 1", "expected 0 <= truncation < 1"}));
    for (const int levels : {0, -3}) {
        REQUIRE_THROWS_MATCHES(with([&](auto& p) { p.max_levels = levels; }), invalid_parameter,
                               says({"max_levels = " + std::to_string(levels), "expected >= 1"}));
    }
    REQUIRE_THROWS_MATCHES(with([](auto& p) { p.coarse_size = 0; }), invalid_parameter,
                           says({"coarse_size = 0", "expected >= 1"}));
    REQUIRE_THROWS_MATCHES(with([](auto& p) { p.dense_limit = 0; }), invalid_parameter,
                           says({"dense_limit = 0", "expected >= 1"}));
    REQUIRE_THROWS_MATCHES(with([](auto& p) { p.coarse_tolerance = 1.0; }), invalid_parameter,
                           says({"coarse_tolerance = 1", "expected 0 < coarse_tolerance < 1"}));
    REQUIRE_THROWS_MATCHES(with([](auto& p) { p.coarse_max_sweeps = 0; }), invalid_parameter,
                           says({"coarse_max_sweeps = 0", "expected >= 1"}));

    const aml::hierarchy<double> h(sys.matrix);
    std::vector<double> x(sys.rhs.size(), 0.0);
    for (const auto& [nu1, nu2] : std::vector<std::pair<int, int>>{{0, 0}, {-1, 2}, {2, -1}}) {
        solver::aml_solve_params sp;
        sp.cycle.nu1 = nu1;
        sp.cycle.nu2 = nu2;
        REQUIRE_THROWS_MATCHES((void)solver::aml_solve(h, sys.rhs, x, sp), invalid_parameter,
                               says({"nu1 = " + std::to_string(nu1) + ", nu2 = " + std::to_string(nu2),
                                     "expected nu1, nu2 >= 0 and nu1 + nu2 >= 1"}));
    }
    using jacobi = aml::with_smoother<smoother::damped_jacobi>;
    for (const double omega : {0.0, 2.5, nan_value}) {
        aml::hierarchy<double, std::int32_t, jacobi>::params jp;
        jp.smoother.omega = omega;
        REQUIRE_THROWS_MATCHES((aml::hierarchy<double, std::int32_t, jacobi>(sys.matrix, jp)), invalid_parameter,
                               says({"omega = " + to_text(omega), "expected 0 < omega <= 2"}));
    }
}

TEST_CASE("bad input: stopping and solver parameters out of range", "[bad_input][solver]")
{
    const auto& sys = small_system();
    std::vector<double> x;
    auto sl = [&](auto edit) {
        solver::single_level_params p;
        edit(p);
        return solver::single_level_solve<smoother::gauss_seidel>(sys.matrix, sys.rhs, x, p);
    };
    for (const double tol : {0.0, -1e-8, nan_value, inf_value})
        REQUIRE_THROWS_MATCHES(sl([&](auto& p) { p.stopping.tolerance = tol; }), invalid_parameter,
                               says({"tolerance = " + to_text(tol), "expected a positive finite value"}));
    REQUIRE_THROWS_MATCHES(sl([](auto& p) { p.stopping.max_iterations = 0; }), invalid_parameter,
                           says({"max_iterations = 0", "expected >= 1"}));
    REQUIRE_THROWS_MATCHES(sl([](auto& p) { p.stopping.divergence_factor = 1.0; }), invalid_parameter,
                           says({"divergence_factor = 1", "expected > 1"}));
    REQUIRE_THROWS_MATCHES(sl([](auto& p) { p.stopping.stagnation_window = -1; }), invalid_parameter,
                           says({"stagnation_window = -1", "expected >= 0"}));
    REQUIRE_THROWS_MATCHES(sl([](auto& p) { p.snapshot_interval = 0; }), invalid_parameter,
                           says({"snapshot_interval = 0", "expected >= 1"}));
    solver::gmres_params gp;
    gp.restart = 0;
    REQUIRE_THROWS_MATCHES(solver::gmres(sys.matrix, sys.rhs, x, solver::identity_preconditioner{}, gp),
                           invalid_parameter, says({"restart = 0", "expected >= 1"}));
    solver::cg_params cp;
    cp.stopping.tolerance = -1.0;
    REQUIRE_THROWS_MATCHES(solver::conjugate_gradient(sys.matrix, sys.rhs, x, solver::identity_preconditioner{}, cp),
                           invalid_parameter, says({"tolerance = -1"}));
    // Sizes that do not match the matrix.
    std::vector<double> short_b(3, 1.0);
    REQUIRE_THROWS_MATCHES(solver::single_level_solve<smoother::gauss_seidel>(sys.matrix, short_b, x), invalid_matrix,
                           says({"b has 3 entries, expected 49"}));
    const aml::hierarchy<double> h(sys.matrix);
    REQUIRE_THROWS_MATCHES((void)solver::aml_solve(h, short_b, x), invalid_parameter,
                           says({"b has 3 entries, expected 49"}));
    std::vector<double> z;
    REQUIRE_THROWS_MATCHES(h.precondition(aml::cycle_params{}, short_b, z), invalid_parameter,
                           says({"r has 3 entries, expected 49"}));
    std::vector<double> short_x(3, 0.0);
    REQUIRE_THROWS_MATCHES(h.cycle(aml::cycle_params{}, sys.rhs, short_x), invalid_parameter,
                           says({"b has 49 and x 3 entries, expected 49"}));
}

TEST_CASE("bad input: a layout without Dirichlet particles is refused by the assembly, naming the component",
          "[bad_input][assembly]")
{
    // Reported: Brookshaw at Np 128 with no wall particle came back `converged` with psi ~ 1e12;
    // the least-squares operator was refused for a negative diagonal, not for the missing walls.
    const auto lattice = sph::make_uniform_lattice<double>(16);
    std::vector<bool> boundary(lattice.size(), false);
    const sph::particle_set<double> no_dirichlet(lattice.x(), lattice.y(), boundary, lattice.spacing());
    const scene::c1_polynomial<double> c1;
    const auto message = says({"289 of the 289 unknowns (1 component in all) form a component that reaches no "
                               "Dirichlet particle, particle 0 at (0, 0)",
                               "psi + c solves it for every c"});
    REQUIRE_THROWS_MATCHES(sph::assemble_poisson(no_dirichlet, c1, sph::brookshaw_laplacian<>{}), invalid_particles,
                           message);
    REQUIRE_THROWS_MATCHES(sph::assemble_poisson(no_dirichlet, c1, sph::least_squares_laplacian<>{}),
                           invalid_particles, message);
    // 3D, both operators
    const auto cube = sph::make_uniform_lattice<double, 3>(6);
    const sph::particle_set<double, 3> free_cube(cube.x(), cube.y(), cube.z(), std::vector<bool>(cube.size(), false),
                                                 cube.spacing());
    const scene::c1_polynomial<double, 3> c1_3d;
    REQUIRE_THROWS_MATCHES(sph::assemble_poisson(free_cube, c1_3d, sph::brookshaw_laplacian<sph::quintic_spline<double, 3>>{}),
                           invalid_particles, says({"343 of the 343 unknowns", "reaches no Dirichlet particle"}));
    REQUIRE_THROWS_MATCHES(
        sph::assemble_poisson(free_cube, c1_3d, sph::least_squares_laplacian<sph::quintic_spline<double, 3>>{}),
        invalid_particles, says({"343 of the 343 unknowns", "reaches no Dirichlet particle"}));
}

TEST_CASE("bad input: one of two separate parts of a layout has no Dirichlet particle", "[bad_input][assembly]")
{
    // Two 9 x 9 blocks of spacing 0.1, 3 apart: the left one walled, the right one free.
    std::vector<double> x, y;
    std::vector<bool> wall;
    for (int block = 0; block < 2; ++block)
        for (int i = 0; i <= 8; ++i)
            for (int j = 0; j <= 8; ++j) {
                x.push_back(block * 3.0 + 0.1 * i);
                y.push_back(0.1 * j);
                wall.push_back(block == 0 && (i == 0 || j == 0 || i == 8 || j == 8));
            }
    const sph::particle_set<double> p(x, y, wall, 0.1);
    REQUIRE_THROWS_MATCHES(sph::assemble_poisson(p, scene::c1_polynomial<double>{}, sph::least_squares_laplacian<>{}),
                           invalid_particles,
                           says({"81 of the 130 unknowns (2 components in all)", "particle 81 at (3, 0)"}));
    // walls on both: assembled
    for (std::size_t i = 81; i < wall.size(); ++i) wall[i] = wall[i - 81];
    CHECK_NOTHROW(sph::assemble_poisson(sph::particle_set<double>(x, y, wall, 0.1), scene::c1_polynomial<double>{},
                                        sph::least_squares_laplacian<>{}));
}

TEST_CASE("bad input: a singular matrix is caught at the coarsest level", "[bad_input][aml]")
{
    // A = the 17 x 17 lattice's Brookshaw rows with their Dirichlet couplings dropped: every row
    // sums to zero, the constants span the null space, and every Galerkin level inherits it.
    const auto sys = test_support::brookshaw_system(16, 0.0, scene::c1_polynomial<double>{});
    const auto singular = test_support::without_dirichlet_couplings(sys.matrix);
    REQUIRE_THROWS_MATCHES(aml::hierarchy<double>(singular), invalid_matrix,
                           says({"coarsest level", "is singular: reciprocal condition",
                                 "a scene without Dirichlet boundary particles has no unique solution"}));
    // Also when the "coarsest level" is the whole matrix.
    aml::hierarchy<double>::params one;
    one.max_levels = 1;
    REQUIRE_THROWS_MATCHES(aml::hierarchy<double>(singular, one), invalid_matrix,
                           says({"coarsest level (225 x 225) is singular"}));
    // With the couplings kept, a regular hierarchy.
    CHECK_NOTHROW(aml::hierarchy<double>(sys.matrix));
}


TEST_CASE("bad input: a material interface with no particle on one side", "[bad_input][assembly][conductivity]")
{
    // An inclusion of radius 0.01 between the particles of a 17 x 17 lattice: no particle inside.
    auto psi = [](const auto& x) { return x[0] + x[1]; };
    auto k = [](const auto& x) {
        using T = std::decay_t<decltype(x[0] * 1.0)>;
        return (x[0] - 0.53) * (x[0] - 0.53) + (x[1] - 0.53) * (x[1] - 0.53) < 1e-4 ? T(10.0) : T(1.0);
    };
    scene::manufactured_solution<double, 2, decltype(psi), decltype(k)> s("speck", psi, k);
    s.set_interface([](const std::array<double, 2>& x) { return std::hypot(x[0] - 0.53, x[1] - 0.53) - 0.01; });
    sph::least_squares_laplacian<>::params prm;
    prm.conductivity = sph::conductivity_treatment::interface_fit;
    REQUIRE_THROWS_MATCHES(sph::assemble_poisson(sph::make_uniform_lattice<double>(16), s, sph::least_squares_laplacian<>(prm)),
                           invalid_particles,
                           says({"gives a material interface (material_level_set) with no particle on one side",
                                 "0 particles where phi < 0, 289 where phi > 0"}));
    // a level set that is not finite
    s.set_interface([](const std::array<double, 2>& x) { return x[0] > 0.5 ? nan_value : -1.0; });
    REQUIRE_THROWS_MATCHES(sph::assemble_poisson(sph::make_uniform_lattice<double>(16), s, sph::least_squares_laplacian<>(prm)),
                           invalid_particles, says({"material_level_set at particle", "is nan, expected a finite value"}));
}
