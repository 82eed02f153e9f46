// sphaml-verify: the verification matrix. Every combination of dimension (2, 3), operator
// (Brookshaw, least squares), disorder (η = 0, 0.3, 0.499999), domain (the unit box's lattice;
// a disk or ball and an L-shaped domain of user particles), walls (all Dirichlet; Neumann on a
// random subset of faces; a curved Neumann wall), conductivity (none; a constant 5; a smooth
// k; two materials across a plane at a random angle; a circular or spherical inclusion) and
// solver configuration (the one-call solver, the paper's AML) is solved at three resolutions
// on a manufactured solution (scene::manufactured_solution: f, g and g_N from Ψ and k by
// automatic differentiation). Each solve is checked for a false `converged` (the recomputed
// residual against the rule the solver states, and at the coarsest resolution a direct sparse
// LU solve), and each combination's observed L∞ order against the order expected of it (the
// table in expected()). Writes the grouped table, the known limits and the worst cases as
// Markdown (--md FILE: docs/verification.md) and every combination as CSV (--csv FILE).
// Exit 0 when nothing is false and every order meets its expectation, 1 otherwise.

#include <omp.h>

#include <Eigen/Sparse>
#include <Eigen/SparseLU>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <ctime>
#include <functional>
#include <initializer_list>
#include <iostream>
#include <map>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "cli_common.hpp"

#include "sphaml_git_revision.h" // SPHAML_GIT_REVISION, written at every build

namespace {

using namespace sphaml;
using namespace sphaml_tools;

enum class operator_kind { brookshaw, lsq2 };
enum class domain_kind { box, ball, l_shape, refined, refined4 };
/// The box with a region at half (refined) or a quarter (refined4) of the spacing.
bool is_refined(domain_kind d) { return d == domain_kind::refined || d == domain_kind::refined4; }
enum class wall_kind { dirichlet, faces, curved };
enum class medium { none, constant, smooth, plane, inclusion };
enum class config_kind { automatic, paper };

const char* name(operator_kind o) { return o == operator_kind::brookshaw ? "brookshaw" : "lsq2"; }
const char* name(domain_kind d)
{
    switch (d) {
    case domain_kind::box: return "box";
    case domain_kind::ball: return "ball";
    case domain_kind::l_shape: return "L-shape";
    case domain_kind::refined: return "refined-2:1";
    case domain_kind::refined4: return "refined-4:1";
    }
    return "?";
}
const char* name(wall_kind w) { return w == wall_kind::dirichlet ? "dirichlet" : w == wall_kind::faces ? "neumann-faces" : "curved-neumann"; }
const char* name(medium k)
{
    switch (k) {
    case medium::none: return "k=1";
    case medium::constant: return "k=5";
    case medium::smooth: return "smooth-k";
    case medium::plane: return "materials-plane";
    case medium::inclusion: return "inclusion";
    }
    return "?";
}
const char* name(config_kind c) { return c == config_kind::automatic ? "auto" : "paper"; }

/// One combination of the matrix.
struct combination {
    int dim = 2;
    operator_kind op = operator_kind::lsq2;
    double eta = 0.0;
    domain_kind domain = domain_kind::box;
    wall_kind walls = wall_kind::dirichlet;
    medium k = medium::none;
    config_kind config = config_kind::automatic;
    /// least squares across materials: interface_fit, or interface_series (a known limit)
    bool series = false;
    std::uint64_t seed = 1; // the random faces, the plane's angle, the user layouts' disorder
};

/// What a combination is expected to reach, and why.
struct expectation {
    double order;       // observed L∞ order at least this − 0.2 (0: no order promised)
    std::string reason; // why, for the table
    bool known_limit;   // a least-squares combination below second order, with its run-time warning
};

/// The expected orders: the least-squares operator is second order on any layout, for a smooth
/// k and, with the interface_fit treatment, across a material interface (a plane at a random
/// angle, a circle or sphere) for fields that vary along it. Brookshaw converges only on the
/// uniform lattice aligned with the walls (the box and the L-shape at η = 0), and there at first
/// order: within the kernel's support of a wall its sum misses the neighbours beyond the wall,
/// an O(|∇Ψ·n| / Δx) error in a band O(Δx) wide (the paper's C1 and C2 have ∂Ψ/∂n = 0 or
/// Ψ'' = 0 there, which hides it). On disordered particles or near a curved wall its
/// consistency error does not vanish, and across a jump its node means promise no order.
expectation expected(const combination& c)
{
    const bool materials = c.k == medium::plane || c.k == medium::inclusion;
    if (c.op == operator_kind::lsq2) {
        if (materials && c.series)
            return {0.0, "interface_series: first order or worse for a field varying along the interface", true};
        if (materials)
            return {2.0, "interface_fit: exact for piecewise quadratics across a plane, second order across curves",
                    false};
        return {2.0, "second order: exact for quadratics on any layout", false};
    }
    if (is_refined(c.domain))
        return {0.0, "Brookshaw across a change of resolution (V_j, h_ij = (h_i + h_j)/2): no order is promised", false};
    const bool lattice = c.eta == 0.0 && c.domain != domain_kind::ball;
    if (!lattice) return {0.0, "Brookshaw is inconsistent on disordered particles and near curved walls", false};
    if (materials) return {0.0, "node means of k across a jump: no order is promised", false};
    if (c.walls == wall_kind::faces && c.k == medium::smooth)
        return {0.0, "a mirror takes its real particle's k, not k at its own place: no order is promised", false};
    return {1.0, "Brookshaw on the uniform lattice: first order, the kernel cut by the walls", false};
}

template <int D>
using point = std::array<double, static_cast<std::size_t>(D)>;
template <int D>
using dual = math::second_order_dual<double, D>;

/// A field written once as a generic lambda, held for both argument types.
template <int D>
struct field {
    std::function<double(const point<D>&)> plain;
    std::function<dual<D>(const std::array<dual<D>, static_cast<std::size_t>(D)>&)> differentiated;
    double operator()(const point<D>& x) const { return plain(x); }
    dual<D> operator()(const std::array<dual<D>, static_cast<std::size_t>(D)>& x) const { return differentiated(x); }
};
template <int D, class F>
field<D> make_field(F f)
{
    return {f, f};
}

template <int D>
using scene_t = scene::manufactured_solution<double, D, field<D>, field<D>>;

/// A unit vector at a random angle, and (in 2D) its perpendicular / (in 3D) two tangents.
/// A point uniform in the unit ball, and its squared length.
template <int D>
std::pair<point<D>, double> in_unit_ball(std::mt19937_64& gen)
{
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    point<D> d{};
    double len2 = 0.0;
    do {
        len2 = 0.0;
        for (auto& v : d) {
            v = u(gen);
            len2 += v * v;
        }
    } while (len2 > 1.0);
    return {d, len2};
}

template <int D>
std::array<point<D>, D> random_frame(std::uint64_t seed)
{
    std::mt19937_64 gen(seed * 7919 + 13);
    auto [m, len] = in_unit_ball<D>(gen);
    while (len < 0.1) std::tie(m, len) = in_unit_ball<D>(gen);
    for (auto& v : m) v /= std::sqrt(len);
    std::array<point<D>, D> frame{};
    frame[0] = m;
    if constexpr (D == 2) {
        frame[1] = {-m[1], m[0]};
    } else {
        point<D> a = std::abs(m[0]) < 0.9 ? point<D>{1, 0, 0} : point<D>{0, 1, 0};
        // t1 = a − (a·m) m, normalised; t2 = m × t1
        double am = a[0] * m[0] + a[1] * m[1] + a[2] * m[2];
        point<D> t1{a[0] - am * m[0], a[1] - am * m[1], a[2] - am * m[2]};
        const double l1 = std::sqrt(t1[0] * t1[0] + t1[1] * t1[1] + t1[2] * t1[2]);
        for (auto& v : t1) v /= l1;
        frame[1] = t1;
        frame[2] = {m[1] * t1[2] - m[2] * t1[1], m[2] * t1[0] - m[0] * t1[2], m[0] * t1[1] - m[1] * t1[0]};
    }
    return frame;
}

/// The manufactured scene of a combination: Ψ and k, and the Neumann walls.
template <int D>
scene_t<D> make_scene(const combination& c)
{
    field<D> psi, k;
    std::function<double(const point<D>&)> level_set;
    bool uses_k = c.k != medium::none;
    const double k_in = 10.0, k_out = 1.0; // inclusion; the plane: 1 on its negative side, 10 beyond
    switch (c.k) {
    case medium::none:
    case medium::constant:
    case medium::smooth: {
        psi = make_field<D>([](const auto& x) {
            using std::sin, std::cos, std::exp;
            auto v = sin(2.0 * x[0] + 0.5) * cos(1.5 * x[1]) + 0.3 * x[0] * x[1];
            if constexpr (D == 3) v = v * exp(0.5 * x[2]) + x[2] * x[2] * x[0];
            return v;
        });
        if (c.k == medium::smooth)
            k = make_field<D>([](const auto& x) {
                using std::sin;
                auto s = 2.0 * x[0] + x[1];
                if constexpr (D == 3) s = s - x[2];
                return 1.0 + 0.5 * sin(s);
            });
        else {
            const double value = c.k == medium::constant ? 5.0 : 1.0;
            k = make_field<D>([value](const auto& x) { return decltype(x[0] * 1.0)(value); });
        }
        break;
    }
    case medium::plane: {
        // Ψ = U(t) + s V(t) / k_side + s²/2 with s the signed distance to the plane through the
        // centre and t its tangential coordinates: Ψ and k ∂Ψ/∂s = V(t) are continuous, and
        // both vary along the interface.
        const auto frame = random_frame<D>(c.seed);
        auto coords = [frame](const auto& x) {
            using T = std::decay_t<decltype(x[0] * 1.0)>;
            std::array<T, D> st{};
            for (int r = 0; r < D; ++r) {
                T v(0.0);
                for (int a = 0; a < D; ++a) v = v + (x[static_cast<std::size_t>(a)] - 0.5) * frame[static_cast<std::size_t>(r)][static_cast<std::size_t>(a)];
                st[static_cast<std::size_t>(r)] = v;
            }
            return st;
        };
        psi = make_field<D>([coords](const auto& x) {
            using std::sin, std::cos;
            const auto st = coords(x);
            auto u = sin(3.0 * st[1] + 0.3);
            auto v = 1.0 + 0.5 * cos(2.0 * st[1]);
            if constexpr (D == 3) {
                u = u * cos(st[2]);
                v = v + 0.25 * sin(st[2]);
            }
            const double k_side = st[0] < 0.0 ? 1.0 : 10.0;
            return u + st[0] * v / k_side + 0.5 * st[0] * st[0];
        });
        k = make_field<D>([coords](const auto& x) {
            using T = std::decay_t<decltype(x[0] * 1.0)>;
            return coords(x)[0] < 0.0 ? T(1.0) : T(10.0);
        });
        level_set = [coords](const point<D>& x) { return coords(x)[0]; };
        break;
    }
    case medium::inclusion: {
        // k = 10 inside r0 = 1/4 around the centre, 1 outside. Ψ = a dipole that solves the
        // transmission problem (α x inside; x (1 + B/r^d) outside, continuous with a continuous
        // flux) plus a radial part r² inside, b (r² − r0²) + r0² outside with k_in = k_out b.
        const double r0 = 0.25;
        const double alpha = D == 2 ? 2.0 * k_out / (k_in + k_out) : 3.0 * k_out / (k_in + 2.0 * k_out);
        const double big_b = (alpha - 1.0) * std::pow(r0, D);
        const double b = k_in / k_out;
        psi = make_field<D>([=](const auto& x) {
            using std::sqrt, std::pow;
            using T = std::decay_t<decltype(x[0] * 1.0)>;
            T r2(0.0);
            for (int a = 0; a < D; ++a) r2 = r2 + (x[static_cast<std::size_t>(a)] - 0.5) * (x[static_cast<std::size_t>(a)] - 0.5);
            const T lead = x[0] - 0.5;
            if (r2 < r0 * r0) return alpha * lead + r2;
            const T r = sqrt(r2);
            T rd = r2;
            if constexpr (D == 3) rd = rd * r;
            return lead * (1.0 + big_b / rd) + b * (r2 - r0 * r0) + r0 * r0;
        });
        k = make_field<D>([=](const auto& x) {
            using T = std::decay_t<decltype(x[0] * 1.0)>;
            T r2(0.0);
            for (int a = 0; a < D; ++a) r2 = r2 + (x[static_cast<std::size_t>(a)] - 0.5) * (x[static_cast<std::size_t>(a)] - 0.5);
            return r2 < r0 * r0 ? T(k_in) : T(k_out);
        });
        level_set = [r0](const point<D>& x) {
            double r2 = 0.0;
            for (int a = 0; a < D; ++a) r2 += (x[static_cast<std::size_t>(a)] - 0.5) * (x[static_cast<std::size_t>(a)] - 0.5);
            return std::sqrt(r2) - r0;
        };
        break;
    }
    }
    std::ostringstream label;
    label << D << "D " << name(c.k);
    scene_t<D> s(label.str(), psi, k, uses_k);
    if (level_set) s.set_interface(level_set);
    // Every other combination with a conductivity states its Neumann data as heat fluxes
    // q = −k ∂Ψ/∂n (scene::flux_datum), the assembly converting them back.
    const auto datum = uses_k && c.seed % 2 == 0 ? scene::flux_datum::heat_flux : scene::flux_datum::normal_derivative;
    if (c.walls == wall_kind::faces) {
        // Each face Neumann with probability 1/2 (face 2a: x_a = 0, 2a + 1: x_a = 1), at least one
        // Dirichlet; a particle on a Dirichlet face stays Dirichlet. The L-shape takes its outer
        // faces x = 0 and y = 0 only.
        std::array<bool, 2 * D> neumann{};
        if (c.domain == domain_kind::l_shape) {
            neumann[0] = neumann[2] = true;
        } else {
            std::mt19937_64 gen(c.seed * 104729 + 7);
            for (auto& f : neumann) f = (gen() & 1u) != 0;
            bool any_dirichlet = false;
            for (bool f : neumann) any_dirichlet = any_dirichlet || !f;
            if (!any_dirichlet) neumann[gen() % (2 * D)] = false;
        }
        s.set_neumann([neumann](const point<D>& x) {
            bool on_neumann = false, on_dirichlet = false;
            for (int a = 0; a < D; ++a)
                for (int side = 0; side < 2; ++side)
                    if (x[static_cast<std::size_t>(a)] == static_cast<double>(side))
                        (neumann[static_cast<std::size_t>(2 * a + side)] ? on_neumann : on_dirichlet) = true;
            return on_neumann && !on_dirichlet;
        }, false, datum);
    } else if (c.walls == wall_kind::curved) {
        // the half of the circle or sphere facing +y (2D) or +z (3D)
        s.set_neumann([](const point<D>& x) { return x[static_cast<std::size_t>(D - 1)] > 0.5; }, false, datum);
    }
    return s;
}

/// A displacement uniform in the ball of radius ρ.
template <int D>
point<D> jitter(std::mt19937_64& gen, double rho)
{
    auto d = in_unit_ball<D>(gen).first;
    for (auto& v : d) v *= rho;
    return d;
}

/// The particles of a combination at Np spacings per unit length.
template <int D>
sph::particle_set<double, D> make_particles(const combination& c, std::int64_t np)
{
    const double dx = 1.0 / static_cast<double>(np);
    if (c.domain == domain_kind::box) {
        auto p = sph::make_uniform_lattice<double, D>(np);
        sph::apply_canonical_disorder(p, {c.eta, c.seed});
        return p;
    }
    if (is_refined(c.domain)) { // [1/4, 3/4]^D at 1/2 (1/4) of the spacing, each particle its V and h
        sph::refined_lattice_params prm;
        prm.ratio = c.domain == domain_kind::refined4 ? 4 : 2;
        prm.eta = c.eta;
        prm.seed = c.seed;
        return sph::make_refined_lattice<double, D>(np, prm);
    }
    std::mt19937_64 gen(c.seed * 15485863 + static_cast<std::uint64_t>(np));
    std::array<std::vector<double>, D> xs, ns;
    std::vector<bool> wall;
    auto add = [&](const point<D>& x, bool is_wall, const point<D>& n) {
        for (int a = 0; a < D; ++a) {
            xs[static_cast<std::size_t>(a)].push_back(x[static_cast<std::size_t>(a)]);
            ns[static_cast<std::size_t>(a)].push_back(n[static_cast<std::size_t>(a)]);
        }
        wall.push_back(is_wall);
    };
    const std::int64_t per_axis = np + 1;
    std::int64_t count = 1;
    for (int a = 0; a < D; ++a) count *= per_axis;
    if (c.domain == domain_kind::ball) {
        // lattice points at least 3/4 dx inside the sphere of radius 1/2, moved up to η dx;
        // wall particles about dx apart on the sphere (a Fibonacci lattice in 3D)
        const double radius = 0.5;
        for (std::int64_t q = 0; q < count; ++q) {
            point<D> x{};
            std::int64_t r = q;
            double d2 = 0.0;
            for (int a = 0; a < D; ++a) {
                x[static_cast<std::size_t>(a)] = static_cast<double>(r % per_axis) * dx;
                r /= per_axis;
                d2 += (x[static_cast<std::size_t>(a)] - 0.5) * (x[static_cast<std::size_t>(a)] - 0.5);
            }
            if (std::sqrt(d2) > radius - 0.75 * dx) continue;
            const auto d = jitter<D>(gen, c.eta * dx);
            for (int a = 0; a < D; ++a) x[static_cast<std::size_t>(a)] += d[static_cast<std::size_t>(a)];
            add(x, false, point<D>{});
        }
        if constexpr (D == 2) {
            const auto m = static_cast<int>(std::lround(2.0 * M_PI * radius / dx));
            for (int t = 0; t < m; ++t) {
                const double th = 2.0 * M_PI * (t + 0.5) / m;
                const point<D> n{std::cos(th), std::sin(th)};
                add({0.5 + radius * n[0], 0.5 + radius * n[1]}, true, n);
            }
        } else {
            const auto m = static_cast<int>(std::lround(4.0 * M_PI * radius * radius / (dx * dx)));
            const double golden = M_PI * (3.0 - std::sqrt(5.0));
            for (int t = 0; t < m; ++t) {
                const double z = 1.0 - 2.0 * (t + 0.5) / m, rr = std::sqrt(1.0 - z * z), th = golden * t;
                const point<D> n{rr * std::cos(th), rr * std::sin(th), z};
                add({0.5 + radius * n[0], 0.5 + radius * n[1], 0.5 + radius * n[2]}, true, n);
            }
        }
    } else {
        // the unit box less the quadrant x > 1/2, y > 1/2 (a prism in 3D): lattice points, walls
        // on its faces, interior points moved up to η dx
        for (std::int64_t q = 0; q < count; ++q) {
            point<D> x{};
            std::int64_t r = q;
            for (int a = 0; a < D; ++a) {
                x[static_cast<std::size_t>(a)] = static_cast<double>(r % per_axis) * dx;
                r /= per_axis;
            }
            if (x[0] > 0.5 && x[1] > 0.5) continue;
            point<D> n{};
            bool on_wall = false;
            for (int a = 0; a < D; ++a) {
                if (x[static_cast<std::size_t>(a)] == 0.0) n[static_cast<std::size_t>(a)] -= 1.0;
                if (x[static_cast<std::size_t>(a)] == 1.0) n[static_cast<std::size_t>(a)] += 1.0;
            }
            if (x[0] == 0.5 && x[1] >= 0.5) n[0] += 1.0; // the re-entrant faces
            if (x[1] == 0.5 && x[0] >= 0.5) n[1] += 1.0;
            for (double v : n) on_wall = on_wall || v != 0.0;
            if (!on_wall) {
                const auto d = jitter<D>(gen, c.eta * dx);
                for (int a = 0; a < D; ++a) x[static_cast<std::size_t>(a)] += d[static_cast<std::size_t>(a)];
            }
            add(x, on_wall, on_wall ? n : point<D>{});
        }
    }
    sph::particle_set<double, D> p(xs, wall, dx);
    for (std::size_t i = 0; i < wall.size(); ++i)
        if (!wall[i]) ns[0][i] = 1.0; // interior normals are not read; keep them finite
    p.set_normals(ns);
    return p;
}

/// One solve of a combination.
struct solve_row {
    std::int64_t np = 0;
    std::int64_t unknowns = 0;
    std::string status;    // the solve's status, or "refused"
    std::string message;
    int iterations = 0;
    double linf = 0.0, relative_residual = 0.0, reduction = 0.0, direct_difference = -1.0;
    bool false_converged = false;
    bool warned = false;
    std::uint64_t digest = 0; // --digest: FNV-1a of the assembled system, nothing solved
};

/// FNV-1a over the bytes of a vector: the assembled system's fingerprint (--digest), so a
/// change to the assembly that must leave the matrices bit-identical can be checked.
template <class T>
void fnv1a(std::uint64_t& h, const std::vector<T>& v)
{
    const auto* bytes = reinterpret_cast<const unsigned char*>(v.data());
    for (std::size_t i = 0; i < v.size() * sizeof(T); ++i) h = (h ^ bytes[i]) * 1099511628211ull;
}

/// Assemble only: the system's digest (or "refused").
bool digest_only = false;

/// A combination's solves and verdict.
struct combination_row {
    combination c;
    expectation expect;
    std::vector<solve_row> solves;
    double order = 0.0;        // over the three resolutions
    double finest_order = 0.0; // from the two finest solves
    bool order_known = false;  // both converged
    bool meets = false;        // order ≥ expected − 0.2, every solve converged
    double seconds = 0.0;
};

/// x = A⁻¹ b by sparse LU, the independent oracle.
std::vector<double> direct_solve(const sparse::csr_matrix<double, std::int32_t>& a, const std::vector<double>& b)
{
    std::vector<Eigen::Triplet<double>> t;
    for (std::int32_t i = 0; i < a.rows(); ++i)
        for (auto k = a.row_ptr()[i]; k < a.row_ptr()[i + 1]; ++k) t.emplace_back(i, a.col_idx()[k], a.values()[k]);
    Eigen::SparseMatrix<double> m(a.rows(), a.cols());
    m.setFromTriplets(t.begin(), t.end());
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
    lu.compute(m);
    if (lu.info() != Eigen::Success) throw sphaml::error("direct solve: the LU factorisation failed");
    const Eigen::VectorXd x = lu.solve(Eigen::Map<const Eigen::VectorXd>(b.data(), static_cast<Eigen::Index>(b.size())));
    return std::vector<double>(x.data(), x.data() + x.size());
}

template <int D>
solve_row solve_one(const combination& c, std::int64_t np, bool direct)
{
    solve_row row;
    row.np = np;
    const auto particles = make_particles<D>(c, np);
    const auto s = make_scene<D>(c);
    sph::linear_system<double, std::int32_t> sys;
    // Every other refined combination assembles from neighbour lists (sphaml's search with a 10 %
    // skin, as a code's Verlet lists), so that the lists are verified with the rest.
    std::optional<sph::neighbour_lists> lists;
    if (is_refined(c.domain) && c.seed % 2 == 1) {
        const auto& h = particles.smoothing_lengths();
        lists = sph::find_neighbour_lists(
            particles, 1.1 * sph::quintic_spline<double, D>::support_radius(*std::max_element(h.begin(), h.end())));
    }
    auto assemble = [&](auto laplacian) {
        return lists ? sph::assemble_poisson(particles, s, laplacian, {}, *lists) : sph::assemble_poisson(particles, s, laplacian);
    };
    try {
        if (c.op == operator_kind::lsq2) {
            typename sph::least_squares_laplacian<sph::quintic_spline<double, D>>::params prm;
            if (c.k == medium::smooth) prm.conductivity = sph::conductivity_treatment::gradient_fit;
            if (c.k == medium::plane || c.k == medium::inclusion)
                prm.conductivity = c.series ? sph::conductivity_treatment::interface_series
                                            : sph::conductivity_treatment::interface_fit;
            sys = assemble(sph::least_squares_laplacian<sph::quintic_spline<double, D>>(prm));
        } else {
            sys = assemble(sph::brookshaw_laplacian<sph::quintic_spline<double, D>>{});
        }
    } catch (const sphaml::error& e) {
        row.status = "refused";
        row.message = e.what();
        return row;
    }
    row.unknowns = sys.unknowns();
    if (digest_only) {
        std::uint64_t h = 14695981039346656037ull;
        fnv1a(h, sys.matrix.row_ptr());
        fnv1a(h, sys.matrix.col_idx());
        fnv1a(h, sys.matrix.values());
        fnv1a(h, sys.rhs);
        fnv1a(h, sys.boundary_values);
        row.digest = h;
        row.status = "assembled";
        return row;
    }
    std::vector<double> psi;
    poisson_solver_options opt;
    if (c.config == config_kind::paper) {
        opt.method = solver::configuration::paper;
        opt.max_iterations = 300;
    }
    solver::solve_report rep;
    try {
        rep = solve(sys, psi, opt);
    } catch (const sphaml::error& e) {
        row.status = "refused";
        row.message = e.what();
        return row;
    }
    row.status = solver::to_string(rep.status);
    row.message = rep.message;
    row.iterations = rep.iterations;
    row.warned = !rep.warnings.empty();
    // the rule, on the residual recomputed here
    std::vector<double> r;
    sparse::residual(sys.matrix, sys.rhs, psi, r);
    const double b_norm = sparse::norm2(sys.rhs), r_norm = sparse::norm2(r);
    row.relative_residual = b_norm > 0.0 ? r_norm / b_norm : r_norm;
    row.reduction = rep.residual_reduction;
    row.linf = scene::measure_error(particles, sys, s, psi).linf;
    if (rep.converged()) {
        const bool by_tolerance = row.relative_residual <= opt.tolerance * (1.0 + 1e-9);
        const bool by_attainable = rep.message.find("attainable accuracy") != std::string::npos &&
                                   rep.residual_reduction <= opt.attainable_reduction;
        const bool by_rule = c.config == config_kind::paper ? rep.residual_reduction < 1.0 : by_tolerance || by_attainable;
        row.false_converged = !by_rule || !std::isfinite(row.linf);
        if (direct) {
            const auto exact = direct_solve(sys.matrix, sys.rhs);
            double diff = 0.0, size = 0.0;
            for (std::size_t i = 0; i < exact.size(); ++i) {
                diff = std::max(diff, std::abs(psi[i] - exact[i]));
                size = std::max(size, std::abs(exact[i]));
            }
            row.direct_difference = diff / std::max(size, 1e-300);
            if (!(row.direct_difference <= 1e-6)) row.false_converged = true;
        }
    }
    return row;
}

combination_row run(const combination& c, const std::vector<std::int64_t>& nps)
{
    combination_row out;
    out.c = c;
    out.expect = expected(c);
    const auto start = std::chrono::steady_clock::now();
    for (std::size_t m = 0; m < nps.size(); ++m)
        out.solves.push_back(c.dim == 2 ? solve_one<2>(c, nps[m], m == 0) : solve_one<3>(c, nps[m], m == 0));
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // The order over the three resolutions (the least-squares slope of log e against log Np,
    // for resolutions equally spaced in log Np): the L∞ error of disordered particles is one
    // particle's, which wanders from resolution to resolution, so the finest pair alone is noisy.
    const auto& first = out.solves.front();
    const auto& a = out.solves[nps.size() - 2];
    const auto& b = out.solves.back();
    bool all_converged = true;
    for (const auto& s : out.solves) all_converged = all_converged && s.status == "converged" && s.linf > 0.0;
    if (all_converged) {
        out.order = std::log(first.linf / b.linf) / std::log(static_cast<double>(b.np) / static_cast<double>(first.np));
        out.finest_order = std::log(a.linf / b.linf) / std::log(static_cast<double>(b.np) / static_cast<double>(a.np));
        out.order_known = true;
    }
    out.meets = all_converged && (out.expect.order == 0.0 || (out.order_known && out.order >= out.expect.order - 0.2));
    if (out.expect.known_limit)
        for (const auto& s : out.solves) out.meets = out.meets && s.warned; // a known limit must warn
    return out;
}

/// Every combination of the matrix (or the test subset: 2D, the one-call solver).
std::vector<combination> all_combinations(bool subset, int only_dim)
{
    std::vector<combination> all;
    std::uint64_t seed = 1;
    for (int dim : {2, 3}) {
        if (only_dim != 0 && dim != only_dim) continue;
        if (subset && dim != 2) continue;
        for (auto config : {config_kind::automatic, config_kind::paper}) {
            if (subset && config != config_kind::automatic) continue;
            for (auto op : {operator_kind::lsq2, operator_kind::brookshaw})
                for (double eta : {0.0, 0.3, 0.499999})
                    for (auto domain : {domain_kind::box, domain_kind::ball, domain_kind::l_shape})
                        for (auto walls : {wall_kind::dirichlet, wall_kind::faces, wall_kind::curved})
                            for (auto k : {medium::none, medium::constant, medium::smooth, medium::plane, medium::inclusion}) {
                                if (walls == wall_kind::curved && domain != domain_kind::ball) continue;
                                if (walls == wall_kind::faces && domain == domain_kind::ball) continue;
                                // Brookshaw's Neumann walls are mirrors across the unit box's walls
                                if (op == operator_kind::brookshaw && walls != wall_kind::dirichlet &&
                                    domain != domain_kind::box)
                                    continue;
                                const bool materials = k == medium::plane || k == medium::inclusion;
                                for (bool series : {false, true}) {
                                    if (series && (op != operator_kind::lsq2 || !materials)) continue;
                                    combination c;
                                    c.dim = dim;
                                    c.op = op;
                                    c.eta = eta;
                                    c.domain = domain;
                                    c.walls = walls;
                                    c.k = k;
                                    c.config = config;
                                    c.series = series;
                                    c.seed = series ? seed - 1 : seed++; // the same scene as its interface_fit twin
                                    all.push_back(c);
                                }
                            }
        }
    }
    // The refined layout (the box with a 2:1 region, per-particle volume and h), after the others
    // so that their seeds stay; not in the test subset (tests/sph/test_particle_fields.cpp).
    auto refined_box = [&](domain_kind domain, std::initializer_list<config_kind> configs,
                           std::initializer_list<medium> media) {
        for (int dim : {2, 3}) {
            if (subset || (only_dim != 0 && dim != only_dim)) continue;
            for (auto config : configs)
                for (auto op : {operator_kind::lsq2, operator_kind::brookshaw})
                    for (double eta : {0.0, 0.3})
                        for (auto walls : {wall_kind::dirichlet, wall_kind::faces})
                            for (auto k : media) {
                                combination c;
                                c.dim = dim;
                                c.op = op;
                                c.eta = eta;
                                c.domain = domain;
                                c.walls = walls;
                                c.k = k;
                                c.config = config;
                                c.seed = seed++;
                                all.push_back(c);
                            }
        }
    };
    refined_box(domain_kind::refined, {config_kind::automatic, config_kind::paper},
                {medium::none, medium::constant, medium::smooth});
    // 4:1 (two changes of resolution in one step), the one-call solver, after the 2:1 layouts.
    refined_box(domain_kind::refined4, {config_kind::automatic}, {medium::none, medium::smooth});
    return all;
}

std::string fixed(double v, int digits)
{
    char b[64];
    std::snprintf(b, sizeof b, "%.*f", digits, v);
    return b;
}
std::string sci(double v)
{
    char b[64];
    std::snprintf(b, sizeof b, "%.2e", v);
    return b;
}

std::string group_key(const combination& c)
{
    std::ostringstream k;
    k << c.dim << "D | " << name(c.op) << (c.series ? " (interface_series)" : "") << " | " << name(c.domain) << " | "
      << name(c.walls) << " | " << name(c.k);
    return k.str();
}

std::string markdown(const std::vector<combination_row>& rows, const std::string& command,
                     const std::vector<std::int64_t>& np2, const std::vector<std::int64_t>& np3, double seconds)
{
    std::size_t solves = 0, converged = 0, false_conv = 0, refused = 0, meets = 0, limits = 0;
    for (const auto& r : rows) {
        meets += r.meets ? 1 : 0;
        limits += r.expect.known_limit ? 1 : 0;
        for (const auto& s : r.solves) {
            ++solves;
            converged += s.status == "converged" ? 1 : 0;
            false_conv += s.false_converged ? 1 : 0;
            refused += s.status == "refused" ? 1 : 0;
        }
    }
    std::time_t now = std::time(nullptr);
    char date[32];
    std::strftime(date, sizeof date, "%Y-%m-%d", std::gmtime(&now));
    std::ostringstream md;
    md << "# Verification: every combination of features against a manufactured solution\n\n"
       << "Written by `sphaml-verify` (bench/sphaml_verify.cpp); commit " << SPHAML_GIT_REVISION << ", " << date << ", "
       << omp_get_max_threads() << " threads on the project's 2-core Debian 12 VM, " << fixed(seconds, 0)
       << " s. Command:\n\n```sh\n" << command << "\n```\n\n"
       << "Each combination — dimension × operator × disorder η × domain × walls × conductivity × solver "
          "configuration — is solved at three resolutions (2D Np ";
    for (std::size_t i = 0; i < np2.size(); ++i) md << (i ? ", " : "") << np2[i];
    md << "; 3D Np ";
    for (std::size_t i = 0; i < np3.size(); ++i) md << (i ? ", " : "") << np3[i];
    md << ") on a manufactured solution whose source, wall values and Neumann data come from Ψ and k by automatic "
          "differentiation (`scene::manufactured_solution`). Ψ is smooth, or, across a material interface, "
          "continuous with a continuous normal flux and varying along the interface. The observed order is "
          "log(e₁/e₃)/log(Np₃/Np₁) of the L∞ errors over the three resolutions (the least-squares slope for "
          "resolutions equally spaced in log Np); the L∞ error on disordered particles is one particle's, which "
          "moves between resolutions, so the finest pair alone (listed beside it in the worst cases and the CSV) "
          "wanders by ±0.5 about it. A solve is a **false converged** when "
          "it says `converged` and its recomputed residual breaks the rule it states (‖b − Aψ‖/‖b‖ ≤ 10⁻¹², or the "
          "attainable-accuracy rule with a residual fallen by 10⁻⁸; for the paper's AML a fallen residual), or, at "
          "the coarsest resolution, when ψ differs from a sparse LU solve by more than 10⁻⁶ of its size.\n\n"
       << "## Summary\n\n"
       << "| combinations | solves | converged | refused | false converged | meet their expected order | known limits |\n"
       << "|---|---|---|---|---|---|---|\n"
       << "| " << rows.size() << " | " << solves << " | " << converged << " | " << refused << " | " << false_conv << " | "
       << meets << " of " << rows.size() << " | " << limits << " |\n\n";

    // grouped: over η and the configurations
    struct group {
        std::vector<double> orders;
        double expected = 0.0;
        std::string reason;
        std::size_t n = 0, pass = 0;
        double worst_error = 0.0;
    };
    std::map<std::string, group> groups;
    for (const auto& r : rows) {
        auto& g = groups[group_key(r.c)];
        ++g.n;
        g.pass += r.meets ? 1 : 0;
        g.expected = std::max(g.expected, r.expect.order);
        g.reason = r.expect.reason;
        if (r.order_known) g.orders.push_back(r.order);
        for (const auto& s : r.solves) g.worst_error = std::max(g.worst_error, s.linf);
    }
    md << "## Observed orders by group\n\n"
       << "Over η ∈ {0, 0.3, 0.499999} and the configurations (auto, paper); `expected` is the table in "
          "`expected()` of bench/sphaml_verify.cpp (0: no order promised).\n\n"
       << "| dim | operator | domain | walls | k | combinations | expected | observed min | median | max | meet | largest L∞ |\n"
       << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (auto& [key, g] : groups) {
        std::sort(g.orders.begin(), g.orders.end());
        md << "| " << key << " | " << g.n << " | " << fixed(g.expected, 0) << " | ";
        if (g.orders.empty()) md << "– | – | – | ";
        else
            md << fixed(g.orders.front(), 2) << " | " << fixed(g.orders[g.orders.size() / 2], 2) << " | "
               << fixed(g.orders.back(), 2) << " | ";
        md << g.pass << " of " << g.n << " | " << sci(g.worst_error) << " |\n";
    }
    md << "\n## Known limits\n\n"
       << "- **Material interfaces with the node or series treatments.** Least squares with `interface_series` "
          "(the rows marked so above; likewise `harmonic_mean` and `arithmetic_mean`) is first order or worse for a "
          "field that varies along the interface: second order only where the flux is normal to a planar interface. "
          "The assembly puts a warning in `linear_system::warnings` and the one-call `solve` copies it into "
          "`solve_report::warnings`; every such solve above carried it (a known-limit combination without it does "
          "not meet its expectation). `interface_fit` (the scene gives its interface as `material_level_set`) is "
          "the second-order treatment.\n"
       << "- **Brookshaw** off the uniform lattice (η > 0, the ball's curved wall): its consistency error does not "
          "vanish, so no order is promised; the error stays near its coarse value (the largest L∞ above). On the "
          "lattice it is first order, its kernel cut by the walls.\n"
       << "- **The paper's AML iteration on least-squares matrices.** V(2,2) cycles of serial Gauss–Seidel, built "
          "for Brookshaw's symmetric M-matrices, can fail to converge within 300 cycles on the non-symmetric "
          "least-squares matrices with Neumann rows: such solves end `max_iterations`, `diverged` or "
          "`stagnated` (never `converged`) and their combinations are counted as missing their expectation; the "
          "one-call solver (AML-GMRES) solves every one of them.\n\n";
    // refined layouts against their uniform twins (same operator, η, Dirichlet walls, k, solver)
    std::ostringstream refined;
    int worst_extra = 0;
    for (const auto& r : rows) {
        if (!is_refined(r.c.domain) || r.c.walls != wall_kind::dirichlet) continue;
        const auto twin = std::find_if(rows.begin(), rows.end(), [&](const combination_row& b) {
            return b.c.domain == domain_kind::box && b.c.walls == wall_kind::dirichlet && b.c.dim == r.c.dim &&
                   b.c.op == r.c.op && b.c.eta == r.c.eta && b.c.k == r.c.k && b.c.config == r.c.config && !b.c.series;
        });
        if (twin == rows.end()) continue;
        refined << "| " << r.c.dim << " | " << (r.c.domain == domain_kind::refined4 ? "4:1" : "2:1") << " | "
                << name(r.c.op) << " | " << r.c.eta << " | " << name(r.c.k) << " | " << name(r.c.config) << " | ";
        for (std::size_t m = 0; m < r.solves.size(); ++m) {
            refined << (m ? ", " : "") << r.solves[m].iterations << " / " << twin->solves[m].iterations;
            if (r.c.config == config_kind::automatic)
                worst_extra = std::max(worst_extra, r.solves[m].iterations - twin->solves[m].iterations);
        }
        refined << " | " << (r.order_known ? fixed(r.order, 2) : "–") << " | "
                << (twin->order_known ? fixed(twin->order, 2) : "–") << " |\n";
    }
    if (!refined.str().empty())
        md << "## Refined layouts against the uniform box\n\n"
           << "The box with [1/4, 3/4]^d at a half (2:1) or a quarter (4:1) of the spacing "
              "(`sph::make_refined_lattice`, ratio 2 or 4; each particle carries the volume Δx_i^d and the smoothing "
              "length Δx_i of its zone; both operators scale row i by V_i / V̄) against the uniform box at the same "
              "coarse Np, Dirichlet walls: iterations refined / uniform at each Np and the observed orders (the 3D 4:1 "
              "box only in runs with --np3 at most 16). The one-call solver's largest excess over its uniform twin: **"
           << worst_extra << "** iterations.\n\n"
           << "| dim | ratio | operator | η | k | solver | iterations refined / uniform | order refined | order "
              "uniform |\n"
           << "|---|---|---|---|---|---|---|---|---|\n"
           << refined.str() << "\n";
    // worst cases: the lowest order against the expected, then the false converged and failures
    std::vector<const combination_row*> worst;
    for (const auto& r : rows) worst.push_back(&r);
    std::sort(worst.begin(), worst.end(), [](const combination_row* a, const combination_row* b) {
        auto margin = [](const combination_row* r) {
            if (!r->meets) return -100.0 + (r->order_known ? r->order - r->expect.order : -10.0);
            return r->expect.order == 0.0 ? 100.0 : r->order - r->expect.order;
        };
        return margin(a) < margin(b);
    });
    md << "## Worst cases\n\n"
       << "The combinations that miss their expectation first, then the smallest margins over the expected order.\n\n"
       << "| dim | operator | η | domain | walls | k | solver | L∞ at each Np | order (finest pair) | expected | meets | note |\n"
       << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (std::size_t i = 0; i < std::min<std::size_t>(20, worst.size()); ++i) {
        const auto& r = *worst[i];
        md << "| " << r.c.dim << " | " << name(r.c.op) << " | " << r.c.eta << " | " << name(r.c.domain) << " | "
           << name(r.c.walls) << " | " << name(r.c.k) << " | " << name(r.c.config) << " | ";
        for (std::size_t m = 0; m < r.solves.size(); ++m)
            md << (m ? ", " : "") << (r.solves[m].status == "converged" ? sci(r.solves[m].linf) : r.solves[m].status);
        md << " | " << (r.order_known ? fixed(r.order, 2) + " (" + fixed(r.finest_order, 2) + ")" : "–") << " | "
           << fixed(r.expect.order, 0) << " | "
           << (r.meets ? "yes" : "**no**") << " | ";
        std::string note;
        for (const auto& s : r.solves)
            if (s.status != "converged" || s.false_converged) {
                note = (s.false_converged ? "false converged: " : "") + s.message;
                break;
            }
        if (note.size() > 160) note = note.substr(0, 157) + "...";
        for (auto& ch : note)
            if (ch == '|') ch = '/';
        md << note << " |\n";
    }
    return md.str();
}

std::string csv(const std::vector<combination_row>& rows)
{
    std::ostringstream out;
    out << "dim,operator,eta,domain,walls,k,solver,np,unknowns,status,iterations,linf,relative_residual,"
           "residual_reduction,direct_difference,false_converged,warned,order,finest_order,expected,meets\n";
    for (const auto& r : rows)
        for (const auto& s : r.solves)
            out << r.c.dim << ',' << name(r.c.op) << ',' << r.c.eta << ',' << name(r.c.domain) << ',' << name(r.c.walls)
                << ',' << name(r.c.k) << ',' << name(r.c.config) << ',' << s.np << ',' << s.unknowns << ',' << s.status
                << ',' << s.iterations << ',' << sci(s.linf) << ',' << sci(s.relative_residual) << ','
                << sci(s.reduction) << ',' << (s.direct_difference < 0 ? std::string() : sci(s.direct_difference)) << ','
                << (s.false_converged ? 1 : 0) << ',' << (s.warned ? 1 : 0) << ','
                << (r.order_known ? fixed(r.order, 3) : std::string()) << ','
                << (r.order_known ? fixed(r.finest_order, 3) : std::string()) << ',' << r.expect.order << ','
                << (r.meets ? 1 : 0) << '\n';
    return out.str();
}

} // namespace

int main(int argc, char** argv)
{
    CLI::App app{"sphaml-verify: every combination of features against manufactured solutions, checked for false "
                 "convergence and for its order"};
    bool subset = false, quiet = false;
    int dim = 0, threads = 0;
    std::string md_path, csv_path;
    std::vector<std::int64_t> np2{32, 64, 128}, np3{8, 12, 16};
    app.add_flag("--subset", subset, "the test subset: 2D, the one-call solver (186 combinations)");
    app.add_option("--dim", dim, "only this dimension (2 or 3; default both)")->check(CLI::IsMember({0, 2, 3}));
    app.add_option("--np2", np2, "the three 2D resolutions, even (default 32 64 128)")->expected(3);
    app.add_option("--np3", np3, "the three 3D resolutions, even (default 8 12 16)")->expected(3);
    app.add_option("--md", md_path, "write the Markdown report here (docs/verification.md)");
    app.add_option("--csv", csv_path, "write every solve as CSV here");
    app.add_option("--threads", threads, "OpenMP threads (default: all)")->check(CLI::Range(0, 4096));
    app.add_flag("--quiet", quiet, "no line per combination on stderr");
    app.add_flag("--digest", digest_only,
                 "assemble only and print each system's FNV-1a digest (matrix, right-hand side, wall values), one "
                 "line per combination and resolution: a refactoring of the assembly must leave them unchanged");
    std::string only;
    app.add_option("--only", only,
                   "only the combinations whose group contains this text, e.g. \"3D | lsq2 | ball\" (as the report "
                   "names groups: dim | operator | domain | walls | k)");
    return run_tool("sphaml-verify", app, argc, argv, [&] {
        for (const auto* list : {&np2, &np3})
            for (std::size_t i = 0; i < list->size(); ++i) {
                const auto v = (*list)[i];
                if (v < 4 || v % 2 != 0 || (i > 0 && v <= (*list)[i - 1]))
                    throw sphaml::invalid_parameter("sphaml-verify: resolutions must be even, >= 4 and increasing, got " +
                                                    std::to_string(v));
            }
        if (threads > 0) omp_set_num_threads(threads);
        std::ostringstream command;
        for (int i = 0; i < argc; ++i) command << (i ? " " : "") << (i == 0 ? "build/release/bench/sphaml-verify" : argv[i]);
        const auto start = std::chrono::steady_clock::now();
        std::vector<combination_row> rows;
        auto combos = all_combinations(subset, dim);
        if (!only.empty())
            std::erase_if(combos, [&](const combination& c) { return group_key(c).find(only) == std::string::npos; });
        // The 3D 4:1 box only up to Np 16: at Np 24 its 117 000 fine particles' hierarchies took more than
        // 15 GB of the 24 GiB machine (the coarse rows at the change of resolution reach 7.5 fine spacings).
        const bool refined4_3d = np3.back() <= 16;
        std::erase_if(combos, [&](const combination& c) {
            return c.domain == domain_kind::refined4 && c.dim == 3 && !refined4_3d;
        });
        if (!refined4_3d && (dim == 0 || dim == 3))
            std::cerr << "sphaml-verify: the 3D 4:1 refined box is left out at --np3 above 16 (run it with --np3 8 12 16)\n";
        if (digest_only) {
            std::uint64_t all = 14695981039346656037ull;
            for (const auto& c : combos) {
                const auto& nps = c.dim == 2 ? np2 : np3;
                for (const auto np : nps) {
                    const auto row = c.dim == 2 ? solve_one<2>(c, np, false) : solve_one<3>(c, np, false);
                    std::ostringstream line;
                    line << group_key(c) << " | eta " << c.eta << " | " << name(c.config) << " | Np " << np << ": "
                         << (row.status == "refused" ? "refused (" + row.message + ")" : std::to_string(row.digest));
                    std::cout << line.str() << '\n';
                    for (const char ch : line.str()) all = (all ^ static_cast<unsigned char>(ch)) * 1099511628211ull;
                }
            }
            std::cout << "sphaml-verify: " << combos.size() << " combinations assembled, digest " << all << '\n';
            return 0;
        }
        for (std::size_t i = 0; i < combos.size(); ++i) {
            rows.push_back(run(combos[i], combos[i].dim == 2 ? np2 : np3));
            if (!quiet) {
                const auto& r = rows.back();
                std::cerr << "[" << i + 1 << "/" << combos.size() << "] " << group_key(r.c) << " | eta " << r.c.eta
                          << " | " << name(r.c.config) << ": order " << (r.order_known ? fixed(r.order, 2) : "-")
                          << " (expected " << r.expect.order << ") " << (r.meets ? "ok" : "MISS") << ", "
                          << fixed(r.seconds, 2) << " s\n";
            }
        }
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const std::string report = markdown(rows, command.str(), np2, np3, seconds);
        if (!md_path.empty()) write_atomically(md_path, report);
        if (!csv_path.empty()) write_atomically(csv_path, csv(rows));
        std::size_t false_conv = 0, misses = 0;
        for (const auto& r : rows) {
            misses += r.meets ? 0 : 1;
            for (const auto& s : r.solves) false_conv += s.false_converged ? 1 : 0;
        }
        std::cout << "sphaml-verify: " << rows.size() << " combinations, " << false_conv << " false converged, "
                  << misses << " below their expected order, " << fixed(seconds, 1) << " s\n";
        return false_conv == 0 && misses == 0 ? 0 : 1;
    });
}
