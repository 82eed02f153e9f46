#pragma once
/// \file
/// Assembly of a scene's Dirichlet problem into CSR + diagonal index (Algorithm 1) for any
/// Laplacian in difference form L_i ψ = Σ_j c_ij (ψ_j − ψ_i).

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "../core/error.hpp"
#include "../core/prefault.hpp"
#include "../core/scalar.hpp"
#include "../core/stopwatch.hpp"
#include "cell_list.hpp"
#include "conductivity.hpp"
#include "linear_system.hpp"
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
};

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

/// Assembles A ψ = b (A = −L, b = −f + boundary terms) for the free particles. For a scene
/// with a conductivity k, L approximates ∇·(k ∇ψ) through the Laplacian's
/// conductive_row_weights (k is evaluated once per particle, boundary particles included).
///
/// \tparam Index      column index type of the matrix
/// \param particles   the particle set; its spacing() is the Δx of the Laplacian
/// \param scene       f and g of the problem
/// \param laplacian   a Laplacian with prepare(Δx), support_radius() and row_weights()
/// \param prm         the coincidence threshold
/// \throws invalid_particles  for coincident particles, a free particle with no neighbour,
///                            a source / boundary value that is not finite, or a
///                            conductivity that is not positive and finite
/// \throws invalid_parameter  when the unknowns do not fit Index or the Laplacian's
///                            parameters are out of range
template <class Index = std::int32_t, class Scalar, int Dim, class Scene, class Laplacian>
linear_system<Scalar, Index> assemble_poisson(const particle_set<Scalar, Dim>& particles, const Scene& scene,
                                              Laplacian laplacian, assembly_params prm = {})
{
    static_assert(Laplacian::kernel_type::dimension == Dim,
                  "assemble_poisson: the Laplacian's kernel is normalised for another dimension than the particles'");
    const std::size_t np = particles.size();
    laplacian.prepare(particles.spacing());

    linear_system<Scalar, Index> sys;
    sys.unknown_of_particle.assign(np, Index(-1));
    std::size_t n = 0;
    for (std::size_t p = 0; p < np; ++p)
        if (!particles.is_boundary(p)) ++n;
    if (n > static_cast<std::size_t>(std::numeric_limits<Index>::max()))
        throw invalid_parameter("assemble_poisson: " + std::to_string(n) +
                                " unknowns do not fit the index type (max " +
                                std::to_string(std::numeric_limits<Index>::max()) + ")");
    sys.particle_of_unknown.resize(n);
    for (std::size_t p = 0, k = 0; p < np; ++p)
        if (!particles.is_boundary(p)) {
            sys.unknown_of_particle[p] = static_cast<Index>(k);
            sys.particle_of_unknown[k++] = p;
        }

    // Scene data: f at free particles, g at boundary particles.
    if (prm.row_begin > prm.row_end)
        throw invalid_parameter("assemble_poisson: row_begin = " + std::to_string(prm.row_begin) + " > row_end = " +
                                std::to_string(prm.row_end) + ", expected row_begin <= row_end");
    const std::size_t row_begin = std::min(prm.row_begin, n), row_end = std::min(prm.row_end, n);
    auto assembled = [&](std::int64_t k) {
        return static_cast<std::size_t>(k) >= row_begin && static_cast<std::size_t>(k) < row_end;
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
    const conductivity_field<Scalar, particle_set<Scalar, Dim>, decltype(conductivity_of_point)> field{
        conductivity, particles, conductivity_of_point};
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

    stopwatch clock;
    const cell_list<Scalar, Dim> cells(particles.coordinates(), laplacian.support_radius());
    // The query's callback takes (j, dx, dy, r2) in 2D and (j, dx, dy, dz, r2) in 3D; these
    // adapters give the loops below one signature, (j, r2) and (j, neighbour with r = r2).
    auto visit = [&cells, &particles](std::size_t i, auto&& f) {
        if constexpr (Dim == 2)
            cells.for_each_neighbour(particles.point(i), [&](std::size_t j, Scalar dx, Scalar dy, Scalar r2) {
                f(neighbour<Scalar, Dim>{j, dx, dy, r2});
            });
        else
            cells.for_each_neighbour(particles.point(i), [&](std::size_t j, Scalar dx, Scalar dy, Scalar dz, Scalar r2) {
                f(neighbour<Scalar, Dim>{j, dx, dy, dz, r2});
            });
    };
    const Scalar min_r = static_cast<Scalar>(prm.coincidence_factor) * particles.spacing();
    const auto n_i = static_cast<std::int64_t>(n);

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
            if (!particles.is_boundary(j)) ++free_nb;
        });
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
#pragma omp parallel
    {
        std::vector<neighbour<Scalar, Dim>> nb;
        std::vector<Scalar> c;
        std::vector<std::pair<Index, Scalar>> entries;
#pragma omp for schedule(static)
        for (std::int64_t k = 0; k < n_i; ++k) {
            if (!assembled(k)) { // the identity row of an unknown this call does not assemble
                const std::int64_t pos = row_ptr[k];
                col[pos] = static_cast<Index>(k);
                val[pos] = Scalar(1);
                diag[k] = pos;
                sys.rhs[k] = Scalar(0);
                continue;
            }
            const std::size_t i = sys.particle_of_unknown[k];
            nb.clear();
            visit(i, [&](neighbour<Scalar, Dim> q) {
                if (q.j == i) return;
                q.r = math::sqrt(q.r);
                nb.push_back(q);
            });
            c.resize(nb.size());
            try {
                if constexpr (scene::has_conductivity_member<Scene, Scalar, Dim>) {
                    if (conductive) laplacian.conductive_row_weights(i, nb, field, c);
                    else laplacian.row_weights(i, nb, c);
                } else {
                    laplacian.row_weights(i, nb, c);
                }
            } catch (const error& e) { // no exception may leave an OpenMP region
                failure.record(static_cast<std::int64_t>(i), 1, e.what());
                continue;
            }
            entries.clear();
            Scalar diagonal = Scalar(0), boundary_term = Scalar(0);
            for (std::size_t m = 0; m < nb.size(); ++m) {
                diagonal += c[m];
                const Index u = sys.unknown_of_particle[nb[m].j];
                if (u < 0) boundary_term += c[m] * sys.boundary_values[nb[m].j];
                else entries.emplace_back(u, -c[m]);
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
            std::int64_t pos = row_ptr[k];
            for (const auto& [cidx, v] : entries) {
                if (cidx == static_cast<Index>(k)) diag[k] = pos;
                col[pos] = cidx;
                val[pos] = v;
                ++pos;
            }
            sys.rhs[k] += boundary_term;
            if (!math::isfinite(diagonal) || !(diagonal > Scalar(0)) || !math::isfinite(boundary_term))
                failure.record(static_cast<std::int64_t>(i), 1,
                               "assemble_poisson: diagonal of particle " + std::to_string(i) + " is " +
                                   to_text(diagonal) + ", expected a positive finite value");
        }
    }
    failure.rethrow();
    sys.weight_seconds = clock.seconds();
    sys.matrix = sparse::csr_matrix<Scalar, Index>::from_trusted(static_cast<Index>(n), static_cast<Index>(n),
                                                                  std::move(row_ptr), std::move(col), std::move(val),
                                                                  std::move(diag));
    return sys;
}

} // namespace sphaml::sph
