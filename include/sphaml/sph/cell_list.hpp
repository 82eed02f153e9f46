#pragma once
/// \file
/// Cell-list neighbour search in 2D: O(N) build, O(1) candidates per query for
/// quasi-uniform particles. Neighbours are found by distance, never by lattice index.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "../core/error.hpp"
#include "../core/scalar.hpp"

namespace sphaml::sph {

/// Bins particles into square cells of side radius / 2 and keeps their coordinates in cell
/// order; a query scans, row by row, the cells that meet the square of side 2·radius around
/// a point and reports the particles closer than radius. A row of cells is one contiguous
/// run of coordinates (no gather through an index), and half-radius cells make the scanned
/// area 6.25 r² instead of 9 r² for 3×3 cells of side r (π r² of it are neighbours).
/// The visiting order (cells row by row, particles by index inside a cell) depends only on
/// the coordinates, so everything built from it is independent of thread count.
template <class Scalar = double>
class cell_list {
public:
    /// \param x, y    particle coordinates (copied in cell order)
    /// \param radius  search radius (strict: pairs with r < radius)
    /// \throws invalid_parameter when radius is not positive and finite
    cell_list(const std::vector<Scalar>& x, const std::vector<Scalar>& y, Scalar radius)
        : radius_(radius), radius2_(radius * radius)
    {
        if (!(radius > Scalar(0)) || !math::isfinite(radius))
            throw invalid_parameter("cell_list: radius = " + to_text(radius) + ", expected a positive finite value");
        const std::size_t n = x.size();
        if (n == 0) return;
        xmin_ = *std::min_element(x.begin(), x.end());
        ymin_ = *std::min_element(y.begin(), y.end());
        const Scalar xmax = *std::max_element(x.begin(), x.end());
        const Scalar ymax = *std::max_element(y.begin(), y.end());
        cell_ = radius / Scalar(2);
        // Keep the grid no larger than a few cells per particle for sparse, spread-out layouts.
        auto cells_along = [&](Scalar extent) {
            return static_cast<std::int64_t>(static_cast<double>(extent / cell_)) + 1;
        };
        while (static_cast<double>(cells_along(xmax - xmin_)) * static_cast<double>(cells_along(ymax - ymin_)) >
               4.0 * static_cast<double>(n) + 16.0)
            cell_ *= Scalar(2);
        nx_ = cells_along(xmax - xmin_);
        ny_ = cells_along(ymax - ymin_);

        // Counting sort of the particles into cells (stable: index order inside a cell).
        std::vector<std::int64_t> cell_of(n);
        start_.assign(static_cast<std::size_t>(nx_ * ny_ + 1), 0);
        for (std::size_t i = 0; i < n; ++i) {
            cell_of[i] = cell_index(cell_coord(x[i], xmin_, nx_), cell_coord(y[i], ymin_, ny_));
            ++start_[static_cast<std::size_t>(cell_of[i]) + 1];
        }
        for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
        members_.resize(n);
        xs_.resize(n);
        ys_.resize(n);
        std::vector<std::int64_t> fill(start_.begin(), start_.end() - 1);
        for (std::size_t i = 0; i < n; ++i) {
            const auto k = static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of[i])]++);
            members_[k] = static_cast<std::int64_t>(i);
            xs_[k] = x[i];
            ys_[k] = y[i];
        }
    }

    Scalar radius() const { return radius_; }

    /// Calls f(j, dx, dy, r2) for every particle j with r2 = |x_j − p|² < radius²,
    /// where (dx, dy) = p − x_j; the query point itself is included when it is a particle.
    template <class F>
    void for_each_neighbour(Scalar px, Scalar py, F&& f) const
    {
        if (members_.empty()) return;
        // Rounding is monotone, so a particle with |x_j − p_x| < radius is never in a cell
        // left of cell_coord(p_x − radius) (nor right of that of p_x + radius).
        const std::int64_t x0 = cell_coord(px - radius_, xmin_, nx_), x1 = cell_coord(px + radius_, xmin_, nx_);
        const std::int64_t y0 = cell_coord(py - radius_, ymin_, ny_), y1 = cell_coord(py + radius_, ymin_, ny_);
        for (std::int64_t by = y0; by <= y1; ++by) {
            const auto end = static_cast<std::size_t>(start_[static_cast<std::size_t>(cell_index(x1, by)) + 1]);
            for (auto k = static_cast<std::size_t>(start_[static_cast<std::size_t>(cell_index(x0, by))]); k < end; ++k) {
                const Scalar dx = px - xs_[k], dy = py - ys_[k];
                const Scalar r2 = dx * dx + dy * dy;
                if (r2 < radius2_) f(static_cast<std::size_t>(members_[k]), dx, dy, r2);
            }
        }
    }

private:
    std::int64_t cell_coord(Scalar v, Scalar vmin, std::int64_t count) const
    {
        const auto c = static_cast<std::int64_t>(static_cast<double>((v - vmin) / cell_));
        return std::clamp<std::int64_t>(c, 0, count - 1);
    }
    std::int64_t cell_index(std::int64_t cx, std::int64_t cy) const { return cy * nx_ + cx; }

    Scalar radius_, radius2_;
    Scalar cell_ = Scalar(0), xmin_ = Scalar(0), ymin_ = Scalar(0);
    std::int64_t nx_ = 0, ny_ = 0;
    std::vector<std::int64_t> start_;
    std::vector<std::int64_t> members_; // particle indices in cell order
    std::vector<Scalar> xs_, ys_;       // their coordinates, in the same order
};

} // namespace sphaml::sph
