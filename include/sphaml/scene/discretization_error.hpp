#pragma once
/// \file
/// Discretization error of a solution against a scene's exact Ψ (over free particles).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "../core/error.hpp"
#include "../core/scalar.hpp"
#include "../sph/linear_system.hpp"
#include "../sph/particle_set.hpp"
#include "scene.hpp"

namespace sphaml::scene {

/// Errors of a solution ψ against the exact Ψ, as measure_error() returns them.
struct discretization_error {
    double linf = 0.0;          ///< max_i |ψ_i − Ψ(x_i)|
    double l2 = 0.0;            ///< root mean square over the free particles
    double sensor_linf = 0.0;   ///< max over the fixed sensor particles
    std::vector<std::size_t> sensor_particles; ///< particle index of each sensor
    std::vector<double> sensor_errors;          ///< ψ − Ψ at each sensor
};

/// \throws invalid_parameter when the scene has no exact solution or sizes differ
template <class Scalar, int Dim, class Index, class Scene>
discretization_error measure_error(const sph::particle_set<Scalar, Dim>& particles,
                                   const sph::linear_system<Scalar, Index>& sys, const Scene& scene,
                                   const std::vector<Scalar>& psi)
{
    if (!scene.has_exact())
        throw invalid_parameter("measure_error: scene '" + scene.name() + "' has no exact solution");
    if (psi.size() != sys.particle_of_unknown.size())
        throw invalid_parameter("measure_error: psi has " + std::to_string(psi.size()) + " entries, expected " +
                                std::to_string(sys.particle_of_unknown.size()));
    discretization_error e;
    // A mean-zero system fixes ψ up to a constant: compare ψ and Ψ each less its mean.
    double shift = 0.0;
    if (sys.mean_zero && !psi.empty()) {
        for (std::size_t k = 0; k < psi.size(); ++k)
            shift += static_cast<double>(psi[k] - exact_at(scene, particles.point(sys.particle_of_unknown[k])));
        shift /= static_cast<double>(psi.size());
    }
    double sum2 = 0.0;
    for (std::size_t k = 0; k < psi.size(); ++k) {
        const std::size_t p = sys.particle_of_unknown[k];
        const double d = static_cast<double>(psi[k] - exact_at(scene, particles.point(p))) - shift;
        e.linf = std::max(e.linf, std::abs(d));
        sum2 += d * d;
        if (particles.is_sensor(p)) {
            e.sensor_particles.push_back(p);
            e.sensor_errors.push_back(d);
            e.sensor_linf = std::max(e.sensor_linf, std::abs(d));
        }
    }
    e.l2 = psi.empty() ? 0.0 : std::sqrt(sum2 / static_cast<double>(psi.size()));
    return e;
}

} // namespace sphaml::scene
