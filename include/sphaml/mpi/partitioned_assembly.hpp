#pragma once
/// \file
/// A user's particle layout spread over the ranks along a space-filling curve, the halo each
/// rank's rows need fetched from the ranks that own it, and each rank's rows of the serial
/// system assembled from its particles alone.

#include <mpi.h>

#include <algorithm>
#include <array>
#include <climits>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "../core/error.hpp"
#include "../core/stopwatch.hpp"
#include "../sph/cell_list.hpp"
#include "../sph/linear_system.hpp"
#include "../sph/particle_set.hpp"
#include "../sph/poisson_assembly.hpp"
#include "collective.hpp"
#include "space_filling_curve.hpp"

namespace sphaml::mpi {

/// One rank's part of the system assemble_poisson builds on a whole user layout.
///
/// The layout is the particles of every rank's input, each known by its original index (its
/// place in the whole layout). A rank owns the particles of a stretch of a Morton curve through
/// cells of side ρ (the support radius), balanced by free particles (unknowns), and holds
/// besides them the halo: every other rank's particle in a cell next to one of its own. Its
/// local set keeps owned and halo particles in increasing original index, the order of the
/// serial layout, so each owned row meets its neighbours in the serial order and gets the serial
/// weights to the last bit. Unknowns are numbered rank after rank, in original-index order
/// within a rank: rank r's rows are first_row() … first_row() + owned_rows() − 1.
template <class Scalar = double, int Dim = 2, class Index = std::int32_t>
struct partitioned_system {
    /// This rank's owned and halo particles, in increasing original index.
    sph::particle_set<Scalar, Dim> particles;
    /// Each local particle's index in the whole layout.
    std::vector<std::int64_t> original_index;
    /// 1 for a particle this rank owns, 0 for a halo particle.
    std::vector<std::uint8_t> owned;
    /// assemble_poisson on `particles` with only the owned rows assembled (halo unknowns are
    /// columns only, with identity rows).
    sph::linear_system<Scalar, Index> local;
    /// Each local unknown's global number.
    std::vector<std::int64_t> global_unknown;
    /// The local unknowns of this rank's rows, in global row order.
    std::vector<Index> owned_unknowns;
    /// This rank's first global row, and the rows of all ranks.
    ///@{
    std::int64_t first_global_row = 0, all_rows = 0;
    ///@}
    /// Particles owned and held as halo on this rank; particles this rank sent away in the
    /// partition and as halo; ranks it sent halo particles to.
    ///@{
    std::int64_t owned_particles = 0, halo_particles = 0, migrated_particles = 0, halo_sent = 0;
    int halo_ranks = 0;
    ///@}
    /// Wall-clock seconds of the partition (curve, histogram, migration) and of the halo exchange.
    ///@{
    double partition_seconds = 0.0, halo_seconds = 0.0;
    ///@}

    /// The rows of a distributed part, as hypre_system and the distributed error read them.
    ///@{
    std::int64_t first_row() const { return first_global_row; }
    std::int64_t owned_rows() const { return static_cast<std::int64_t>(owned_unknowns.size()); }
    std::int64_t global_rows() const { return all_rows; }
    Index owned_unknown(std::int64_t r) const { return owned_unknowns[static_cast<std::size_t>(r)]; }
    ///@}
    /// Global unknown number of local unknown u.
    std::int64_t global_index(Index u) const { return global_unknown[static_cast<std::size_t>(u)]; }
};

namespace detail {

/// A particle on its way to another rank.
template <class Scalar, int Dim>
struct particle_record {
    std::array<Scalar, Dim> x;
    std::int64_t id;      // original index
    std::int64_t unknown; // global unknown number; −1 for a boundary particle or before numbering
    std::uint8_t flags;   // particle_set's boundary and sensor bits
};

/// Sends out[r] to rank r and returns what every rank sent here, in rank order (collective).
/// \throws invalid_parameter on every rank when any rank's message would exceed MPI's int count
template <class T>
std::vector<T> exchange_records(MPI_Comm comm, const std::vector<std::vector<T>>& out)
{
    static_assert(std::is_trivially_copyable_v<T>);
    int ranks = 0;
    MPI_Comm_size(comm, &ranks);
    std::int64_t largest = 0, mine = 0;
    for (const auto& o : out) mine += static_cast<std::int64_t>(o.size() * sizeof(T));
    MPI_Allreduce(&mine, &largest, 1, MPI_INT64_T, MPI_MAX, comm);
    if (largest > INT_MAX)
        throw invalid_parameter("exchange_records: a rank sends " + std::to_string(largest) +
                                " bytes at once, over MPI's int count; use more ranks");
    std::vector<int> send(static_cast<std::size_t>(ranks)), recv(send.size()), sdisp(send.size()), rdisp(send.size());
    std::vector<T> buffer;
    buffer.reserve(static_cast<std::size_t>(mine) / sizeof(T));
    for (std::size_t r = 0; r < send.size(); ++r) {
        sdisp[r] = static_cast<int>(buffer.size() * sizeof(T));
        send[r] = static_cast<int>(out[r].size() * sizeof(T));
        buffer.insert(buffer.end(), out[r].begin(), out[r].end());
    }
    MPI_Alltoall(send.data(), 1, MPI_INT, recv.data(), 1, MPI_INT, comm);
    std::int64_t total = 0, most = 0;
    for (auto c : recv) total += c;
    MPI_Allreduce(&total, &most, 1, MPI_INT64_T, MPI_MAX, comm);
    if (most > INT_MAX)
        throw invalid_parameter("exchange_records: a rank receives " + std::to_string(most) +
                                " bytes at once, over MPI's int count; use more ranks");
    total = 0;
    for (std::size_t r = 0; r < recv.size(); ++r) rdisp[r] = static_cast<int>(total), total += recv[r];
    std::vector<T> in(static_cast<std::size_t>(total) / sizeof(T));
    MPI_Alltoallv(buffer.data(), send.data(), sdisp.data(), MPI_BYTE, in.data(), recv.data(), rdisp.data(), MPI_BYTE,
                  comm);
    return in;
}

/// Every cell of the 3^Dim block around c that lies in the grid, passed to f.
template <int Dim, class F>
void for_each_adjacent_cell(const curve_grid<Dim>& g, const std::type_identity_t<std::array<std::int64_t, Dim>>& c,
                            F&& f)
{
    std::array<std::int64_t, Dim> d{};
    d.fill(-1);
    for (;;) {
        std::array<std::int64_t, Dim> n{};
        bool inside = true;
        for (std::size_t a = 0; a < Dim; ++a) {
            n[a] = c[a] + d[a];
            inside = inside && n[a] >= 0 && n[a] < g.cells[a];
        }
        if (inside) f(n);
        std::size_t a = 0;
        while (a < Dim && d[a] == 1) d[a++] = -1;
        if (a == Dim) return;
        ++d[a];
    }
}

/// Every id in [0, total) and none given twice over all ranks, checked by sending each id to
/// the rank of its stretch of [0, total) (collective).
/// \throws invalid_parameter or invalid_particles on every rank, naming the first bad id
inline void require_unique_ids(MPI_Comm comm, const std::vector<std::int64_t>& ids, std::int64_t total)
{
    int ranks = 1;
    MPI_Comm_size(comm, &ranks);
    collectively(comm, [&] {
        for (std::size_t i = 0; i < ids.size(); ++i)
            if (ids[i] < 0 || ids[i] >= total)
                throw invalid_parameter("assemble_partitioned: id of particle " + std::to_string(i) + " is " +
                                        std::to_string(ids[i]) + ", expected 0 <= id < " + std::to_string(total) +
                                        " (the layout's particle count)");
    });
    std::vector<std::vector<std::int64_t>> out(static_cast<std::size_t>(ranks));
    for (auto id : ids) out[static_cast<std::size_t>((id * ranks) / total)].push_back(id); // id·ranks < 2^63 for any layout that fits
    std::vector<std::int64_t> in = exchange_records(comm, out);
    std::sort(in.begin(), in.end());
    collectively(comm, [&] {
        const auto at = std::adjacent_find(in.begin(), in.end());
        if (at != in.end())
            throw invalid_particles("assemble_partitioned: id " + std::to_string(*at) +
                                    " is given to two particles, expected unique ids");
    });
}

} // namespace detail

/// Spreads the layout given by every rank's `mine` over the ranks of `comm` and assembles this
/// rank's rows of the scene with `laplacian` (collective: call it on every rank).
/// \param comm  the ranks that share the layout
/// \param mine  this rank's share of the layout: any particles, in any number (none is allowed)
/// \param ids   their original indices, 0 … N − 1 over all ranks' N particles, each once; empty
///              (on every rank): the ranks' shares laid end to end in rank order (rank 0's first)
/// \param scene      the scene, as assemble_poisson takes it (Dirichlet walls only)
/// \param laplacian  the operator, as assemble_poisson takes it
/// \param assembly   assemble_poisson's parameters; row_mask is set here, and cell_side to the
///                   whole layout's unless given
/// \throws invalid_parameter, on every rank, when ids has the wrong size or an entry outside
/// [0, particles of the layout), the ranks' spacings differ, or the layout has no free particle
/// \throws invalid_particles, on every rank, for an id given twice and for what assemble_poisson
/// refuses (coincident particles, an empty neighbourhood, ...)
template <class Scalar, int Dim, class Index = std::int32_t, class Scene, class Laplacian>
partitioned_system<Scalar, Dim, Index> assemble_partitioned(MPI_Comm comm, const sph::particle_set<Scalar, Dim>& mine,
                                                            const std::vector<std::int64_t>& ids, const Scene& scene,
                                                            Laplacian laplacian, sph::assembly_params assembly = {})
{
    // A Neumann wall adds wall particles to the unknowns and mirrors them across the unit box.
    static_assert(!scene::has_neumann_walls<Scene, Scalar, static_cast<std::size_t>(Dim)>,
                  "assemble_partitioned: scenes with Neumann walls are assembled on one process only");
    using record = detail::particle_record<Scalar, Dim>;
    int rank = 0, ranks = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &ranks);
    const std::size_t n_mine = mine.size();
    collectively(comm, [&] {
        if (mine.has_volumes() || mine.has_smoothing_lengths())
            throw invalid_parameter("assemble_partitioned: the particles carry their own volumes or smoothing lengths, "
                                    "which are not carried to the ranks' halos; assemble such a layout on one process");
        if (!ids.empty() && ids.size() != n_mine)
            throw invalid_parameter("assemble_partitioned: " + std::to_string(ids.size()) + " ids for " +
                                    std::to_string(n_mine) + " particles, expected one per particle or none");
    });

    partitioned_system<Scalar, Dim, Index> s;
    stopwatch clock;
    // The whole layout's extent, spacing and unknowns.
    std::array<double, 2 * Dim + 2> lo{}, hi{}; // box, then spacing, then −(free particles) (for MPI_MIN)
    lo.fill(std::numeric_limits<double>::infinity());
    hi.fill(-std::numeric_limits<double>::infinity());
    std::int64_t free_mine = 0;
    for (std::size_t i = 0; i < n_mine; ++i) {
        const auto p = mine.point(i);
        for (std::size_t a = 0; a < Dim; ++a) lo[a] = std::min(lo[a], double(p[a])), hi[a] = std::max(hi[a], double(p[a]));
        free_mine += mine.is_boundary(i) ? 0 : 1;
    }
    if (n_mine > 0) lo[Dim] = hi[Dim] = static_cast<double>(mine.spacing());
    std::array<double, 2 * Dim + 2> glo{}, ghi{};
    MPI_Allreduce(lo.data(), glo.data(), Dim + 1, MPI_DOUBLE, MPI_MIN, comm);
    MPI_Allreduce(hi.data(), ghi.data(), Dim + 1, MPI_DOUBLE, MPI_MAX, comm);
    std::int64_t counts[2] = {static_cast<std::int64_t>(n_mine), free_mine}, total[2] = {0, 0};
    MPI_Allreduce(counts, total, 2, MPI_INT64_T, MPI_SUM, comm);
    if (total[1] == 0)
        throw invalid_parameter("assemble_partitioned: the layout has " + std::to_string(total[0]) +
                                " particles and no free one, expected at least one unknown");
    if (glo[Dim] != ghi[Dim])
        throw invalid_parameter("assemble_partitioned: the ranks' spacings differ (" + to_text(glo[Dim]) + " to " +
                                to_text(ghi[Dim]) + "), expected one spacing for the whole layout");
    const std::int64_t first_id = exclusive_sum(comm, counts[0]);
    int given = ids.empty() ? 0 : 1, any_given = 0;
    MPI_Allreduce(&given, &any_given, 1, MPI_INT, MPI_MAX, comm);
    if (any_given) {
        collectively(comm, [&] { // ids from some ranks and not others would collide with the default ones
            if (ids.size() != n_mine)
                throw invalid_parameter("assemble_partitioned: no ids for " + std::to_string(n_mine) +
                                        " particles while other ranks give theirs, expected ids on every rank or none");
        });
        detail::require_unique_ids(comm, ids, total[0]);
    }

    const auto spacing = static_cast<Scalar>(glo[Dim]);
    laplacian.prepare(spacing);
    // The whole layout's cell side for the neighbour search, so that every rank bins its
    // particles, and visits their neighbours, as the serial assembly does.
    if (!(assembly.cell_side > 0.0)) {
        std::array<Scalar, Dim> lo_s{}, hi_s{};
        for (std::size_t a = 0; a < Dim; ++a) lo_s[a] = static_cast<Scalar>(glo[a]), hi_s[a] = static_cast<Scalar>(ghi[a]);
        assembly.cell_side = static_cast<double>(sph::cell_list<Scalar, Dim>::automatic_cell_side(
            lo_s, hi_s, static_cast<std::size_t>(total[0]), laplacian.support_radius()));
    }
    std::array<double, Dim> box_lo{}, box_hi{};
    for (std::size_t a = 0; a < Dim; ++a) box_lo[a] = glo[a], box_hi[a] = ghi[a];
    // Cells a hair wider than ρ: a neighbour closer than ρ is then in an adjacent cell even when
    // the cell coordinates round differently from the distance.
    const auto grid = make_curve_grid<Dim>(box_lo, box_hi, static_cast<double>(laplacian.support_radius()) * (1 + 1e-9), ranks);
    auto cell_of = [&grid](const std::array<Scalar, Dim>& p) {
        std::array<double, Dim> x{};
        for (std::size_t a = 0; a < Dim; ++a) x[a] = static_cast<double>(p[a]);
        return grid.cell_of(x);
    };

    // The curve cut by unknowns: every rank counts its free particles per bin.
    std::vector<std::int64_t> histogram(grid.bins(), 0);
    std::vector<std::size_t> bin_of(n_mine);
    for (std::size_t i = 0; i < n_mine; ++i) {
        bin_of[i] = grid.bin(grid.key(cell_of(mine.point(i))));
        histogram[bin_of[i]] += mine.is_boundary(i) ? 0 : 1;
    }
    MPI_Allreduce(MPI_IN_PLACE, histogram.data(), static_cast<int>(histogram.size()), MPI_INT64_T, MPI_SUM, comm);
    const std::vector<std::size_t> first_bin = split_curve(histogram, ranks);

    // Each particle to the rank that owns its bin.
    std::vector<std::vector<record>> out(static_cast<std::size_t>(ranks));
    for (std::size_t i = 0; i < n_mine; ++i) {
        const int to = owner_of_bin(first_bin, bin_of[i]);
        record r{mine.point(i), ids.empty() ? first_id + static_cast<std::int64_t>(i) : ids[i], -1,
                 static_cast<std::uint8_t>((mine.is_boundary(i) ? sph::particle_set<Scalar, Dim>::boundary_bit : 0) |
                                           (mine.is_sensor(i) ? sph::particle_set<Scalar, Dim>::sensor_bit : 0))};
        s.migrated_particles += to != rank ? 1 : 0;
        out[static_cast<std::size_t>(to)].push_back(r);
    }
    std::vector<record> owned = detail::exchange_records(comm, out);
    auto by_id = [](const record& a, const record& b) { return a.id < b.id; };
    std::sort(owned.begin(), owned.end(), by_id);

    // Unknowns numbered rank after rank, in original-index order within a rank.
    std::int64_t free_owned = 0;
    for (const auto& r : owned) free_owned += (r.flags & sph::particle_set<Scalar, Dim>::boundary_bit) ? 0 : 1;
    s.first_global_row = exclusive_sum(comm, free_owned);
    s.all_rows = total[1];
    for (std::int64_t next = s.first_global_row; auto& r : owned)
        if (!(r.flags & sph::particle_set<Scalar, Dim>::boundary_bit)) r.unknown = next++;
    s.partition_seconds = clock.seconds();

    // The halo: each owned particle goes to the owners of the cells around its own, the only
    // ranks with a particle closer to it than ρ.
    clock.restart();
    for (auto& o : out) o.clear();
    std::vector<int> sent_to;
    for (const auto& r : owned) {
        sent_to.clear();
        detail::for_each_adjacent_cell(grid, cell_of(r.x), [&](const std::array<std::int64_t, Dim>& c) {
            const int to = owner_of_bin(first_bin, grid.bin(grid.key(c)));
            if (to == rank || std::find(sent_to.begin(), sent_to.end(), to) != sent_to.end()) return;
            sent_to.push_back(to);
            out[static_cast<std::size_t>(to)].push_back(r);
        });
    }
    for (const auto& o : out) {
        s.halo_sent += static_cast<std::int64_t>(o.size());
        s.halo_ranks += o.empty() ? 0 : 1;
    }
    std::vector<record> halo = detail::exchange_records(comm, out);
    std::sort(halo.begin(), halo.end(), by_id);
    s.halo_seconds = clock.seconds();
    s.owned_particles = static_cast<std::int64_t>(owned.size());
    s.halo_particles = static_cast<std::int64_t>(halo.size());

    // Owned and halo merged in original-index order.
    const std::size_t n = owned.size() + halo.size();
    typename sph::particle_set<Scalar, Dim>::coordinates_type x;
    for (auto& axis : x) axis.reserve(n);
    std::vector<bool> boundary, sensor;
    boundary.reserve(n);
    sensor.reserve(n);
    s.original_index.reserve(n);
    s.owned.reserve(n);
    std::vector<std::int64_t> unknown_of_particle;
    unknown_of_particle.reserve(n);
    for (std::size_t i = 0, j = 0; i < owned.size() || j < halo.size();) {
        const bool take_owned = j == halo.size() || (i < owned.size() && owned[i].id < halo[j].id);
        const record& r = take_owned ? owned[i++] : halo[j++];
        for (std::size_t a = 0; a < Dim; ++a) x[a].push_back(r.x[a]);
        boundary.push_back((r.flags & sph::particle_set<Scalar, Dim>::boundary_bit) != 0);
        sensor.push_back((r.flags & sph::particle_set<Scalar, Dim>::sensor_bit) != 0);
        s.original_index.push_back(r.id);
        s.owned.push_back(take_owned ? 1 : 0);
        unknown_of_particle.push_back(r.unknown);
    }
    collectively(comm, [&] {
        s.particles = sph::particle_set<Scalar, Dim>(std::move(x), std::move(boundary), spacing, std::move(sensor));
        assembly.row_mask.clear();
        for (std::size_t p = 0; p < n; ++p)
            if (!s.particles.is_boundary(p)) assembly.row_mask.push_back(s.owned[p]);
        s.local = sph::assemble_poisson<Index>(s.particles, scene, laplacian, assembly);
    });
    const auto unknowns = static_cast<std::size_t>(s.local.unknowns());
    s.global_unknown.resize(unknowns);
    for (std::size_t k = 0; k < unknowns; ++k) {
        const std::size_t p = s.local.particle_of_unknown[k];
        s.global_unknown[k] = unknown_of_particle[p];
        if (s.owned[p]) s.owned_unknowns.push_back(static_cast<Index>(k));
    }
    return s;
}

} // namespace sphaml::mpi
