#pragma once
/// \file
/// A 2D particle set: coordinates, boundary flags and fixed-sensor flags.

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "../core/error.hpp"
#include "../core/scalar.hpp"

namespace sphaml::sph {

/// Particles of a 2D scene, stored as structure of arrays.
///
/// Boundary particles carry Dirichlet values; every other particle is an unknown.
/// Sensor particles (the paper's Definition 2) keep their coordinates at every
/// refinement and under canonical disorder, so values there compare across Np.
template <class Scalar = double>
class particle_set {
public:
    using scalar_type = Scalar;

    particle_set() = default;

    /// A user-supplied layout.
    /// \param spacing  mean particle spacing Δx (sets h = κ Δx and the default volume Δx²)
    /// \throws invalid_particles on mismatched sizes or non-finite coordinates
    /// \throws invalid_parameter on a spacing that is not positive and finite
    particle_set(std::vector<Scalar> x, std::vector<Scalar> y, std::vector<bool> boundary, Scalar spacing,
                 std::vector<bool> sensor = {})
        : x_(std::move(x)), y_(std::move(y)), spacing_(spacing)
    {
        if (!(spacing_ > Scalar(0)) || !math::isfinite(spacing_))
            throw invalid_parameter("particle_set: spacing = " + to_text(spacing_) +
                                    ", expected a positive finite mean spacing");
        if (y_.size() != x_.size() || boundary.size() != x_.size() || (!sensor.empty() && sensor.size() != x_.size()))
            throw invalid_particles("particle_set: sizes differ (x " + std::to_string(x_.size()) + ", y " +
                                    std::to_string(y_.size()) + ", boundary " + std::to_string(boundary.size()) +
                                    ", sensor " + std::to_string(sensor.size()) + ")");
        flags_.assign(x_.size(), 0);
        for (std::size_t i = 0; i < x_.size(); ++i) {
            if (!math::isfinite(x_[i]) || !math::isfinite(y_[i]))
                throw invalid_particles("particle_set: particle " + std::to_string(i) + " has coordinates (" +
                                        to_text(x_[i]) + ", " + to_text(y_[i]) + "), expected finite values");
            flags_[i] = static_cast<std::uint8_t>((boundary[i] ? boundary_bit : 0) |
                                                  (!sensor.empty() && sensor[i] ? sensor_bit : 0));
        }
    }

    std::size_t size() const { return x_.size(); }
    Scalar spacing() const { return spacing_; }
    /// Lattice resolution Np for generated lattices, 0 for user layouts.
    std::int64_t np() const { return np_; }

    const std::vector<Scalar>& x() const { return x_; }
    const std::vector<Scalar>& y() const { return y_; }
    std::vector<Scalar>& x() { return x_; }
    std::vector<Scalar>& y() { return y_; }

    bool is_boundary(std::size_t i) const { return (flags_[i] & boundary_bit) != 0; }
    bool is_sensor(std::size_t i) const { return (flags_[i] & sensor_bit) != 0; }

    std::size_t count_boundary() const { return count(boundary_bit); }
    std::size_t count_sensors() const { return count(sensor_bit); }

    /// Indices of the sensor particles in storage order.
    std::vector<std::size_t> sensors() const
    {
        std::vector<std::size_t> s;
        for (std::size_t i = 0; i < size(); ++i)
            if (is_sensor(i)) s.push_back(i);
        return s;
    }

    /// Used by the lattice generator; not part of the user-layout contract.
    static particle_set lattice(std::vector<Scalar> x, std::vector<Scalar> y, std::vector<std::uint8_t> flags,
                                Scalar spacing, std::int64_t np)
    {
        particle_set p;
        p.x_ = std::move(x);
        p.y_ = std::move(y);
        p.flags_ = std::move(flags);
        p.spacing_ = spacing;
        p.np_ = np;
        return p;
    }

    static constexpr std::uint8_t boundary_bit = 1;
    static constexpr std::uint8_t sensor_bit = 2;

private:
    std::size_t count(std::uint8_t bit) const
    {
        std::size_t c = 0;
        for (auto f : flags_) c += (f & bit) ? 1 : 0;
        return c;
    }

    std::vector<Scalar> x_, y_;
    std::vector<std::uint8_t> flags_;
    Scalar spacing_ = Scalar(0);
    std::int64_t np_ = 0;
};

} // namespace sphaml::sph
