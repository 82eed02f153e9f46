#pragma once
/// \file
/// Cell-list neighbour search in any dimension: O(N) build, O(1) candidates per query for
/// quasi-uniform particles. Neighbours are found by distance, never by lattice index.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "../core/error.hpp"
#include "../core/scalar.hpp"
#include "point.hpp"

namespace sphaml::sph {

/// Bins particles into square (cubic) cells of side radius / 2 and keeps their coordinates
/// in cell order; a query scans, row by row, the cells that meet the box of side 2·radius
/// around a point and reports the particles closer than radius. A row of cells along x is
/// one contiguous run of coordinates (no gather through an index), and half-radius cells
/// make the scanned area 6.25 r² instead of 9 r² for 3×3 cells of side r (in 3D 15.6 r³
/// instead of 27 r³). The visiting order (cells row by row, particles by index inside a
/// cell) depends only on the coordinates, so everything built from it is independent of
/// thread count.
/// \tparam Dim  the dimension (2 or 3 in sphaml's layouts; the search itself takes any)
template <class Scalar = double, int Dim = 2>
class cell_list {
    static_assert(Dim >= 1, "cell_list: dimension must be at least 1");

public:
    /// A query point: Dim coordinates.
    using point_type = point<Scalar, Dim>;

    /// From a particle set's coordinates() (one vector per axis).
    /// \param coordinates  one coordinate vector per axis (copied in cell order)
    /// \param radius       search radius (strict: pairs with r < radius)
    /// \param cell_side  0: automatic_cell_side(); positive: this side, for a part of a layout
    ///                   that must bin its particles as the whole layout does
    cell_list(const std::array<std::vector<Scalar>, Dim>& coordinates, Scalar radius, Scalar cell_side = Scalar(0))
        : cell_list(axes_of(coordinates), radius, cell_side)
    {
    }

    /// \throws invalid_parameter when radius is not positive and finite, cell_side is negative or
    /// not finite, or the axes differ in length
    cell_list(const std::array<const std::vector<Scalar>*, Dim>& axes, Scalar radius, Scalar cell_side = Scalar(0))
        : radius_(radius), radius2_(radius * radius)
    {
        if (!(cell_side >= Scalar(0)) || !math::isfinite(cell_side))
            throw invalid_parameter("cell_list: cell_side = " + to_text(cell_side) +
                                    ", expected 0 (automatic) or a positive finite value");
        if (!(radius > Scalar(0)) || !math::isfinite(radius))
            throw invalid_parameter("cell_list: radius = " + to_text(radius) + ", expected a positive finite value");
        const std::size_t n = axes[0]->size();
        for (int a = 1; a < Dim; ++a)
            if (axes[static_cast<std::size_t>(a)]->size() != n)
                throw invalid_parameter("cell_list: coordinate " + std::to_string(a) + " has " +
                                        std::to_string(axes[static_cast<std::size_t>(a)]->size()) +
                                        " entries, expected " + std::to_string(n));
        if (n == 0) return;
        point_type vmin{}, vmax{};
        for (std::size_t a = 0; a < Dim; ++a) {
            vmin[a] = *std::min_element(axes[a]->begin(), axes[a]->end());
            vmax[a] = *std::max_element(axes[a]->begin(), axes[a]->end());
        }
        // Cells are fixed in space (cell c of an axis is [c·side, (c+1)·side)), not anchored at
        // the layout's corner: a part of a layout (a rank's slab) bins its particles, and so
        // visits their neighbours, in the same order as the whole layout does.
        cell_ = cell_side > Scalar(0) ? cell_side : automatic_cell_side(vmin, vmax, n, radius);
        std::int64_t cells = 1;
        for (std::size_t a = 0; a < Dim; ++a) {
            base_[a] = absolute_cell(vmin[a]);
            count_[a] = absolute_cell(vmax[a]) - base_[a] + 1;
            cells *= count_[a];
        }

        // Counting sort of the particles into cells (stable: index order inside a cell).
        std::vector<std::int64_t> cell_of(n);
        start_.assign(static_cast<std::size_t>(cells + 1), 0);
        for (std::size_t i = 0; i < n; ++i) {
            std::array<std::int64_t, Dim> c;
            for (std::size_t a = 0; a < Dim; ++a) c[a] = cell_coord((*axes[a])[i], a);
            cell_of[i] = cell_index(c);
            ++start_[static_cast<std::size_t>(cell_of[i]) + 1];
        }
        for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
        members_.resize(n);
        for (auto& s : sorted_) s.resize(n);
        std::vector<std::int64_t> fill(start_.begin(), start_.end() - 1);
        for (std::size_t i = 0; i < n; ++i) {
            const auto k = static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of[i])]++);
            members_[k] = static_cast<std::int64_t>(i);
            for (std::size_t a = 0; a < Dim; ++a) sorted_[a][k] = (*axes[a])[i];
        }
    }

    /// The search radius.
    Scalar radius() const { return radius_; }

    /// The cell side a layout of n particles within [lo, hi] gets: radius / 2, doubled while
    /// the grid would have more than 4 n + 16 cells (sparse, spread-out layouts).
    static Scalar automatic_cell_side(const point_type& lo, const point_type& hi, std::size_t n, Scalar radius)
    {
        Scalar side = radius / Scalar(2);
        auto cells = [&] {
            double t = 1.0;
            for (std::size_t a = 0; a < Dim; ++a)
                t *= static_cast<double>(std::floor(static_cast<double>(hi[a] / side)) -
                                         std::floor(static_cast<double>(lo[a] / side)) + 1.0);
            return t;
        };
        while (cells() > 4.0 * static_cast<double>(n) + 16.0) side *= Scalar(2);
        return side;
    }

    /// Calls f(j, d, r2) for every particle j with r2 = |d|² < radius², where d = p − x_j (a
    /// point); the query point itself is included when it is a particle.
    template <class F>
    void for_each_neighbour(const point_type& p, F&& f) const
    {
        if (members_.empty()) return;
        // Rounding is monotone, so a particle with |x_j − p_a| < radius is never in a cell
        // below cell_coord(p_a − radius) (nor above that of p_a + radius).
        std::array<std::int64_t, Dim> lo, hi;
        for (std::size_t a = 0; a < Dim; ++a) {
            lo[a] = cell_coord(p[a] - radius_, a);
            hi[a] = cell_coord(p[a] + radius_, a);
        }
        // Every row of cells along x (axes 1 … Dim−1 fixed, the last slowest): one contiguous run.
        std::array<std::int64_t, Dim> first = lo;
        for (;;) {
            auto last = first;
            last[0] = hi[0];
            const auto end = static_cast<std::size_t>(start_[static_cast<std::size_t>(cell_index(last)) + 1]);
            for (auto k = static_cast<std::size_t>(start_[static_cast<std::size_t>(cell_index(first))]); k < end; ++k) {
                point_type d;
                Scalar r2 = Scalar(0);
                for (std::size_t a = 0; a < Dim; ++a) {
                    d[a] = p[a] - sorted_[a][k];
                    r2 += d[a] * d[a];
                }
                if (r2 < radius2_) f(static_cast<std::size_t>(members_[k]), d, r2);
            }
            std::size_t a = 1;
            for (; a < Dim; ++a) {
                if (first[a] < hi[a]) {
                    ++first[a];
                    break;
                }
                first[a] = lo[a];
            }
            if (a == Dim) return;
        }
    }

private:
    static std::array<const std::vector<Scalar>*, Dim> axes_of(const std::array<std::vector<Scalar>, Dim>& c)
    {
        std::array<const std::vector<Scalar>*, Dim> axes;
        for (std::size_t a = 0; a < Dim; ++a) axes[a] = &c[a];
        return axes;
    }
    std::int64_t absolute_cell(Scalar v) const
    {
        return static_cast<std::int64_t>(std::floor(static_cast<double>(v / cell_)));
    }
    std::int64_t cell_coord(Scalar v, std::size_t a) const
    {
        return std::clamp<std::int64_t>(absolute_cell(v) - base_[a], 0, count_[a] - 1);
    }
    std::int64_t cell_index(const std::array<std::int64_t, Dim>& c) const
    {
        std::int64_t index = 0;
        for (std::size_t a = Dim; a-- > 0;) index = index * count_[a] + c[a];
        return index;
    }

    Scalar radius_, radius2_;
    Scalar cell_ = Scalar(0);
    std::array<std::int64_t, Dim> base_{}; // absolute cell of the lowest coordinate, per axis
    std::array<std::int64_t, Dim> count_{};
    std::vector<std::int64_t> start_;
    std::vector<std::int64_t> members_;         // particle indices in cell order
    std::array<std::vector<Scalar>, Dim> sorted_; // their coordinates, in the same order
};

} // namespace sphaml::sph
