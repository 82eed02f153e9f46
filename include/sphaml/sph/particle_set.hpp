#pragma once
/// \file
/// A particle set in 2D or 3D: coordinates, boundary flags and fixed-sensor flags, and
/// optionally each particle's volume and smoothing length.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "../core/error.hpp"
#include "../core/scalar.hpp"

namespace sphaml::sph {

/// Particles of a scene, stored as structure of arrays (one coordinate vector per axis).
///
/// Boundary particles carry Dirichlet values; every other particle is an unknown.
/// Sensor particles (the paper's Definition 2) keep their coordinates at every
/// refinement and under canonical disorder, so values there compare across Np.
/// \tparam Scalar  floating-point type of the coordinates
/// \tparam Dim     spatial dimension, 2 (the paper's) or 3
template <class Scalar = double, int Dim = 2>
class particle_set {
    static_assert(Dim == 2 || Dim == 3, "particle_set: dimension must be 2 or 3");

public:
    /// Floating-point type of the coordinates.
    using scalar_type = Scalar;
    /// Spatial dimension, 2 or 3.
    static constexpr int dimension = Dim;
    /// A position: Dim coordinates.
    using point_type = std::array<Scalar, Dim>;
    /// One coordinate vector per axis.
    using coordinates_type = std::array<std::vector<Scalar>, Dim>;

    particle_set() = default;

    /// A user-supplied 2D layout.
    /// \param x        x coordinates of the particles
    /// \param y        y coordinates of the particles
    /// \param boundary true for a boundary particle (a Dirichlet value, no unknown)
    /// \param spacing  mean particle spacing Δx (sets h = κ Δx and the default volume Δx^d)
    /// \param sensor   true for a sensor particle; empty: no sensors
    /// \throws invalid_particles on mismatched sizes or non-finite coordinates
    /// \throws invalid_parameter on a spacing that is not positive and finite
    particle_set(std::vector<Scalar> x, std::vector<Scalar> y, std::vector<bool> boundary, Scalar spacing,
                 std::vector<bool> sensor = {})
        requires(Dim == 2)
        : particle_set(coordinates_type{std::move(x), std::move(y)}, std::move(boundary), spacing, std::move(sensor))
    {
    }

    /// A user-supplied 3D layout (as the 2D one, with z).
    particle_set(std::vector<Scalar> x, std::vector<Scalar> y, std::vector<Scalar> z, std::vector<bool> boundary,
                 Scalar spacing, std::vector<bool> sensor = {})
        requires(Dim == 3)
        : particle_set(coordinates_type{std::move(x), std::move(y), std::move(z)}, std::move(boundary), spacing,
                       std::move(sensor))
    {
    }

    /// A layout given as one coordinate vector per axis, for code that holds its particles
    /// in a run-time number of arrays.
    /// \throws invalid_particles when coordinates.size() is not Dim, or as the constructors above
    particle_set(std::vector<std::vector<Scalar>> coordinates, std::vector<bool> boundary, Scalar spacing,
                 std::vector<bool> sensor = {})
        : particle_set(to_axes(std::move(coordinates)), std::move(boundary), spacing, std::move(sensor))
    {
    }

    /// A layout given as an array of Dim coordinate vectors: the constructor the others call.
    /// \throws invalid_particles on mismatched sizes or non-finite coordinates
    /// \throws invalid_parameter on a spacing that is not positive and finite
    particle_set(coordinates_type coordinates, std::vector<bool> boundary, Scalar spacing,
                 std::vector<bool> sensor = {})
        : coords_(std::move(coordinates)), spacing_(spacing)
    {
        if (!(spacing_ > Scalar(0)) || !math::isfinite(spacing_))
            throw invalid_parameter("particle_set: spacing = " + to_text(spacing_) +
                                    ", expected a positive finite mean spacing");
        const std::size_t n = coords_[0].size();
        bool same = boundary.size() == n && (sensor.empty() || sensor.size() == n);
        for (int a = 1; a < Dim; ++a) same = same && coords_[a].size() == n;
        if (!same) {
            std::string sizes;
            for (int a = 0; a < Dim; ++a) sizes += std::string(1, axis_name(a)) + " " + std::to_string(coords_[a].size()) + ", ";
            throw invalid_particles("particle_set: sizes differ (" + sizes + "boundary " +
                                    std::to_string(boundary.size()) + ", sensor " + std::to_string(sensor.size()) + ")");
        }
        flags_.assign(n, 0);
        for (std::size_t i = 0; i < n; ++i) {
            bool finite = true;
            for (int a = 0; a < Dim; ++a) finite = finite && math::isfinite(coords_[a][i]);
            if (!finite) {
                std::string where;
                for (int a = 0; a < Dim; ++a) where += (a ? ", " : "") + to_text(coords_[a][i]);
                throw invalid_particles("particle_set: particle " + std::to_string(i) + " has coordinates (" + where +
                                        "), expected finite values");
            }
            flags_[i] = static_cast<std::uint8_t>((boundary[i] ? boundary_bit : 0) |
                                                  (!sensor.empty() && sensor[i] ? sensor_bit : 0));
        }
    }

    /// Number of particles.
    std::size_t size() const { return coords_[0].size(); }
    /// Mean particle spacing Δx.
    Scalar spacing() const { return spacing_; }
    /// Lattice resolution Np for generated lattices, 0 for user layouts.
    std::int64_t np() const { return np_; }

    /// Coordinates along x, y and z (z only in 3D), writable through the non-const overloads.
    ///@{
    const std::vector<Scalar>& x() const { return coords_[0]; }
    const std::vector<Scalar>& y() const { return coords_[1]; }
    const std::vector<Scalar>& z() const requires(Dim == 3) { return coords_[2]; }
    std::vector<Scalar>& x() { return coords_[0]; }
    std::vector<Scalar>& y() { return coords_[1]; }
    std::vector<Scalar>& z() requires(Dim == 3) { return coords_[2]; }
    ///@}
    /// Coordinate vector of axis a (0 = x, 1 = y, 2 = z).
    const std::vector<Scalar>& coordinate(int a) const { return coords_[static_cast<std::size_t>(a)]; }
    /// Writable coordinate vector of axis a.
    std::vector<Scalar>& coordinate(int a) { return coords_[static_cast<std::size_t>(a)]; }
    /// All Dim coordinate vectors.
    const coordinates_type& coordinates() const { return coords_; }

    /// Position of particle i.
    point_type point(std::size_t i) const
    {
        point_type p;
        for (int a = 0; a < Dim; ++a) p[static_cast<std::size_t>(a)] = coords_[static_cast<std::size_t>(a)][i];
        return p;
    }

    /// New positions of the same particles, in the same order: their flags, volumes, smoothing
    /// lengths and normals are kept (particles that move, transient/prescribed_motion.hpp).
    /// \throws invalid_particles when an axis has another number of values than the set has
    ///         particles, or a coordinate is not finite
    void move_to(coordinates_type coordinates)
    {
        for (int a = 0; a < Dim; ++a) {
            const auto& c = coordinates[static_cast<std::size_t>(a)];
            if (c.size() != size())
                throw invalid_particles("particle_set::move_to: " + std::to_string(c.size()) + " " + axis_name(a) +
                                        " coordinates for " + std::to_string(size()) + " particles");
            for (std::size_t i = 0; i < c.size(); ++i)
                if (!math::isfinite(c[i]))
                    throw invalid_particles("particle_set::move_to: particle " + std::to_string(i) + " has " +
                                            axis_name(a) + " = " + to_text(c[i]) + ", expected a finite value");
        }
        coords_ = std::move(coordinates);
    }

    /// Gives every particle an outward unit normal (used at the boundary particles of Neumann
    /// walls; a lattice of the unit box needs none, its walls' normals are known). Each
    /// normal is scaled to unit length.
    /// \throws invalid_particles when the arrays' sizes differ from the particles' or a
    ///         boundary particle's normal is not finite and non-zero
    void set_normals(coordinates_type normals)
    {
        for (int a = 0; a < Dim; ++a)
            if (normals[static_cast<std::size_t>(a)].size() != size())
                throw invalid_particles("particle_set::set_normals: " + std::string(1, axis_name(a)) + " has " +
                                        std::to_string(normals[static_cast<std::size_t>(a)].size()) +
                                        " components, expected " + std::to_string(size()));
        for (std::size_t i = 0; i < size(); ++i) {
            Scalar len2 = Scalar(0);
            for (int a = 0; a < Dim; ++a) len2 += normals[static_cast<std::size_t>(a)][i] * normals[static_cast<std::size_t>(a)][i];
            if (!is_boundary(i)) continue;
            if (!(len2 > Scalar(0)) || !math::isfinite(len2))
                throw invalid_particles("particle_set::set_normals: boundary particle " + std::to_string(i) +
                                        " has a normal of squared length " + to_text(len2) +
                                        ", expected a finite non-zero vector");
            const Scalar inv = Scalar(1) / math::sqrt(len2);
            for (int a = 0; a < Dim; ++a) normals[static_cast<std::size_t>(a)][i] *= inv;
        }
        normals_ = std::move(normals);
    }
    /// Whether set_normals() gave the particles normals.
    bool has_normals() const { return !normals_[0].empty(); }
    /// The outward unit normal of particle i (only when has_normals()).
    point_type normal(std::size_t i) const
    {
        point_type n;
        for (int a = 0; a < Dim; ++a) n[static_cast<std::size_t>(a)] = normals_[static_cast<std::size_t>(a)][i];
        return n;
    }

    /// Gives every particle its own volume V_i = m_i / ρ_i (an SPH code's particles carry it),
    /// replacing the operators' uniform Δx^d; the Brookshaw operator weights neighbour j by V_j.
    /// \throws invalid_particles when the size differs from the particles' or a volume is not
    ///         positive and finite
    void set_volumes(std::vector<Scalar> volumes)
    {
        require_positive_field("set_volumes", "volume", volumes);
        volumes_ = std::move(volumes);
    }
    /// Whether set_volumes() gave the particles their volumes.
    bool has_volumes() const { return !volumes_.empty(); }
    /// The per-particle volumes (empty unless has_volumes()).
    const std::vector<Scalar>& volumes() const { return volumes_; }

    /// Gives every particle its own smoothing length h_i (variable resolution), replacing the
    /// operators' uniform h = κ Δx (κ is then not applied): both operators use the pair length
    /// h_ij = (h_i + h_j) / 2 for the support and the kernel of the pair i, j; the neighbour
    /// search reaches the largest support.
    /// \throws invalid_particles when the size differs from the particles' or a length is not
    ///         positive and finite
    void set_smoothing_lengths(std::vector<Scalar> lengths)
    {
        require_positive_field("set_smoothing_lengths", "smoothing length", lengths);
        smoothing_lengths_ = std::move(lengths);
    }
    /// Whether set_smoothing_lengths() gave the particles their smoothing lengths.
    bool has_smoothing_lengths() const { return !smoothing_lengths_.empty(); }
    /// The per-particle smoothing lengths (empty unless has_smoothing_lengths()).
    const std::vector<Scalar>& smoothing_lengths() const { return smoothing_lengths_; }

    /// Whether particle i is a boundary particle.
    bool is_boundary(std::size_t i) const { return (flags_[i] & boundary_bit) != 0; }
    /// Whether particle i is a sensor particle.
    bool is_sensor(std::size_t i) const { return (flags_[i] & sensor_bit) != 0; }

    /// Number of boundary particles.
    std::size_t count_boundary() const { return count(boundary_bit); }
    /// Number of sensor particles.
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
    static particle_set lattice(coordinates_type coordinates, std::vector<std::uint8_t> flags, Scalar spacing,
                                std::int64_t np)
    {
        particle_set p;
        p.coords_ = std::move(coordinates);
        p.flags_ = std::move(flags);
        p.spacing_ = spacing;
        p.np_ = np;
        return p;
    }

    /// The flag bit of a boundary particle, as lattice() takes the flags.
    static constexpr std::uint8_t boundary_bit = 1;
    /// The flag bit of a sensor particle.
    static constexpr std::uint8_t sensor_bit = 2;

    /// 'x', 'y' or 'z' for axis 0, 1 or 2.
    static constexpr char axis_name(int a) { return a == 0 ? 'x' : a == 1 ? 'y' : 'z'; }

private:
    static coordinates_type to_axes(std::vector<std::vector<Scalar>> coordinates)
    {
        if (coordinates.size() != static_cast<std::size_t>(Dim))
            throw invalid_particles("particle_set: " + std::to_string(coordinates.size()) +
                                    " coordinate arrays given to a " + std::to_string(Dim) +
                                    "D particle set, expected " + std::to_string(Dim));
        coordinates_type axes;
        for (int a = 0; a < Dim; ++a) axes[static_cast<std::size_t>(a)] = std::move(coordinates[static_cast<std::size_t>(a)]);
        return axes;
    }

    void require_positive_field(const char* call, const char* what, const std::vector<Scalar>& v) const
    {
        if (v.size() != size())
            throw invalid_particles(std::string("particle_set::") + call + ": " + std::to_string(v.size()) + " values for " +
                                    std::to_string(size()) + " particles, expected one per particle");
        for (std::size_t i = 0; i < v.size(); ++i)
            if (!(v[i] > Scalar(0)) || !math::isfinite(v[i]))
                throw invalid_particles(std::string("particle_set::") + call + ": " + what + " of particle " +
                                        std::to_string(i) + " is " + to_text(v[i]) + ", expected a positive finite value");
    }

    std::size_t count(std::uint8_t bit) const
    {
        std::size_t c = 0;
        for (auto f : flags_) c += (f & bit) ? 1 : 0;
        return c;
    }

    coordinates_type coords_;
    coordinates_type normals_; // empty unless set_normals()
    std::vector<Scalar> volumes_, smoothing_lengths_; // empty unless set_volumes(), set_smoothing_lengths()
    std::vector<std::uint8_t> flags_;
    Scalar spacing_ = Scalar(0);
    std::int64_t np_ = 0;
};

} // namespace sphaml::sph
