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

/// Bins particles into square cells of side ≥ radius; a query visits the 3×3 block of
/// cells around a point and reports the particles closer than radius.
/// The visiting order (cells row by row, particles by index inside a cell) depends only on
/// the coordinates, so everything built from it is independent of thread count.
template <class Scalar = double>
class cell_list {
public:
    /// \param x, y    particle coordinates (must outlive the cell list)
    /// \param radius  search radius (strict: pairs with r < radius)
    /// \throws invalid_parameter when radius is not positive and finite
    cell_list(const std::vector<Scalar>& x, const std::vector<Scalar>& y, Scalar radius)
        : x_(&x), y_(&y), radius_(radius), radius2_(radius * radius)
    {
        if (!(radius > Scalar(0)) || !math::isfinite(radius))
            throw invalid_parameter("cell_list: radius = " + to_text(radius) + ", expected a positive finite value");
        const std::size_t n = x.size();
        if (n == 0) return;
        xmin_ = *std::min_element(x.begin(), x.end());
        ymin_ = *std::min_element(y.begin(), y.end());
        const Scalar xmax = *std::max_element(x.begin(), x.end());
        const Scalar ymax = *std::max_element(y.begin(), y.end());
        cell_ = radius;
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
        std::vector<std::int64_t> fill(start_.begin(), start_.end() - 1);
        for (std::size_t i = 0; i < n; ++i)
            members_[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of[i])]++)] = static_cast<std::int64_t>(i);
    }

    Scalar radius() const { return radius_; }

    /// Calls f(j, dx, dy, r2) for every particle j with r2 = |x_j − p|² < radius²,
    /// where (dx, dy) = p − x_j; the query point itself is included when it is a particle.
    template <class F>
    void for_each_neighbour(Scalar px, Scalar py, F&& f) const
    {
        if (members_.empty()) return;
        const std::int64_t cx = cell_coord(px, xmin_, nx_), cy = cell_coord(py, ymin_, ny_);
        const auto& x = *x_;
        const auto& y = *y_;
        for (std::int64_t by = std::max<std::int64_t>(cy - 1, 0); by <= std::min(cy + 1, ny_ - 1); ++by)
            for (std::int64_t bx = std::max<std::int64_t>(cx - 1, 0); bx <= std::min(cx + 1, nx_ - 1); ++bx) {
                const auto c = static_cast<std::size_t>(cell_index(bx, by));
                for (std::int64_t k = start_[c]; k < start_[c + 1]; ++k) {
                    const auto j = static_cast<std::size_t>(members_[static_cast<std::size_t>(k)]);
                    const Scalar dx = px - x[j], dy = py - y[j];
                    const Scalar r2 = dx * dx + dy * dy;
                    if (r2 < radius2_) f(j, dx, dy, r2);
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

    const std::vector<Scalar>* x_;
    const std::vector<Scalar>* y_;
    Scalar radius_, radius2_;
    Scalar cell_ = Scalar(0), xmin_ = Scalar(0), ymin_ = Scalar(0);
    std::int64_t nx_ = 0, ny_ = 0;
    std::vector<std::int64_t> start_;
    std::vector<std::int64_t> members_;
};

} // namespace sphaml::sph
