#pragma once
/// \file
/// The assembly's last steps: count the rows (pass 1: row lengths, coincident and isolated
/// particles), fill them (pass 2: weights, sorted columns, the diagonal index AD of
/// Algorithm 1, boundary terms into b), and refuse a singular layout by name.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "../core/error.hpp"
#include "../core/prefault.hpp"
#include "../core/scalar.hpp"
#include "assembly_params.hpp"
#include "conductivity.hpp"
#include "dirichlet_reach.hpp"
#include "linear_system.hpp"
#include "particle_set.hpp"
#include "point.hpp"
#include "scene_concept.hpp"
#include "unknown_numbering.hpp"
#include "wall_ghosts.hpp"

namespace sphaml::sph::detail {

/// What the row passes read: the particles, the scene and its samples, the prepared Laplacian,
/// the neighbour search and the wall mirrors, the numbering, and the system being built.
template <class Scalar, int Dim, class Index, class Scene, class Laplacian, class Search, class Ghosts, class Samples>
struct row_context {
    const particle_set<Scalar, Dim>& particles; ///< the particles
    const Scene& scene;                         ///< the scene
    const Laplacian& laplacian;                 ///< the prepared Laplacian
    const Search& search;                       ///< the pairs of a row
    const Ghosts& ghosts;                       ///< the mirrors across Neumann walls
    const Samples& samples;                     ///< the scene at the particles
    const wall_conditions& walls;               ///< the Neumann particles
    const assembled_rows& rows;                 ///< the rows this call assembles
    linear_system<Scalar, Index>& sys;          ///< numbering and right-hand side so far
    Scalar min_distance;                        ///< closer pairs are coincident particles
};

/// The row context from its pieces (the template arguments deduced).
template <class Scalar, int Dim, class Index, class Scene, class Laplacian, class Search, class Ghosts, class Samples>
row_context<Scalar, Dim, Index, Scene, Laplacian, Search, Ghosts, Samples>
make_row_context(const particle_set<Scalar, Dim>& particles, const Scene& scene, const Laplacian& laplacian,
                 const Search& search, const Ghosts& ghosts, const Samples& samples, const wall_conditions& walls,
                 const assembled_rows& rows, linear_system<Scalar, Index>& sys, Scalar min_distance)
{
    return {particles, scene, laplacian, search, ghosts, samples, walls, rows, sys, min_distance};
}

/// Pass 1: the CSR row pointer (free neighbours + the diagonal; the identity row where a row
/// is not assembled), with the coincidence and isolation checks.
/// \throws invalid_particles for coincident particles or a particle with no neighbour
template <class Context>
std::vector<std::int64_t> count_rows(const Context& c)
{
    using Scalar = typename std::decay_t<decltype(c.particles)>::scalar_type;
    constexpr int Dim = std::decay_t<decltype(c.particles)>::dimension;
    const auto& sys = c.sys;
    const std::size_t n = sys.particle_of_unknown.size();
    const auto n_i = static_cast<std::int64_t>(n);
    first_failure failure;
    auto row_ptr = sphaml::detail::prefaulted_vector<std::int64_t>(n + 1);
#pragma omp parallel for schedule(static)
    for (std::int64_t k = 0; k < n_i; ++k) {
        if (!c.rows(k)) {
            row_ptr[k + 1] = 1;
            continue;
        }
        const std::size_t i = sys.particle_of_unknown[k];
        std::int64_t free_nb = 0, all_nb = 0;
        std::vector<std::decay_t<decltype(sys.unknown_of_particle[0])>> columns; // rows with mirrors: columns may repeat
        c.search.for_each(i, [&](const neighbour<Scalar, Dim>& q) {
            const std::size_t j = q.j;
            const Scalar r2 = q.r;
            if (j == i) return;
            if (r2 < c.min_distance * c.min_distance)
                failure.record(static_cast<std::int64_t>(i), 1,
                               "assemble_poisson: particles " + std::to_string(i) + " and " + std::to_string(j) +
                                   " are " + to_text(math::sqrt(r2)) + " apart, expected at least " +
                                   to_text(c.min_distance) + " (coincident particles)");
            ++all_nb;
            if (c.rows.is_column(sys.unknown_of_particle[j])) {
                ++free_nb;
                if (c.ghosts.active()) columns.push_back(sys.unknown_of_particle[j]);
            }
        });
        if (c.ghosts.active()) {
            bool ghosts = false;
            c.ghosts.for_each(i, [&](const neighbour<Scalar, Dim>& q, Scalar) {
                ghosts = true;
                if (q.j != i && c.rows.is_column(sys.unknown_of_particle[q.j]))
                    columns.push_back(sys.unknown_of_particle[q.j]);
            });
            if (ghosts) {
                std::sort(columns.begin(), columns.end());
                free_nb = static_cast<std::int64_t>(std::unique(columns.begin(), columns.end()) - columns.begin());
            }
        }
        if (all_nb == 0)
            failure.record(static_cast<std::int64_t>(i), 1,
                           "assemble_poisson: particle " + std::to_string(i) + " at " +
                               point_text(c.particles.point(i)) + " has no neighbour within " +
                               to_text(c.search.cells().radius()) + ", expected at least one (isolated particle)");
        row_ptr[k + 1] = free_nb + 1;
    }
    failure.rethrow();
    for (std::size_t k = 0; k < n; ++k) row_ptr[k + 1] += row_ptr[k];
    return row_ptr;
}

/// What pass 2 gives: the CSR columns, values and diagonal index, which rows couple to a fixed
/// value, how many couple across a conductivity jump, and the first bad row.
template <class Scalar, class Index>
struct filled_rows {
    std::vector<Index> col;             ///< column of each entry
    std::vector<Scalar> val;            ///< value of each entry
    std::vector<std::int64_t> diag;     ///< position of each row's diagonal (AD)
    std::vector<std::uint8_t> anchored; ///< the row couples to a fixed value
    std::int64_t jump_rows = 0;         ///< rows across a conductivity jump
    first_failure failure;              ///< the first row whose weights failed
};

/// The Laplacian's conductivity treatment (the harmonic mean for one without the parameter).
template <class Laplacian>
conductivity_treatment treatment_of(const Laplacian& laplacian)
{
    if constexpr (requires { laplacian.parameters().conductivity; }) return laplacian.parameters().conductivity;
    else return conductivity_treatment::harmonic_mean;
}

/// The warning for rows that couple across a conductivity jump.
template <class Laplacian>
std::string jump_warning(std::int64_t jump_rows, const Laplacian& laplacian)
{
    const conductivity_treatment treatment = treatment_of(laplacian);
    return std::to_string(jump_rows) + " rows couple across a conductivity jump (" + to_string(treatment) +
           " treatment): first order there for a field that varies along the interface" +
           (treatment == conductivity_treatment::interface_series
                ? " (second order only where the flux is normal to a planar interface)"
                : "") +
           "; measured orders in docs/verification.md";
}

/// Whether the Laplacian gives wall rows of its own (least squares) rather than mirrors.
template <class Laplacian, class Scalar, int Dim>
inline constexpr bool has_wall_rows = requires(const Laplacian& l, const std::vector<neighbour<Scalar, Dim>>& q,
                                               const point<Scalar, Dim>& v, std::vector<Scalar>& c) {
    l.neumann_row_weights(std::size_t{0}, q, v, c).flux;
};

/// Multiplies the entries begin … end − 1 and the right-hand side by s.
template <class Scalar>
void scale_row(std::vector<Scalar>& val, Scalar& rhs, std::int64_t begin, std::int64_t end, Scalar s)
{
    for (std::int64_t q = begin; q < end; ++q) val[q] *= s;
    rhs *= s;
}

/// What row_weights returns besides the weights.
template <class Scalar>
struct row_terms {
    Scalar wall_rhs = Scalar(0);    ///< a wall row's right-hand side: flux g_N + source f_i
    Scalar correction = Scalar(0);  ///< Σ_j c_ij (ψ_j − ψ_i) = f_i + correction
    Scalar wall_source = Scalar(0); ///< a wall row's factor of f_i (through which ∂ψ/∂t enters it)
};

/// The weights c_ij of row i (its wall row at a Neumann particle of an operator that has them)
/// into c, and the row's other terms.
template <class Context, class Neighbours, class Weights>
row_terms<typename Weights::value_type> row_weights(const Context& c, std::size_t i, const Neighbours& nb, Weights& w,
                                                    bool constraint_row)
{
    using Scalar = typename Weights::value_type;
    using Scene = std::decay_t<decltype(c.scene)>;
    using Laplacian = std::decay_t<decltype(c.laplacian)>;
    constexpr int Dim = std::decay_t<decltype(c.particles)>::dimension;
    const auto field = c.samples.field();
    constexpr bool conductive_member = scene::has_conductivity_member<Scene, Scalar, Dim>;
    static_assert(!conductive_member ||
                      requires(const Laplacian& l, const Neighbours& q, const decltype(field)& f, Weights& out) {
                          l.conductive_row_weights(std::size_t{0}, q, f, out);
                      },
                  "assemble_poisson: the scene has a conductivity but the Laplacian has no conductive_row_weights");
    Scalar neumann_source = Scalar(0), correction = Scalar(0);
    if constexpr (has_wall_rows<Laplacian, Scalar, Dim>) {
        if (constraint_row) {
            // A conductive scene's wall rows see its equation: the operator needs their conductive form.
            constexpr bool conductive_walls =
                requires(const Laplacian& l, const Neighbours& q, const point<Scalar, Dim>& v,
                         const decltype(field)& f, Weights& out) {
                    l.conductive_neumann_row_weights(std::size_t{0}, q, v, f, out).flux;
                };
            static_assert(!conductive_member || conductive_walls,
                          "assemble_poisson: the scene has a conductivity and Neumann walls, but the Laplacian's wall "
                          "rows have no conductive form (conductive_neumann_row_weights)");
            const auto x = c.particles.point(i);
            const auto nrm = outward_normal(c.particles, i);
            const Scalar g = c.samples.normal_flux(x, nrm);
            if (!math::isfinite(g))
                throw invalid_particles("assemble_poisson: Neumann value at particle " + std::to_string(i) + " " +
                                        point_text(x) + " is " + to_text(g) + ", expected a finite value");
            neumann_row_of<Laplacian> row;
            if constexpr (conductive_walls)
                row = c.samples.conductive ? c.laplacian.conductive_neumann_row_weights(i, nb, nrm, field, w)
                                           : c.laplacian.neumann_row_weights(i, nb, nrm, w);
            else row = c.laplacian.neumann_row_weights(i, nb, nrm, w);
            return {row.flux * g + row.source * scene::source_at(c.scene, x), row.correction, row.source};
        }
    }
    if constexpr (conductive_member) {
        if (c.samples.conductive) {
            using returned = decltype(c.laplacian.conductive_row_weights(i, nb, field, w));
            if constexpr (std::is_void_v<returned>) c.laplacian.conductive_row_weights(i, nb, field, w);
            else correction = c.laplacian.conductive_row_weights(i, nb, field, w);
            return {neumann_source, correction, Scalar(0)};
        }
    }
    c.laplacian.row_weights(i, nb, w);
    return {neumann_source, correction, Scalar(0)};
}

/// Pass 2: every row's weights into sorted columns with the diagonal index; boundary values
/// (and the mirrors' 2 d_j g_N) into b. A row that fails records itself; the caller refuses.
template <class Context>
auto fill_rows(const Context& c, const std::vector<std::int64_t>& row_ptr)
{
    using Scalar = typename std::decay_t<decltype(c.particles)>::scalar_type;
    using Index = std::decay_t<decltype(c.sys.unknown_of_particle[0])>;
    using Laplacian = std::decay_t<decltype(c.laplacian)>;
    constexpr int Dim = std::decay_t<decltype(c.particles)>::dimension;
    auto& sys = c.sys;
    const std::size_t n = sys.particle_of_unknown.size();
    const auto n_i = static_cast<std::int64_t>(n);
    filled_rows<Scalar, Index> out;
    out.col = sphaml::detail::prefaulted_vector<Index>(static_cast<std::size_t>(row_ptr[n]));
    out.val = sphaml::detail::prefaulted_vector<Scalar>(out.col.size());
    out.diag = sphaml::detail::prefaulted_vector<std::int64_t>(n);
    out.anchored.assign(n, 0);
    auto& col = out.col;
    auto& val = out.val;
    auto& diag = out.diag;
    auto& anchored = out.anchored;
    auto& failure = out.failure;
    sys.time_weight.assign(n, Scalar(0));
    const conductivity_treatment treatment = treatment_of(c.laplacian);
    // Rows that couple across a conductivity jump, whose order docs/verification.md measures.
    auto is_jump = [&](Scalar ki, Scalar kj) {
        if (treatment == conductivity_treatment::interface_fit) return false; // second order across it
        if (treatment == conductivity_treatment::interface_series) return ki != kj;
        return ki > Scalar(2) * kj || kj > Scalar(2) * ki;
    };
    std::int64_t jump_rows = 0;
#pragma omp parallel reduction(+ : jump_rows)
    {
        std::vector<neighbour<Scalar, Dim>> nb;
        std::vector<Scalar> w, ghost_value; // ghost_value: 2 d_j g_N of the mirrors after the real neighbours
        std::vector<std::pair<Index, Scalar>> entries;
#pragma omp for schedule(static)
        for (std::int64_t k = 0; k < n_i; ++k) {
            if (!c.rows(k)) { // the identity row of an unknown this call does not assemble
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
            c.search.for_each(i, [&](neighbour<Scalar, Dim> q) {
                if (q.j == i) return;
                q.r = math::sqrt(q.r);
                nb.push_back(q);
            });
            const std::size_t real = nb.size();
            ghost_value.clear();
            c.ghosts.for_each(i, [&](neighbour<Scalar, Dim> q, Scalar value) {
                q.r = math::sqrt(q.r);
                nb.push_back(q);
                ghost_value.push_back(value);
            });
            w.resize(nb.size());
            const bool constraint_row = has_wall_rows<Laplacian, Scalar, Dim> && c.walls.is_neumann(i);
            row_terms<Scalar> terms;
            try {
                terms = row_weights(c, i, nb, w, constraint_row);
            } catch (const error& e) { // no exception may leave an OpenMP region
                failure.record(static_cast<std::int64_t>(i), 1, e.what());
                continue;
            }
            const auto [neumann_source, row_correction, wall_source] = terms;
            if (c.samples.conductive)
                for (const auto& q : nb)
                    if (is_jump(c.samples.conductivity[i], c.samples.conductivity[q.j])) {
                        ++jump_rows;
                        break;
                    }
            entries.clear();
            Scalar diagonal = Scalar(0), boundary_term = Scalar(0);
            for (std::size_t m = 0; m < nb.size(); ++m) {
                if (m >= real) { // a mirror: ψ_j' = ψ_j + 2 d_j g_N
                    boundary_term += w[m] * ghost_value[m - real];
                    if (nb[m].j == i) continue; // i's own mirror: ψ_i' − ψ_i is known
                }
                diagonal += w[m];
                const Index u = sys.unknown_of_particle[nb[m].j];
                if (u < 0) boundary_term += w[m] * sys.boundary_values[nb[m].j];
                else if (c.rows.is_column(u)) entries.emplace_back(u, -w[m]);
                if (!c.rows.is_column(u)) anchored[k] = 1;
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
                std::size_t kept = 0;
                for (std::size_t m = 0; m < entries.size(); ++m) {
                    if (kept > 0 && entries[kept - 1].first == entries[m].first) entries[kept - 1].second += entries[m].second;
                    else entries[kept++] = entries[m];
                }
                entries.resize(kept);
            }
            std::int64_t pos = row_ptr[k];
            for (const auto& [cidx, v] : entries) {
                if (cidx == static_cast<Index>(k)) diag[k] = pos;
                col[pos] = cidx;
                val[pos] = v;
                ++pos;
            }
            if (constraint_row) sys.rhs[k] = neumann_source;
            else if (c.rows.time_dependent()) anchored[k] = 1; // the time term holds ψ_k
            sys.rhs[k] += boundary_term - row_correction;
            Scalar scale = Scalar(1);
            if (c.ghosts.active() && c.walls.is_neumann(i)) {
                // A particle on a Neumann wall is its own mirror, so its row sees each inner
                // neighbour twice (j and j' are equally far) where j's row sees it once: halving
                // its row (per wall it lies on) keeps A symmetric without changing ψ.
                const auto xi = c.particles.point(i);
                for (std::size_t a = 0; a < Dim; ++a)
                    if (xi[a] == Scalar(0) || xi[a] == Scalar(1)) scale /= Scalar(2);
                scale_row(val, sys.rhs[k], row_ptr[k], row_ptr[k + 1], scale);
            }
            if constexpr (requires { c.laplacian.row_scale(i); }) {
                // an operator that keeps −L symmetric by scaling rows (Brookshaw with volumes V_i)
                const Scalar s = c.laplacian.row_scale(i);
                if (s != Scalar(1)) scale_row(val, sys.rhs[k], row_ptr[k], row_ptr[k + 1], s);
                scale *= s;
            }
            // A wall row fits f_i = ∇·(k ∇ψ)_i too, where the time step's f_i holds ∂ψ_i/∂t with
            // the row's factor: Σ c (ψ_j − ψ_i) = −(flux g_N + wall_source f_i).
            sys.time_weight[k] = constraint_row ? -wall_source * scale : scale;
            if (!math::isfinite(diagonal) || !(diagonal > Scalar(0)) || !math::isfinite(boundary_term))
                failure.record(static_cast<std::int64_t>(i), 1,
                               "assemble_poisson: diagonal of particle " + std::to_string(i) + " is " +
                                   to_text(diagonal) + ", expected a positive finite value");
        }
    }
    out.jump_rows = jump_rows;
    return out;
}

/// A component of the unknowns that reaches no fixed value is singular: refused by name, also
/// where its rows failed another check first (a least-squares row without walls is often
/// one-sided, with a negative diagonal, which would hide the cause); then the first failure.
/// \throws invalid_particles for such a component, or the rows' first failure
template <class Context, class Scalar, class Index>
void refuse_bad_rows(const Context& c, const std::vector<std::int64_t>& row_ptr, const filled_rows<Scalar, Index>& filled)
{
    constexpr int Dim = std::decay_t<decltype(c.particles)>::dimension;
    const auto& sys = c.sys;
    const std::size_t n = sys.particle_of_unknown.size();
    auto refuse = [&](const std::optional<unanchored_component>& lost) {
        if (!lost || c.rows.time_dependent()) return;
        const std::size_t p = sys.particle_of_unknown[lost->first_unknown];
        throw invalid_particles(
            "assemble_poisson: " + std::to_string(lost->size) + " of the " + std::to_string(n) + " unknowns (" +
            std::to_string(lost->components) + (lost->components == 1 ? " component" : " components") +
            " in all) form a component that reaches no Dirichlet particle, particle " + std::to_string(p) + " at " +
            point_text(c.particles.point(p)) + " among them: psi + c solves it for every c. Give that part " +
            "of the layout a Dirichlet (boundary) particle" +
            (sys.mean_zero ? "; mean_zero() fixes the constant of the first component only"
                           : ", or, with Neumann data on every wall, a scene that asks mean_zero()"));
    };
    if (filled.failure.kind != 0) {
        std::vector<std::uint8_t> fixed(n, 0);
        for (std::size_t k = 0; k < n; ++k) fixed[k] = c.rows(static_cast<std::int64_t>(k)) ? 0 : 1;
        auto neighbours_of = [&](std::size_t k, auto&& link) {
            c.search.for_each(sys.particle_of_unknown[k], [&](const neighbour<Scalar, Dim>& q) {
                const Index u = sys.unknown_of_particle[q.j];
                if (c.rows.is_column(u)) link(static_cast<std::size_t>(u));
                else fixed[k] = 1;
            });
        };
        refuse(find_unanchored_component(n, neighbours_of, fixed));
    }
    filled.failure.rethrow();
    auto matrix_neighbours = [&](std::size_t k, auto&& link) {
        for (std::int64_t q = row_ptr[k]; q < row_ptr[k + 1]; ++q) link(static_cast<std::size_t>(filled.col[q]));
    };
    refuse(find_unanchored_component(n, matrix_neighbours, filled.anchored));
}

} // namespace sphaml::sph::detail
