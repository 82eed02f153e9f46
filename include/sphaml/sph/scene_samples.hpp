#pragma once
/// \file
/// The assembly's second step: the scene sampled at the particles — f at the unknowns, g at
/// the Dirichlet particles, the conductivity at every particle, and the data a Neumann wall
/// and a mean-zero problem read.

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "../core/error.hpp"
#include "../core/scalar.hpp"
#include "assembly_params.hpp"
#include "conductivity.hpp"
#include "linear_system.hpp"
#include "particle_set.hpp"
#include "point.hpp"
#include "scene_concept.hpp"

namespace sphaml::sph::detail {

/// k of the scene at a point (1 for a scene without a conductivity).
template <class Scene, class Scalar, int Dim>
struct scene_conductivity {
    const Scene* scene; ///< the scene
    /// k at x.
    Scalar operator()(const point<Scalar, Dim>& x) const
    {
        if constexpr (scene::has_conductivity_member<Scene, Scalar, Dim>) return scene::conductivity_at(*scene, x);
        else return Scalar(1);
    }
};

/// φ of the scene's material_level_set at a point (0 for a scene without one).
template <class Scene, class Scalar, int Dim>
struct scene_level_set {
    const Scene* scene; ///< the scene
    /// φ at x.
    Scalar operator()([[maybe_unused]] const point<Scalar, Dim>& x) const
    {
        if constexpr (scene::has_material_level_set<Scene, Scalar, Dim>)
            return static_cast<Scalar>(scene->material_level_set(x));
        else return Scalar(0);
    }
};

/// The scene at the particles, for the rows: what conductive_row_weights sees (field()), and g_N.
template <class Scalar, int Dim, class Scene>
struct scene_samples {
    /// The field a conductive row reads: k at the particles, k at a point, the level set.
    using field_type = conductivity_field<Scalar, particle_set<Scalar, Dim>, scene_conductivity<Scene, Scalar, Dim>,
                                          scene_level_set<Scene, Scalar, Dim>>;

    const particle_set<Scalar, Dim>* particles; ///< the particles
    const Scene* scene;                         ///< the scene
    bool conductive = false;                    ///< whether the equation carries k
    std::vector<Scalar> conductivity;           ///< k at every particle (conductive scenes)
    std::vector<Scalar> source_everywhere;      ///< f at every particle, for interface_fit

    /// k at a point.
    Scalar conductivity_at(const point<Scalar, Dim>& x) const { return scene_conductivity<Scene, Scalar, Dim>{scene}(x); }
    /// g_N = ∂Ψ/∂n at a wall point: the scene's datum, or −q/k for a heat-flux scene.
    Scalar normal_flux([[maybe_unused]] const point<Scalar, Dim>& x, [[maybe_unused]] const point<Scalar, Dim>& n) const
    {
        if constexpr (scene::has_neumann_walls<Scene, Scalar, Dim>)
            return scene::normal_derivative_at(*scene, x, n, conductive ? conductivity_at(x) : Scalar(1));
        else return Scalar(0);
    }
    /// The field for the Laplacian's conductive rows (refers to this object's vectors).
    field_type field() const
    {
        return field_type{conductivity,
                          *particles,
                          scene_conductivity<Scene, Scalar, Dim>{scene},
                          scene_level_set<Scene, Scalar, Dim>{scene},
                          scene::gives_material_level_set<Scalar, Dim>(*scene),
                          source_everywhere.empty() ? nullptr : &source_everywhere};
    }
};

/// Samples the scene: f (as −f) into sys.rhs at the unknowns, g into sys.boundary_values at
/// the others; k at every particle when the equation has one; f at every particle when the
/// Laplacian's conductivity treatment is interface_fit.
/// \throws invalid_particles for a value that is not finite, a conductivity that is not
/// positive, or a material interface with every particle on one side
template <class Scalar, int Dim, class Scene, class Laplacian, class Index>
scene_samples<Scalar, Dim, Scene> sample_scene(const particle_set<Scalar, Dim>& particles, const Scene& scene,
                                               const Laplacian& laplacian, linear_system<Scalar, Index>& sys)
{
    const std::size_t np = particles.size();
    const auto np_i = static_cast<std::int64_t>(np);
    first_failure failure;
    sys.boundary_values.assign(np, Scalar(0));
    sys.rhs.assign(sys.particle_of_unknown.size(), Scalar(0));
#pragma omp parallel for schedule(static)
    for (std::int64_t p = 0; p < np_i; ++p) {
        const Index k = sys.unknown_of_particle[p];
        const auto at = particles.point(static_cast<std::size_t>(p));
        if (k < 0) {
            const Scalar g = scene::boundary_value_at(scene, at);
            if (!math::isfinite(g))
                failure.record(p, 1, "assemble_poisson: boundary value at particle " + std::to_string(p) + " " +
                                         point_text(at) + " is " + to_text(g) + ", expected a finite value");
            sys.boundary_values[p] = g;
        } else {
            const Scalar f = scene::source_at(scene, at);
            if (!math::isfinite(f))
                failure.record(p, 1, "assemble_poisson: source at particle " + std::to_string(p) + " " +
                                         point_text(at) + " is " + to_text(f) + ", expected a finite value");
            sys.rhs[k] = -f;
        }
    }
    failure.rethrow();

    scene_samples<Scalar, Dim, Scene> samples{&particles, &scene, scene::uses_conductivity<Scalar, Dim>(scene), {}, {}};
    const bool conductive = samples.conductive;
    // A material interface with every particle on one side: the other material has no
    // particle, so the discretization would not see it (an inclusion finer than the layout).
    if (conductive && scene::gives_material_level_set<Scalar, Dim>(scene)) {
        const scene_level_set<Scene, Scalar, Dim> level_set{&scene};
        std::size_t negative = 0, positive = 0;
        for (std::size_t p = 0; p < np; ++p) {
            const Scalar phi = level_set(particles.point(p));
            if (!math::isfinite(phi))
                throw invalid_particles("assemble_poisson: material_level_set at particle " + std::to_string(p) + " " +
                                        point_text(particles.point(p)) + " is " + to_text(phi) +
                                        ", expected a finite value");
            negative += phi < Scalar(0) ? 1 : 0;
            positive += phi > Scalar(0) ? 1 : 0;
        }
        if (np > 0 && (negative == 0 || positive == 0))
            throw invalid_particles("assemble_poisson: scene '" + scene.name() + "' gives a material interface "
                                    "(material_level_set) with no particle on one side (" + std::to_string(negative) +
                                    " particles where phi < 0, " + std::to_string(positive) +
                                    " where phi > 0): the other material would not be seen; refine the layout or "
                                    "drop the interface");
    }
    // f at every particle, Dirichlet ones included: interface_fit's jump of ∂²Ψ/∂n² reads it.
    const bool needs_source = [&] {
        if constexpr (requires { laplacian.parameters().conductivity; })
            return conductive && laplacian.parameters().conductivity == conductivity_treatment::interface_fit;
        else return false;
    }();
    if (needs_source) {
        samples.source_everywhere.resize(np);
        for (std::size_t p = 0; p < np; ++p) {
            const Scalar f = scene::source_at(scene, particles.point(p));
            if (!math::isfinite(f))
                throw invalid_particles("assemble_poisson: source at particle " + std::to_string(p) + " " +
                                        point_text(particles.point(p)) + " is " + to_text(f) +
                                        ", expected a finite value");
            samples.source_everywhere[p] = f;
        }
    }
    if constexpr (scene::has_conductivity_member<Scene, Scalar, Dim>) {
        if (conductive) {
            samples.conductivity.resize(np);
#pragma omp parallel for schedule(static)
            for (std::int64_t p = 0; p < np_i; ++p) {
                const auto at = particles.point(static_cast<std::size_t>(p));
                const Scalar k = scene::conductivity_at(scene, at);
                if (!(k > Scalar(0)) || !math::isfinite(k))
                    failure.record(p, 1, "assemble_poisson: conductivity at particle " + std::to_string(p) + " " +
                                             point_text(at) + " is " + to_text(k) +
                                             ", expected a positive finite value");
                samples.conductivity[static_cast<std::size_t>(p)] = k;
            }
            failure.rethrow();
        }
    }
    return samples;
}

/// A Neumann problem on every wall has a solution only when ∫ f dV = ∮ g_N dS (the source
/// is carried out through the walls): checked by quadrature over the particles, the unit
/// box's lattice with trapezoidal weights (each coordinate on a wall halves the volume and
/// the wall area), another layout with volume Δx^d and wall area Δx^(d−1) per particle.
template <class Scalar, int Dim, class Scene, class Flux, class Normal>
void check_balance(const particle_set<Scalar, Dim>& particles, const Scene& scene, Flux conductive_flux,
                   Normal wall_normal, double tolerance)
{
    const Scalar dx = particles.spacing();
    const bool unit_box = particles.np() > 0;
    double volume_integral = 0.0, surface_integral = 0.0, magnitude = 0.0;
    for (std::size_t p = 0; p < particles.size(); ++p) {
        const auto x = particles.point(p);
        double weight = 1.0;
        for (int a = 0; a < Dim; ++a) weight *= static_cast<double>(dx);
        if (particles.has_volumes()) weight = static_cast<double>(particles.volumes()[p]);
        if (unit_box)
            for (std::size_t a = 0; a < Dim; ++a)
                if (x[a] == Scalar(0) || x[a] == Scalar(1)) weight *= 0.5;
        const double f = static_cast<double>(scene::source_at(scene, x)) * weight;
        volume_integral += f;
        magnitude += std::abs(f);
        if (!particles.is_boundary(p)) continue;
        auto flux_through = [&](const point<Scalar, Dim>& n, double area) {
            const double g = static_cast<double>(conductive_flux(x, n)) * area;
            surface_integral += g;
            magnitude += std::abs(g);
        };
        double area = 1.0;
        for (int a = 0; a + 1 < Dim; ++a) area *= static_cast<double>(dx);
        if (particles.has_volumes()) // a wall particle's share of the wall: V^((d−1)/d)
            area = std::pow(static_cast<double>(particles.volumes()[p]), double(Dim - 1) / double(Dim));
        if (!unit_box) {
            flux_through(wall_normal(p), area);
            continue;
        }
        for (std::size_t a = 0; a < Dim; ++a) { // each wall the particle lies on
            if (x[a] != Scalar(0) && x[a] != Scalar(1)) continue;
            point<Scalar, Dim> n{};
            n[a] = x[a] == Scalar(0) ? Scalar(-1) : Scalar(1);
            double wall_area = area;
            for (std::size_t b = 0; b < Dim; ++b)
                if (b != a && (x[b] == Scalar(0) || x[b] == Scalar(1))) wall_area *= 0.5;
            flux_through(n, wall_area);
        }
    }
    const double imbalance = volume_integral - surface_integral;
    if (!(std::abs(imbalance) <= tolerance * magnitude))
        throw invalid_parameter("assemble_poisson: scene '" + scene.name() +
                                "' asks for the mean-zero normalisation but its data do not balance: integral of f = " +
                                to_text(volume_integral) + ", flux through the walls = " + to_text(surface_integral) +
                                ", imbalance " + to_text(imbalance) + " (" + to_text(std::abs(imbalance) / magnitude) +
                                " of their magnitude, expected at most " + to_text(tolerance) + ")");
}

} // namespace sphaml::sph::detail
