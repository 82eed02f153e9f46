#pragma once
/// \file
/// Assembly of a scene's Dirichlet problem into CSR + diagonal index (Algorithm 1) for any
/// Laplacian in difference form L_i ψ = Σ_j c_ij (ψ_j − ψ_i).

#include <algorithm>
#include <cmath>
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "../core/error.hpp"
#include "../core/prefault.hpp"
#include "../core/scalar.hpp"
#include "../core/stopwatch.hpp"
#include "cell_list.hpp"
#include "conductivity.hpp"
#include "dirichlet_reach.hpp"
#include "linear_system.hpp"
#include "neighbour_lists.hpp"
#include "particle_fields.hpp"
#include "particle_set.hpp"
#include "../scene/scene.hpp"

namespace sphaml::sph {

/// One neighbour of particle i: index j, (dx, dy) = x_i − x_j (in 3D also dz) and
/// r = |x_i − x_j|.
template <class Scalar, int Dim = 2>
struct neighbour {
    /// Index of the neighbour particle j.
    std::size_t j;
    /// Components of x_i − x_j, and r = |x_i − x_j|.
    ///@{
    Scalar dx, dy, r;
    ///@}
    /// Component a of x_i − x_j.
    Scalar offset(int a) const { return a == 0 ? dx : dy; }
};
/// The 3D neighbour: also dz.
template <class Scalar>
struct neighbour<Scalar, 3> {
    /// Index of the neighbour particle j.
    std::size_t j;
    /// Components of x_i − x_j, and r = |x_i − x_j|.
    ///@{
    Scalar dx, dy, dz, r;
    ///@}
    /// Component a of x_i − x_j.
    Scalar offset(int a) const { return a == 0 ? dx : a == 1 ? dy : dz; }
};

/// Parameters of the assembly itself (the Laplacian has its own).
struct assembly_params {
    /// Two particles closer than this times Δx are coincident: an error, not a huge weight.
    double coincidence_factor = 1e-8;
    /// Only unknowns row_begin … row_end − 1 have their rows assembled; every other unknown
    /// gets the identity row (1 on the diagonal, 0 in b). A rank of a decomposed layout
    /// assembles so the rows it owns, with its halo particles as columns only. The defaults
    /// assemble every row.
    ///@{
    std::size_t row_begin = 0, row_end = std::numeric_limits<std::size_t>::max();
    ///@}
    /// When not empty, one flag per unknown: only the flagged unknowns inside the range above
    /// have their rows assembled. A rank whose owned and halo particles are interleaved (a
    /// partition of a user layout, kept in the serial order so that each row sums its
    /// neighbours as the serial assembly does) marks its owned rows so.
    std::vector<std::uint8_t> row_mask{};
    /// When positive, the neighbour search's cell side (cell_list's cell_side): a rank of a
    /// partitioned layout passes the whole layout's automatic side, so that its particles are
    /// binned, and their neighbours visited, as in the serial assembly. 0: automatic.
    double cell_side = 0.0;
    /// A mean-zero Neumann problem is refused when |∫ f dV − ∮ g_N dS| exceeds this fraction
    /// of ∫ |f| dV + ∮ |g_N| dS (the quadrature over the particles is second order on the unit
    /// box's lattice).
    double balance_tolerance = 1e-2;
    /// With the user's neighbour lists: search once more and refuse lists that miss a pair
    /// inside the support (the check costs one neighbour search; false trusts the lists).
    bool check_neighbour_lists = true;
};

/// What a Laplacian's neumann_row_weights returns (void for one without wall rows).
template <class Laplacian>
using neumann_row_of = typename Laplacian::neumann_row;

namespace detail {
/// "(x, y)" or "(x, y, z)" for messages.
template <class Point>
std::string point_text(const Point& p)
{
    std::string t = "(";
    for (std::size_t a = 0; a < p.size(); ++a) t += (a ? ", " : "") + to_text(p[a]);
    return t + ")";
}

/// First failure found by any thread; the one of the lowest row wins, so the message does
/// not depend on timing.
struct first_failure {
    std::int64_t row = std::numeric_limits<std::int64_t>::max();
    std::string message;
    int kind = 0; // 1 invalid_particles, 2 invalid_parameter

    void record(std::int64_t r, int k, std::string msg)
    {
#pragma omp critical(sphaml_first_failure)
        if (r < row) {
            row = r;
            kind = k;
            message = std::move(msg);
        }
    }
    void rethrow() const
    {
        if (kind == 1) throw invalid_particles(message);
        if (kind == 2) throw invalid_parameter(message);
    }
};
} // namespace detail

namespace detail {
/// A Neumann problem on every wall has a solution only when ∫ f dV = ∮ g_N dS (the source
/// is carried out through the walls): checked by quadrature over the particles, the unit
/// box's lattice with trapezoidal weights (each coordinate on a wall halves the volume and
/// the wall area), another layout with volume Δx^d and wall area Δx^(d−1) per particle.
template <class Scalar, int Dim, class Scene, class Flux, class Normal>
void check_balance(const particle_set<Scalar, Dim>& particles, const Scene& scene, Flux conductive_flux,
                   Normal wall_normal, double tolerance)
{
    const Scalar dx = particles.spacing();
    const bool unit_box = particles.np() > 0;
    double volume_integral = 0.0, surface_integral = 0.0, magnitude = 0.0;
    for (std::size_t p = 0; p < particles.size(); ++p) {
        const auto x = particles.point(p);
        double weight = 1.0;
        for (int a = 0; a < Dim; ++a) weight *= static_cast<double>(dx);
        if (particles.has_volumes()) weight = static_cast<double>(particles.volumes()[p]);
        if (unit_box)
            for (std::size_t a = 0; a < Dim; ++a)
                if (x[a] == Scalar(0) || x[a] == Scalar(1)) weight *= 0.5;
        const double f = static_cast<double>(scene::source_at(scene, x)) * weight;
        volume_integral += f;
        magnitude += std::abs(f);
        if (!particles.is_boundary(p)) continue;
        auto flux_through = [&](const std::array<Scalar, Dim>& n, double area) {
            const double g = static_cast<double>(conductive_flux(x, n)) * area;
            surface_integral += g;
            magnitude += std::abs(g);
        };
        double area = 1.0;
        for (int a = 0; a + 1 < Dim; ++a) area *= static_cast<double>(dx);
        if (particles.has_volumes()) // a wall particle's share of the wall: V^((d−1)/d)
            area = std::pow(static_cast<double>(particles.volumes()[p]), double(Dim - 1) / double(Dim));
        if (!unit_box) {
            flux_through(wall_normal(p), area);
            continue;
        }
        for (std::size_t a = 0; a < Dim; ++a) { // each wall the particle lies on
            if (x[a] != Scalar(0) && x[a] != Scalar(1)) continue;
            std::array<Scalar, Dim> n{};
            n[a] = x[a] == Scalar(0) ? Scalar(-1) : Scalar(1);
            double wall_area = area;
            for (std::size_t b = 0; b < Dim; ++b)
                if (b != a && (x[b] == Scalar(0) || x[b] == Scalar(1))) wall_area *= 0.5;
            flux_through(n, wall_area);
        }
    }
    const double imbalance = volume_integral - surface_integral;
    if (!(std::abs(imbalance) <= tolerance * magnitude))
        throw invalid_parameter("assemble_poisson: scene '" + scene.name() +
                                "' asks for the mean-zero normalisation but its data do not balance: integral of f = " +
                                to_text(volume_integral) + ", flux through the walls = " + to_text(surface_integral) +
                                ", imbalance " + to_text(imbalance) + " (" + to_text(std::abs(imbalance) / magnitude) +
                                " of their magnitude, expected at most " + to_text(tolerance) + ")");
}
} // namespace detail

namespace detail {
/// Prepares the Laplacian for the particles: their spacing, and their own volumes and
/// smoothing lengths where they carry them.
template <class Scalar, int Dim, class Laplacian>
void prepare_laplacian(Laplacian& laplacian, const particle_set<Scalar, Dim>& particles)
{
    const auto fields = fields_of(particles);
    if constexpr (requires { laplacian.prepare(particles.spacing(), fields); }) {
        laplacian.prepare(particles.spacing(), fields);
    } else {
        if (fields.any())
            throw invalid_parameter("assemble_poisson: the particles carry their own volumes or smoothing lengths, "
                                    "which the " + laplacian.name() + " operator does not take");
        laplacian.prepare(particles.spacing());
    }
}

template <class Index, class Scalar, int Dim, class Scene, class Laplacian>
linear_system<Scalar, Index> assemble_poisson(const particle_set<Scalar, Dim>& particles, const Scene& scene,
                                              Laplacian laplacian, assembly_params prm, const neighbour_lists* lists)
{
    static_assert(Laplacian::kernel_type::dimension == Dim,
                  "assemble_poisson: the Laplacian's kernel is normalised for another dimension than the particles'");
    const std::size_t np = particles.size();
    prepare_laplacian(laplacian, particles);

    linear_system<Scalar, Index> sys;
    sys.unknown_of_particle.assign(np, Index(-1));
    // Neumann walls: their boundary particles become unknowns.
    constexpr bool neumann_scene = scene::has_neumann_walls<Scene, Scalar, Dim>;
    std::vector<std::uint8_t> neumann;
    std::size_t dirichlet = 0;
    if constexpr (neumann_scene) {
        neumann.assign(np, 0);
        for (std::size_t p = 0; p < np; ++p)
            if (particles.is_boundary(p)) {
                neumann[p] = scene::is_neumann_at(scene, particles.point(p)) ? 1 : 0;
                dirichlet += neumann[p] ? 0 : 1;
            }
        if (dirichlet == 0) {
            if (!scene::asks_mean_zero(scene))
                throw invalid_parameter("assemble_poisson: scene '" + scene.name() +
                                        "' has no Dirichlet particle: with Neumann data on every wall the problem is "
                                        "singular (psi + c solves it for every c); a scene that means it says so "
                                        "with mean_zero()");
            sys.mean_zero = true;
        }
    }
    auto is_unknown = [&](std::size_t p) {
        if constexpr (neumann_scene) return !particles.is_boundary(p) || neumann[p] != 0;
        else return !particles.is_boundary(p);
    };
    std::size_t n = 0;
    for (std::size_t p = 0; p < np; ++p)
        if (is_unknown(p)) ++n;
    if (n > static_cast<std::size_t>(std::numeric_limits<Index>::max()))
        throw invalid_parameter("assemble_poisson: " + std::to_string(n) +
                                " unknowns do not fit the index type (max " +
                                std::to_string(std::numeric_limits<Index>::max()) + ")");
    sys.particle_of_unknown.resize(n);
    for (std::size_t p = 0, k = 0; p < np; ++p)
        if (is_unknown(p)) {
            sys.unknown_of_particle[p] = static_cast<Index>(k);
            sys.particle_of_unknown[k++] = p;
        }

    // Scene data: f at free particles, g at boundary particles.
    if (prm.row_begin > prm.row_end)
        throw invalid_parameter("assemble_poisson: row_begin = " + std::to_string(prm.row_begin) + " > row_end = " +
                                std::to_string(prm.row_end) + ", expected row_begin <= row_end");
    const std::size_t row_begin = std::min(prm.row_begin, n), row_end = std::min(prm.row_end, n);
    if (!prm.row_mask.empty() && prm.row_mask.size() != n)
        throw invalid_parameter("assemble_poisson: row_mask has " + std::to_string(prm.row_mask.size()) +
                                " flags for " + std::to_string(n) + " unknowns, expected one per unknown or none");
    // A mean-zero system pins its first unknown (ψ_0 = 0, an identity row) to make A regular.
    auto assembled = [&](std::int64_t k) {
        return static_cast<std::size_t>(k) >= row_begin && static_cast<std::size_t>(k) < row_end &&
               (prm.row_mask.empty() || prm.row_mask[static_cast<std::size_t>(k)] != 0) && !(sys.mean_zero && k == 0);
    };

    detail::first_failure failure;
    sys.boundary_values.assign(np, Scalar(0));
    sys.rhs.assign(n, Scalar(0));
    const auto np_i = static_cast<std::int64_t>(np);
#pragma omp parallel for schedule(static)
    for (std::int64_t p = 0; p < np_i; ++p) {
        const Index k = sys.unknown_of_particle[p];
        const auto at = particles.point(static_cast<std::size_t>(p));
        if (k < 0) {
            const Scalar g = scene::boundary_value_at(scene, at);
            if (!math::isfinite(g))
                failure.record(p, 1, "assemble_poisson: boundary value at particle " + std::to_string(p) + " " +
                                         detail::point_text(at) + " is " + to_text(g) + ", expected a finite value");
            sys.boundary_values[p] = g;
        } else {
            const Scalar f = scene::source_at(scene, at);
            if (!math::isfinite(f))
                failure.record(p, 1, "assemble_poisson: source at particle " + std::to_string(p) + " " +
                                         detail::point_text(at) + " is " + to_text(f) + ", expected a finite value");
            sys.rhs[k] = -f;
        }
    }
    failure.rethrow();

    // The conductivity of every particle, once (a neighbour's k enters each of its pairs).
    const bool conductive = scene::uses_conductivity<Scalar, Dim>(scene);
    std::vector<Scalar> conductivity;
    auto conductivity_of_point = [&scene](const std::array<Scalar, Dim>& x) {
        if constexpr (scene::has_conductivity_member<Scene, Scalar, Dim>) return scene::conductivity_at(scene, x);
        else return Scalar(1);
    };
    auto level_set_of_point = [&scene]([[maybe_unused]] const std::array<Scalar, Dim>& x) {
        if constexpr (scene::has_material_level_set<Scene, Scalar, Dim>)
            return static_cast<Scalar>(scene.material_level_set(x));
        else return Scalar(0);
    };
    // f at every particle, Dirichlet ones included: interface_fit's jump of ∂²Ψ/∂n² reads it.
    std::vector<Scalar> source_everywhere;
    const bool needs_source = [&] {
        if constexpr (requires { laplacian.parameters().conductivity; })
            return conductive && laplacian.parameters().conductivity == conductivity_treatment::interface_fit;
        else return false;
    }();
    // A material interface with every particle on one side: the other material has no
    // particle, so the discretization would not see it (an inclusion finer than the layout).
    if (conductive && scene::gives_material_level_set<Scalar, Dim>(scene)) {
        std::size_t negative = 0, positive = 0;
        for (std::size_t p = 0; p < np; ++p) {
            const Scalar phi = level_set_of_point(particles.point(p));
            if (!math::isfinite(phi))
                throw invalid_particles("assemble_poisson: material_level_set at particle " + std::to_string(p) + " " +
                                        detail::point_text(particles.point(p)) + " is " + to_text(phi) +
                                        ", expected a finite value");
            negative += phi < Scalar(0) ? 1 : 0;
            positive += phi > Scalar(0) ? 1 : 0;
        }
        if (np > 0 && (negative == 0 || positive == 0))
            throw invalid_particles("assemble_poisson: scene '" + scene.name() + "' gives a material interface "
                                    "(material_level_set) with no particle on one side (" + std::to_string(negative) +
                                    " particles where phi < 0, " + std::to_string(positive) +
                                    " where phi > 0): the other material would not be seen; refine the layout or "
                                    "drop the interface");
    }
    if (needs_source) {
        source_everywhere.resize(np);
        for (std::size_t p = 0; p < np; ++p) {
            const Scalar f = scene::source_at(scene, particles.point(p));
            if (!math::isfinite(f))
                throw invalid_particles("assemble_poisson: source at particle " + std::to_string(p) + " " +
                                        detail::point_text(particles.point(p)) + " is " + to_text(f) +
                                        ", expected a finite value");
            source_everywhere[p] = f;
        }
    }
    const conductivity_field<Scalar, particle_set<Scalar, Dim>, decltype(conductivity_of_point),
                             decltype(level_set_of_point)>
        field{conductivity, particles, conductivity_of_point, level_set_of_point,
              scene::gives_material_level_set<Scalar, Dim>(scene), needs_source ? &source_everywhere : nullptr};
    if constexpr (scene::has_conductivity_member<Scene, Scalar, Dim>) {
        static_assert(requires(const Laplacian& l, const std::vector<neighbour<Scalar, Dim>>& nb, std::vector<Scalar>& c) {
            l.conductive_row_weights(std::size_t{0}, nb, field, c);
        }, "assemble_poisson: the scene has a conductivity but the Laplacian has no conductive_row_weights");
        if (conductive) {
            conductivity.resize(np);
#pragma omp parallel for schedule(static)
            for (std::int64_t p = 0; p < np_i; ++p) {
                const auto at = particles.point(static_cast<std::size_t>(p));
                const Scalar k = scene::conductivity_at(scene, at);
                if (!(k > Scalar(0)) || !math::isfinite(k))
                    failure.record(p, 1, "assemble_poisson: conductivity at particle " + std::to_string(p) + " " +
                                             detail::point_text(at) + " is " + to_text(k) +
                                             ", expected a positive finite value");
                conductivity[static_cast<std::size_t>(p)] = k;
            }
            failure.rethrow();
        }
    }

    // g_N = ∂Ψ/∂n at a wall point: the scene's datum, or −q/k for a heat-flux scene.
    auto scene_normal_flux = [&]([[maybe_unused]] const std::array<Scalar, Dim>& x,
                                 [[maybe_unused]] const std::array<Scalar, Dim>& nrm) {
        if constexpr (neumann_scene)
            return scene::normal_derivative_at(scene, x, nrm, conductive ? conductivity_of_point(x) : Scalar(1));
        else return Scalar(0);
    };

    stopwatch clock;
    const cell_list<Scalar, Dim> cells(particles.coordinates(), laplacian.support_radius(),
                                       static_cast<Scalar>(prm.cell_side));
    // The query's callback takes (j, dx, dy, r2) in 2D and (j, dx, dy, dz, r2) in 3D; these
    // adapters give the loops below one signature, (j, r2) and (j, neighbour with r = r2).
    // With per-particle smoothing lengths a pair counts only inside its own support.
    auto in_support = [&laplacian](std::size_t i, std::size_t j, Scalar r2) {
        if constexpr (requires { laplacian.variable_support(); }) {
            if (laplacian.variable_support()) {
                const Scalar s = laplacian.pair_support(i, j);
                return r2 < s * s;
            }
        }
        return true;
    };
    auto search = [&cells, &particles, &in_support](std::size_t i, auto&& f) {
        if constexpr (Dim == 2)
            cells.for_each_neighbour(particles.point(i), [&](std::size_t j, Scalar dx, Scalar dy, Scalar r2) {
                if (in_support(i, j, r2)) f(neighbour<Scalar, Dim>{j, dx, dy, r2});
            });
        else
            cells.for_each_neighbour(particles.point(i), [&](std::size_t j, Scalar dx, Scalar dy, Scalar dz, Scalar r2) {
                if (in_support(i, j, r2)) f(neighbour<Scalar, Dim>{j, dx, dy, dz, r2});
            });
    };
    // The user's lists (sorted, repeats removed): the offsets as the search computes them, pairs
    // beyond the support dropped.
    const Scalar radius2 = cells.radius() * cells.radius();
    auto listed = [&](std::size_t i, auto&& f) {
        const auto xi = particles.point(i);
        lists->for_each(i, [&](std::size_t j) {
            neighbour<Scalar, Dim> q{};
            q.j = j;
            Scalar r2 = Scalar(0);
            for (int a = 0; a < Dim; ++a) {
                const Scalar d = xi[static_cast<std::size_t>(a)] - particles.coordinate(a)[j];
                r2 += d * d;
                if (a == 0) q.dx = d;
                else if (a == 1) q.dy = d;
                else if constexpr (Dim == 3) q.dz = d;
            }
            q.r = r2;
            if (j != i && r2 < radius2 && in_support(i, j, r2)) f(q);
        });
    };
    auto visit = [&](std::size_t i, auto&& f) {
        if (lists) listed(i, f);
        else search(i, f);
    };
    if (lists && prm.check_neighbour_lists) {
        for (std::size_t i = 0; i < np; ++i) {
            if (sys.unknown_of_particle[i] < 0) continue; // a Dirichlet particle's row is not assembled
            search(i, [&](const neighbour<Scalar, Dim>& q) {
                if (q.j != i && !lists->contains_sorted(i, q.j))
                    throw invalid_particles("assemble_poisson: particles " + std::to_string(i) + " and " +
                                            std::to_string(q.j) + " are " + to_text(math::sqrt(q.r)) +
                                            " apart, inside the operator's support, but " + std::to_string(q.j) +
                                            " is not in the neighbour list of " + std::to_string(i));
            });
        }
    }
    const Scalar min_r = static_cast<Scalar>(prm.coincidence_factor) * particles.spacing();
    const auto n_i = static_cast<std::int64_t>(n);

    // Neumann walls. A Laplacian with neumann_row_weights (least squares) gives a wall
    // particle the constraint row of its own fit, ∂ψ/∂n = g_N; any other (Brookshaw) keeps
    // the PDE row there and, in every row near a Neumann wall of the unit box, sees mirror
    // (ghost) particles across the wall: the mirror j' of j has ψ_j' = ψ_j + 2 d_j g_N, d_j the
    // distance of j to the wall (second order for a flat wall), with images across two or
    // three walls at the box's Neumann edges and corners.
    constexpr bool constraint_rows = requires(const Laplacian& l, const std::vector<neighbour<Scalar, Dim>>& q,
                                              const std::array<Scalar, Dim>& v, std::vector<Scalar>& c) {
        l.neumann_row_weights(std::size_t{0}, q, v, c).flux;
    };
    // A conductive scene's wall rows see its equation: a Laplacian with constraint rows must
    // then have the conductive form too.
    constexpr bool conductive_walls = requires(const Laplacian& l, const std::vector<neighbour<Scalar, Dim>>& q,
                                               const std::array<Scalar, Dim>& v, std::vector<Scalar>& c) {
        l.conductive_neumann_row_weights(std::size_t{0}, q, v, field, c).flux;
    };
    static_assert(!constraint_rows || !scene::has_conductivity_member<Scene, Scalar, Dim> || conductive_walls,
                  "assemble_poisson: the scene has a conductivity and Neumann walls, but the Laplacian's wall rows "
                  "have no conductive form (conductive_neumann_row_weights)");
    const bool unit_box = particles.np() > 0; // a lattice of [0, 1]^Dim: walls known
    bool mirrors = false;
    if constexpr (neumann_scene) {
        mirrors = !constraint_rows && dirichlet < particles.count_boundary();
        if (mirrors && !unit_box)
            throw invalid_parameter("assemble_poisson: scene '" + scene.name() + "' has Neumann walls and the " +
                                    laplacian.name() + " operator mirrors particles across them, which needs the "
                                    "walls of the unit box (a lattice); use the least-squares operator on this layout");
    }
    const Scalar support = laplacian.support_radius();
    // The outward normal of a Neumann particle: the particle set's, or the unit box's walls'.
    auto wall_normal = [&](std::size_t p) {
        std::array<Scalar, Dim> nrm{};
        if (particles.has_normals()) return particles.normal(p);
        if (!unit_box)
            throw invalid_particles("assemble_poisson: Neumann particle " + std::to_string(p) + " at " +
                                    detail::point_text(particles.point(p)) +
                                    " has no normal: give the particle set its normals (set_normals)");
        const auto x = particles.point(p);
        Scalar len2 = Scalar(0);
        for (std::size_t a = 0; a < Dim; ++a) {
            nrm[a] = x[a] == Scalar(0) ? Scalar(-1) : x[a] == Scalar(1) ? Scalar(1) : Scalar(0);
            len2 += nrm[a] * nrm[a];
        }
        if (len2 == Scalar(0))
            throw invalid_particles("assemble_poisson: Neumann particle " + std::to_string(p) + " at " +
                                    detail::point_text(x) + " is on no wall of the unit box");
        for (auto& v : nrm) v /= math::sqrt(len2);
        return nrm;
    };
    // Calls f(ghost neighbour, ψ_j' − ψ_j) for every mirror j' within the support of i: the
    // images across one wall (ψ_j' − ψ_j = 2 d_j g_N) and, near an edge or corner of two or
    // three Neumann walls, across each of them in turn (the sum of those terms).
    auto for_each_ghost = [&](std::size_t i, auto&& f) {
        if (!mirrors) return;
        const auto xi = particles.point(i);
        // side[a]: −1 (no image across axis a) or the wall x_a = 0 or 1 within the support
        std::array<int, Dim> near{};
        for (std::size_t a = 0; a < Dim; ++a) {
            near[a] = -1;
            if (xi[a] < support) near[a] = 0;
            else if (Scalar(1) - xi[a] < support) near[a] = 1;
        }
        for (unsigned mask = 1; mask < (1u << Dim); ++mask) {
            bool usable = true;
            auto mirror = xi;
            for (std::size_t a = 0; a < Dim; ++a)
                if (mask & (1u << a)) {
                    if (near[a] < 0) usable = false;
                    else mirror[a] = Scalar(2 * near[a]) - xi[a];
                }
            if (!usable) continue;
            auto ghost = [&](std::size_t j, std::array<Scalar, Dim> d, Scalar r2) {
                if (r2 == Scalar(0)) return; // i on the walls: its own image is itself
                if (!in_support(i, j, r2)) return;
                const auto xj = particles.point(j);
                Scalar jump = Scalar(0);
                for (std::size_t a = 0; a < Dim; ++a) {
                    if (!(mask & (1u << a))) continue;
                    const Scalar side = Scalar(near[a]);
                    const Scalar dj = math::abs(xj[a] - side);
                    if (dj == Scalar(0)) return; // j on this wall: this image is a lower one's
                    auto foot = xj;
                    foot[a] = side;
                    if (!scene::is_neumann_at(scene, foot)) return; // a Dirichlet wall: no images
                    std::array<Scalar, Dim> outward{};
                    outward[a] = near[a] == 0 ? Scalar(-1) : Scalar(1);
                    jump += Scalar(2) * dj * scene_normal_flux(foot, outward);
                    d[a] = -d[a]; // x_i − x_j' from x_i' − x_j
                }
                neighbour<Scalar, Dim> q;
                q.j = j;
                q.dx = d[0];
                q.dy = d[1];
                if constexpr (Dim == 3) q.dz = d[2];
                q.r = r2;
                f(q, jump);
            };
            if constexpr (Dim == 2)
                cells.for_each_neighbour(mirror, [&](std::size_t j, Scalar dx, Scalar dy, Scalar r2) {
                    ghost(j, {dx, dy}, r2);
                });
            else
                cells.for_each_neighbour(mirror, [&](std::size_t j, Scalar dx, Scalar dy, Scalar dz, Scalar r2) {
                    ghost(j, {dx, dy, dz}, r2);
                });
        }
    };
    auto is_neumann_particle = [&](std::size_t p) {
        if constexpr (neumann_scene) return neumann[p] != 0;
        else return false;
    };

    // Every unknown is a column, but for the pinned ψ_0 = 0 of a mean-zero system, which
    // contributes nothing (dropping it keeps A symmetric where the operator is).
    auto is_column = [&](Index u) { return u > 0 || (u == 0 && !sys.mean_zero); };
    if constexpr (neumann_scene)
        if (sys.mean_zero) {
            // ∇·(k ∇Ψ) = f: the source leaves through the walls as k ∂Ψ/∂n.
            auto conductive_flux = [&](const std::array<Scalar, Dim>& x, const std::array<Scalar, Dim>& nrm) {
                return (conductive ? conductivity_of_point(x) : Scalar(1)) * scene_normal_flux(x, nrm);
            };
            detail::check_balance(particles, scene, conductive_flux, wall_normal, prm.balance_tolerance);
        }

    // Pass 1: row lengths (free neighbours + the diagonal), coincidence and isolation checks.
    auto row_ptr = sphaml::detail::prefaulted_vector<std::int64_t>(n + 1);
#pragma omp parallel for schedule(static)
    for (std::int64_t k = 0; k < n_i; ++k) {
        if (!assembled(k)) {
            row_ptr[k + 1] = 1;
            continue;
        }
        const std::size_t i = sys.particle_of_unknown[k];
        std::int64_t free_nb = 0, all_nb = 0;
        std::vector<Index> columns; // only for rows with mirrors, whose columns may repeat
        visit(i, [&](const neighbour<Scalar, Dim>& q) {
            const std::size_t j = q.j;
            const Scalar r2 = q.r;
            if (j == i) return;
            if (r2 < min_r * min_r)
                failure.record(static_cast<std::int64_t>(i), 1,
                               "assemble_poisson: particles " + std::to_string(i) + " and " + std::to_string(j) +
                                   " are " + to_text(math::sqrt(r2)) + " apart, expected at least " +
                                   to_text(min_r) + " (coincident particles)");
            ++all_nb;
            if (is_column(sys.unknown_of_particle[j])) {
                ++free_nb;
                if (mirrors) columns.push_back(sys.unknown_of_particle[j]);
            }
        });
        if (mirrors) {
            bool ghosts = false;
            for_each_ghost(i, [&](const neighbour<Scalar, Dim>& q, Scalar) {
                ghosts = true;
                if (q.j != i && is_column(sys.unknown_of_particle[q.j])) columns.push_back(sys.unknown_of_particle[q.j]);
            });
            if (ghosts) {
                std::sort(columns.begin(), columns.end());
                free_nb = static_cast<std::int64_t>(std::unique(columns.begin(), columns.end()) - columns.begin());
            }
        }
        if (all_nb == 0)
            failure.record(static_cast<std::int64_t>(i), 1,
                           "assemble_poisson: particle " + std::to_string(i) + " at " +
                               detail::point_text(particles.point(i)) + " has no neighbour within " + to_text(cells.radius()) +
                               ", expected at least one (isolated particle)");
        row_ptr[k + 1] = free_nb + 1;
    }
    failure.rethrow();
    for (std::size_t k = 0; k < n; ++k) row_ptr[k + 1] += row_ptr[k];
    sys.neighbour_seconds = clock.seconds();
    clock.restart();

    // Pass 2: weights, sorted columns, diagonal index, boundary terms into b.
    auto col = sphaml::detail::prefaulted_vector<Index>(static_cast<std::size_t>(row_ptr[n]));
    auto val = sphaml::detail::prefaulted_vector<Scalar>(col.size());
    auto diag = sphaml::detail::prefaulted_vector<std::int64_t>(n);
    std::vector<std::uint8_t> anchored(n, 0); // the row couples to a fixed value
    // Rows that couple across a conductivity jump, whose order docs/verification.md measures.
    std::int64_t jump_rows = 0;
    const auto treatment = [&] {
        if constexpr (requires { laplacian.parameters().conductivity; }) return laplacian.parameters().conductivity;
        else return conductivity_treatment::harmonic_mean;
    }();
    auto is_jump = [&](Scalar ki, Scalar kj) {
        if (treatment == conductivity_treatment::interface_fit) return false; // second order across it
        if (treatment == conductivity_treatment::interface_series) return ki != kj;
        return ki > Scalar(2) * kj || kj > Scalar(2) * ki;
    };
#pragma omp parallel reduction(+ : jump_rows)
    {
        std::vector<neighbour<Scalar, Dim>> nb;
        std::vector<Scalar> c, ghost_value; // ghost_value: 2 d_j g_N of the mirrors after the real neighbours
        std::vector<std::pair<Index, Scalar>> entries;
#pragma omp for schedule(static)
        for (std::int64_t k = 0; k < n_i; ++k) {
            if (!assembled(k)) { // the identity row of an unknown this call does not assemble
                const std::int64_t pos = row_ptr[k];
                col[pos] = static_cast<Index>(k);
                val[pos] = Scalar(1);
                diag[k] = pos;
                sys.rhs[k] = Scalar(0);
                anchored[k] = 1;
                continue;
            }
            const std::size_t i = sys.particle_of_unknown[k];
            nb.clear();
            visit(i, [&](neighbour<Scalar, Dim> q) {
                if (q.j == i) return;
                q.r = math::sqrt(q.r);
                nb.push_back(q);
            });
            const std::size_t real = nb.size();
            ghost_value.clear();
            for_each_ghost(i, [&](neighbour<Scalar, Dim> q, Scalar value) {
                q.r = math::sqrt(q.r);
                nb.push_back(q);
                ghost_value.push_back(value);
            });
            c.resize(nb.size());
            Scalar neumann_source = Scalar(0); // the constraint row's right-hand side
            Scalar row_correction = Scalar(0); // Σ_j c_ij (ψ_j − ψ_i) = f_i + row_correction
            const bool constraint_row = constraint_rows && is_neumann_particle(i);
            try {
                if constexpr (constraint_rows) {
                    if (constraint_row) {
                        const auto nrm = wall_normal(i);
                        const Scalar g = scene_normal_flux(particles.point(i), nrm);
                        if (!math::isfinite(g))
                            throw invalid_particles("assemble_poisson: Neumann value at particle " + std::to_string(i) +
                                                    " " + detail::point_text(particles.point(i)) + " is " + to_text(g) +
                                                    ", expected a finite value");
                        neumann_row_of<Laplacian> row;
                        if constexpr (conductive_walls)
                            row = conductive ? laplacian.conductive_neumann_row_weights(i, nb, nrm, field, c)
                                             : laplacian.neumann_row_weights(i, nb, nrm, c);
                        else row = laplacian.neumann_row_weights(i, nb, nrm, c);
                        neumann_source = row.flux * g + row.source * scene::source_at(scene, particles.point(i));
                        row_correction = row.correction;
                    }
                }
                if constexpr (scene::has_conductivity_member<Scene, Scalar, Dim>) {
                    if (!constraint_row && conductive) {
                        using returned = decltype(laplacian.conductive_row_weights(i, nb, field, c));
                        if constexpr (std::is_void_v<returned>) laplacian.conductive_row_weights(i, nb, field, c);
                        else row_correction = laplacian.conductive_row_weights(i, nb, field, c);
                    } else if (!constraint_row) laplacian.row_weights(i, nb, c);
                } else if (!constraint_row) {
                    laplacian.row_weights(i, nb, c);
                }
            } catch (const error& e) { // no exception may leave an OpenMP region
                failure.record(static_cast<std::int64_t>(i), 1, e.what());
                continue;
            }
            if (conductive)
                for (const auto& q : nb)
                    if (is_jump(conductivity[i], conductivity[q.j])) {
                        ++jump_rows;
                        break;
                    }
            entries.clear();
            Scalar diagonal = Scalar(0), boundary_term = Scalar(0);
            for (std::size_t m = 0; m < nb.size(); ++m) {
                if (m >= real) { // a mirror: ψ_j' = ψ_j + 2 d_j g_N
                    boundary_term += c[m] * ghost_value[m - real];
                    if (nb[m].j == i) continue; // i's own mirror: ψ_i' − ψ_i is known
                }
                diagonal += c[m];
                const Index u = sys.unknown_of_particle[nb[m].j];
                if (u < 0) boundary_term += c[m] * sys.boundary_values[nb[m].j];
                else if (is_column(u)) entries.emplace_back(u, -c[m]);
                if (!is_column(u)) anchored[k] = 1;
            }
            entries.emplace_back(static_cast<Index>(k), diagonal);
            // Insertion sort: the cell list visits the neighbours a few lattice rows at a time in
            // increasing x, so they arrive nearly in column order and few entries move (columns
            // are distinct, so the order is the one std::sort gives).
            for (std::size_t m = 1; m < entries.size(); ++m) {
                const auto e = entries[m];
                std::size_t p = m;
                for (; p > 0 && entries[p - 1].first > e.first; --p) entries[p] = entries[p - 1];
                entries[p] = e;
            }
            if (real < nb.size()) { // a mirror's column may repeat a real neighbour's (or i's): merge
                std::size_t w = 0;
                for (std::size_t m = 0; m < entries.size(); ++m) {
                    if (w > 0 && entries[w - 1].first == entries[m].first) entries[w - 1].second += entries[m].second;
                    else entries[w++] = entries[m];
                }
                entries.resize(w);
            }
            std::int64_t pos = row_ptr[k];
            for (const auto& [cidx, v] : entries) {
                if (cidx == static_cast<Index>(k)) diag[k] = pos;
                col[pos] = cidx;
                val[pos] = v;
                ++pos;
            }
            if (constraint_row) sys.rhs[k] = neumann_source;
            sys.rhs[k] += boundary_term - row_correction;
            if (mirrors && is_neumann_particle(i)) {
                // A particle on a Neumann wall is its own mirror, so its row sees each inner
                // neighbour twice (j and j' are equally far) where j's row sees it once: halving
                // its row (per wall it lies on) keeps A symmetric without changing ψ.
                const auto xi = particles.point(i);
                Scalar scale = Scalar(1);
                for (std::size_t a = 0; a < Dim; ++a)
                    if (xi[a] == Scalar(0) || xi[a] == Scalar(1)) scale /= Scalar(2);
                for (std::int64_t q = row_ptr[k]; q < row_ptr[k + 1]; ++q) val[q] *= scale;
                sys.rhs[k] *= scale;
            }
            if constexpr (requires { laplacian.row_scale(i); }) {
                // an operator that keeps −L symmetric by scaling rows (Brookshaw with volumes V_i)
                const Scalar scale = laplacian.row_scale(i);
                if (scale != Scalar(1)) {
                    for (std::int64_t q = row_ptr[k]; q < row_ptr[k + 1]; ++q) val[q] *= scale;
                    sys.rhs[k] *= scale;
                }
            }
            if (!math::isfinite(diagonal) || !(diagonal > Scalar(0)) || !math::isfinite(boundary_term))
                failure.record(static_cast<std::int64_t>(i), 1,
                               "assemble_poisson: diagonal of particle " + std::to_string(i) + " is " +
                                   to_text(diagonal) + ", expected a positive finite value");
        }
    }
    // A component of the unknowns that reaches no fixed value is singular: say so by name, also
    // where its rows failed another check first (a least-squares row without walls is often
    // one-sided, with a negative diagonal, which would hide the cause).
    auto refuse_unanchored = [&](const std::optional<unanchored_component>& lost) {
        if (!lost) return;
        const std::size_t p = sys.particle_of_unknown[lost->first_unknown];
        throw invalid_particles(
            "assemble_poisson: " + std::to_string(lost->size) + " of the " + std::to_string(n) + " unknowns (" +
            std::to_string(lost->components) + (lost->components == 1 ? " component" : " components") +
            " in all) form a component that reaches no Dirichlet particle, particle " + std::to_string(p) + " at " +
            detail::point_text(particles.point(p)) + " among them: psi + c solves it for every c. Give that part " +
            "of the layout a Dirichlet (boundary) particle" +
            (sys.mean_zero ? "; mean_zero() fixes the constant of the first component only"
                           : ", or, with Neumann data on every wall, a scene that asks mean_zero()"));
    };
    if (failure.kind != 0) {
        std::vector<std::uint8_t> fixed(n, 0);
        for (std::size_t k = 0; k < n; ++k) fixed[k] = assembled(static_cast<std::int64_t>(k)) ? 0 : 1;
        auto neighbours_of = [&](std::size_t k, auto&& link) {
            visit(sys.particle_of_unknown[k], [&](const neighbour<Scalar, Dim>& q) {
                const Index u = sys.unknown_of_particle[q.j];
                if (is_column(u)) link(static_cast<std::size_t>(u));
                else fixed[k] = 1;
            });
        };
        refuse_unanchored(find_unanchored_component(n, neighbours_of, fixed));
    }
    failure.rethrow();
    auto matrix_neighbours = [&](std::size_t k, auto&& link) {
        for (std::int64_t q = row_ptr[k]; q < row_ptr[k + 1]; ++q) link(static_cast<std::size_t>(col[q]));
    };
    refuse_unanchored(find_unanchored_component(n, matrix_neighbours, anchored));
    if (jump_rows > 0)
        sys.warnings.push_back(
            std::to_string(jump_rows) + " rows couple across a conductivity jump (" + to_string(treatment) +
            " treatment): first order there for a field that varies along the interface" +
            (treatment == conductivity_treatment::interface_series
                 ? " (second order only where the flux is normal to a planar interface)"
                 : "") +
            "; measured orders in docs/verification.md");
    sys.weight_seconds = clock.seconds();
    sys.matrix = sparse::csr_matrix<Scalar, Index>::from_trusted(static_cast<Index>(n), static_cast<Index>(n),
                                                                  std::move(row_ptr), std::move(col), std::move(val),
                                                                  std::move(diag));
    return sys;
}
} // namespace detail

/// Assembles A ψ = b (A = −L, b = −f + boundary terms) for the free particles. For a scene
/// with a conductivity k, L approximates ∇·(k ∇ψ) through the Laplacian's
/// conductive_row_weights (k is evaluated once per particle, boundary particles included).
/// For a scene with Neumann walls their boundary particles are unknowns too: a Laplacian with
/// neumann_row_weights gives them its wall rows, any other sees mirrored particles across the
/// unit box's Neumann walls; with no Dirichlet particle left the scene must ask mean_zero().
///
/// \tparam Index      column index type of the matrix
/// \param particles   the particle set; its spacing() is the Δx of the Laplacian
/// \param scene       f and g of the problem
/// \param laplacian   a Laplacian with prepare(Δx), support_radius() and row_weights()
/// \param prm         the coincidence threshold, the rows to assemble, the balance tolerance
/// \throws invalid_particles  for coincident particles, a free particle with no neighbour,
///                            a source / boundary value that is not finite, or a
///                            conductivity that is not positive and finite
/// \throws invalid_parameter  when the unknowns do not fit Index or the Laplacian's
///                            parameters are out of range; for a Neumann problem with no
///                            Dirichlet particle that is not mean_zero(), or whose data do not
///                            balance; for mirrors on a layout that is not the unit box's lattice
template <class Index = std::int32_t, class Scalar, int Dim, class Scene, class Laplacian>
linear_system<Scalar, Index> assemble_poisson(const particle_set<Scalar, Dim>& particles, const Scene& scene,
                                              Laplacian laplacian, assembly_params prm = {})
{
    return detail::assemble_poisson<Index>(particles, scene, std::move(laplacian), std::move(prm), nullptr);
}

/// As assemble_poisson above, with the user's neighbour lists in place of sphaml's search:
/// pairs beyond the operator's support are dropped, and lists that are not symmetric, or (with
/// prm.check_neighbour_lists) miss a pair inside the support, are refused naming the pair.
/// \throws invalid_particles  for bad lists, and as assemble_poisson above
template <class Index = std::int32_t, class Scalar, int Dim, class Scene, class Laplacian>
linear_system<Scalar, Index> assemble_poisson(const particle_set<Scalar, Dim>& particles, const Scene& scene,
                                              Laplacian laplacian, assembly_params prm, const neighbour_lists& lists)
{
    const neighbour_lists sorted = lists.validated(particles.size());
    return detail::assemble_poisson<Index>(particles, scene, std::move(laplacian), std::move(prm), &sorted);
}

} // namespace sphaml::sph
