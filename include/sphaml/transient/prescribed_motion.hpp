#pragma once
/// \file
/// Particles that move with a prescribed velocity u(x, t) — no fluid solver: the free particles
/// are carried by u (fourth-order Runge–Kutta over a step), the boundary particles stay where
/// the walls are. A motion type has `point velocity(const point& x, Scalar t) const`,
/// `bool moves() const` and `std::string name() const`.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <string>

#include "../core/error.hpp"
#include "../core/scalar.hpp"
#include "../sph/particle_set.hpp"
#include "../sph/point.hpp"

namespace sphaml::transient {

/// Particles that stay where they are (u = 0).
template <class Scalar = double, int Dim = 2>
struct fixed_particles {
    /// A point.
    using point = sph::point<Scalar, Dim>;
    /// u = 0.
    point velocity(const point&, Scalar) const { return point{}; }
    /// false: nothing moves.
    bool moves() const { return false; }
    /// "fixed".
    std::string name() const { return "fixed"; }
};

/// A steady vortex in the unit box with zero normal velocity on its walls, so that an initially
/// uniform lattice is sheared into disorder while every particle stays inside. It slips along
/// the walls: fine for Dirichlet walls, refused by the stepper at Neumann walls (their fixed
/// particles do not move with it; single_vortex does not slip):
/// 2D u = U (sin πx cos πy, −cos πx sin πy); 3D (divergence-free too)
/// u = U (sin πx (cos πy − cos πz), sin πy (cos πz − cos πx), sin πz (cos πx − cos πy)).
template <class Scalar = double, int Dim = 2>
struct vortex {
    /// A point.
    using point = sph::point<Scalar, Dim>;
    /// U, the largest speed of a 2D particle (3D: up to 2U).
    Scalar speed = Scalar(1);

    /// u(x) (steady).
    point velocity(const point& x, Scalar) const
    {
        using std::cos;
        using std::sin;
        const Scalar pi = std::numbers::pi_v<Scalar>;
        point u{};
        if constexpr (Dim == 2) {
            u[0] = speed * sin(pi * x[0]) * cos(pi * x[1]);
            u[1] = -speed * cos(pi * x[0]) * sin(pi * x[1]);
        } else {
            const Scalar cx = cos(pi * x[0]), cy = cos(pi * x[1]), cz = cos(pi * x[2]);
            u[0] = speed * sin(pi * x[0]) * (cy - cz);
            u[1] = speed * sin(pi * x[1]) * (cz - cx);
            u[2] = speed * sin(pi * x[2]) * (cx - cy);
        }
        return u;
    }
    /// Whether U is not zero.
    bool moves() const { return speed != Scalar(0); }
    /// "vortex".
    std::string name() const { return "vortex"; }
};

/// LeVeque's single vortex, which vanishes on the whole boundary of the unit box (no slip), so
/// that it also suits Neumann walls, whose fixed particles carry their own temperature: 2D
/// u = U (sin²πx sin 2πy, −sin 2πx sin²πy); 3D (divergence-free too)
/// u = U (2 sin²πx sin 2πy sin 2πz, −sin 2πx sin²πy sin 2πz, −sin 2πx sin 2πy sin²πz).
template <class Scalar = double, int Dim = 2>
struct single_vortex {
    /// A point.
    using point = sph::point<Scalar, Dim>;
    /// U.
    Scalar speed = Scalar(1);

    /// u(x) (steady).
    point velocity(const point& x, Scalar) const
    {
        using std::sin;
        const Scalar pi = std::numbers::pi_v<Scalar>;
        const Scalar sx = sin(pi * x[0]), sy = sin(pi * x[1]);
        const Scalar s2x = sin(2 * pi * x[0]), s2y = sin(2 * pi * x[1]);
        point u{};
        if constexpr (Dim == 2) {
            u[0] = speed * sx * sx * s2y;
            u[1] = -speed * s2x * sy * sy;
        } else {
            const Scalar sz = sin(pi * x[2]), s2z = sin(2 * pi * x[2]);
            u[0] = 2 * speed * sx * sx * s2y * s2z;
            u[1] = -speed * s2x * sy * sy * s2z;
            u[2] = -speed * s2x * s2y * sz * sz;
        }
        return u;
    }
    /// Whether U is not zero.
    bool moves() const { return speed != Scalar(0); }
    /// "single-vortex".
    std::string name() const { return "single-vortex"; }
};

/// Moves every free particle of `particles` along u from t to t + dt (one classical Runge–Kutta
/// step); boundary particles stay.
/// \throws invalid_parameter for a dt that is not positive and finite
/// \throws invalid_particles when u carries a particle to a non-finite position or out of the
///         box of the boundary particles (through a wall), naming the particle and where it went
template <class Scalar, int Dim, class Motion>
void advect(sph::particle_set<Scalar, Dim>& particles, const Motion& motion, Scalar t, Scalar dt)
{
    if (!(dt > Scalar(0)) || !math::isfinite(dt))
        throw invalid_parameter("advect: dt = " + to_text(dt) + ", expected a positive finite step");
    if (!motion.moves()) return;
    using point = sph::point<Scalar, Dim>;
    point lo, hi;
    lo.fill(std::numeric_limits<Scalar>::max());
    hi.fill(std::numeric_limits<Scalar>::lowest());
    for (std::size_t i = 0; i < particles.size(); ++i)
        if (particles.is_boundary(i)) {
            const point x = particles.point(i);
            for (std::size_t a = 0; a < static_cast<std::size_t>(Dim); ++a) {
                lo[a] = std::min(lo[a], x[a]);
                hi[a] = std::max(hi[a], x[a]);
            }
        }
    const bool walled = particles.count_boundary() > 0;
    auto coordinates = particles.coordinates();
    const auto n = static_cast<std::int64_t>(particles.size());
    std::int64_t bad = -1;
    std::string failure; // a velocity that threw (no exception may leave an OpenMP region)
#pragma omp parallel for schedule(static) reduction(max : bad)
    for (std::int64_t s = 0; s < n; ++s) {
        const auto i = static_cast<std::size_t>(s);
        if (particles.is_boundary(i)) continue;
        const point x = particles.point(i);
        auto at = [&](const point& k, Scalar c) {
            point y = x;
            for (std::size_t a = 0; a < static_cast<std::size_t>(Dim); ++a) y[a] += c * k[a];
            return y;
        };
        point k1, k2, k3, k4;
        try {
            k1 = motion.velocity(x, t);
            k2 = motion.velocity(at(k1, dt / 2), t + dt / 2);
            k3 = motion.velocity(at(k2, dt / 2), t + dt / 2);
            k4 = motion.velocity(at(k3, dt), t + dt);
        } catch (const std::exception& e) {
#pragma omp critical(sphaml_advect_failure)
            if (failure.empty()) failure = "advect: the velocity of motion '" + motion.name() + "' at particle " +
                                           std::to_string(i) + " threw: " + e.what();
            continue;
        }
        bool inside = true;
        for (std::size_t a = 0; a < static_cast<std::size_t>(Dim); ++a) {
            const Scalar y = x[a] + dt / 6 * (k1[a] + 2 * k2[a] + 2 * k3[a] + k4[a]);
            coordinates[a][i] = y;
            inside = inside && math::isfinite(y) && (!walled || (y > lo[a] && y < hi[a]));
        }
        if (!inside) bad = std::max(bad, n - s); // the lowest index wins
    }
    if (!failure.empty()) throw invalid_particles(failure);
    if (bad >= 0) {
        const auto i = static_cast<std::size_t>(n - bad);
        point y;
        for (std::size_t a = 0; a < static_cast<std::size_t>(Dim); ++a) y[a] = coordinates[a][i];
        throw invalid_particles("advect: motion '" + motion.name() + "' carries particle " + std::to_string(i) +
                                " from " + sph::detail::point_text(particles.point(i)) + " to " +
                                sph::detail::point_text(y) + " between t = " + to_text(t) + " and " + to_text(t + dt) +
                                ", outside the walls (" + sph::detail::point_text(lo) + " to " +
                                sph::detail::point_text(hi) + "); the velocity must keep the particles inside");
    }
    particles.move_to(std::move(coordinates));
}

} // namespace sphaml::transient
