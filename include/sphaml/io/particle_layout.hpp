#pragma once
/// \file
/// A particle file's table as a layout and a scene: the particle set (positions, wall flags,
/// normals, volumes, smoothing lengths) and the per-particle data of the problem (source, wall
/// values, Neumann flags and fluxes, conductivity, exact solution).

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <unordered_map>
#include <vector>

#include "../core/error.hpp"
#include "../sph/particle_set.hpp"
#include "particle_table.hpp"

namespace sphaml::io {

/// Which arrays of a particle file hold what. Positions are x, y (, z); a vector array is its
/// components `NAME_x`, `NAME_y` (, `NAME_z`). Only the positions and `dirichlet` are required.
struct particle_array_names {
    std::string x = "x"; ///< position x
    std::string y = "y"; ///< position y
    std::string z = "z"; ///< position z (3D)
    std::string dirichlet = "dirichlet";   ///< flag 0/1: a wall particle (a value, no unknown unless Neumann)
    std::string neumann = "neumann";       ///< flag 0/1 at wall particles: a Neumann condition (optional)
    std::string sensor = "sensor";         ///< flag 0/1: a sensor particle (optional)
    std::string value = "value";           ///< Dirichlet value g at wall particles (optional: 0)
    std::string source = "source";         ///< f = ∇·(k∇Ψ) (optional: 0)
    std::string flux = "flux";             ///< g_N = ∂Ψ/∂n at Neumann particles
    std::string normal = "normal";         ///< outward unit normal `normal_x` … at Neumann particles
    std::string conductivity = "k";        ///< k (optional: no conductivity)
    std::string volume = "volume";         ///< V_i (optional)
    std::string smoothing_length = "h";    ///< h_i (optional)
    std::string exact = "exact";           ///< the exact Ψ, for the error (optional)
};

/// The particle set of a table: positions, the `dirichlet` flags, the normals where Neumann
/// particles are flagged, and volumes and smoothing lengths where present.
/// \param t        the table
/// \param names    which arrays hold what
/// \param spacing  the mean spacing Δx; 0: the mean of V_i^(1/Dim) (the volumes are then needed)
/// \param what     the file's name, for messages
/// \throws io_error for a missing position or flag array, a flag array that is not 0/1, a value
///         that is not finite, or no spacing to be had
/// \throws invalid_particles as particle_set's constructor and setters
template <int Dim>
sph::particle_set<double, Dim> particles_from_table(const particle_table& t, const particle_array_names& names = {},
                                                    double spacing = 0.0, const std::string& what = "particles")
{
    t.require_finite(what);
    const std::array<const std::string*, 3> axes{&names.x, &names.y, &names.z};
    typename sph::particle_set<double, Dim>::coordinates_type coords;
    for (std::size_t a = 0; a < Dim; ++a) coords[a] = t.column(*axes[a], what);
    auto flags_of = [&](const std::string& name) {
        std::vector<bool> f;
        if (!t.has(name)) return f;
        t.require_flags(name, what);
        for (const double v : t.column(name)) f.push_back(v != 0.0);
        return f;
    };
    const std::vector<bool> wall = flags_of(names.dirichlet);
    if (wall.empty()) (void)t.column(names.dirichlet, what); // names the missing flag array
    const bool volumes = t.has(names.volume);
    if (!(spacing > 0.0)) {
        if (!volumes)
            throw io_error(what + ": no spacing given and no '" + names.volume + "' array to take the mean spacing from");
        double sum = 0.0;
        for (const double v : t.column(names.volume)) sum += std::pow(v, 1.0 / Dim);
        spacing = sum / static_cast<double>(t.size());
    }
    sph::particle_set<double, Dim> p(std::move(coords), wall, spacing, flags_of(names.sensor));
    if (volumes) p.set_volumes(t.column(names.volume));
    if (t.has(names.smoothing_length)) p.set_smoothing_lengths(t.column(names.smoothing_length));
    const std::vector<bool> neumann = flags_of(names.neumann);
    if (!neumann.empty() && t.has(names.normal + "_x")) {
        typename sph::particle_set<double, Dim>::coordinates_type n;
        static const char* suffix[] = {"_x", "_y", "_z"};
        for (std::size_t a = 0; a < Dim; ++a) n[a] = t.column(names.normal + suffix[a], what);
        for (std::size_t i = 0; i < t.size(); ++i) // set_normals checks the boundary particles' only
            if (!neumann[i] || !wall[i])
                for (std::size_t a = 0; a < Dim; ++a) n[a][i] = a == 0 ? 1.0 : 0.0;
        p.set_normals(std::move(n));
    }
    return p;
}

/// The problem a table holds, as a scene: f, g, the Neumann flags and fluxes, k and the exact
/// Ψ per particle, looked up by the particle's position (the assembly asks at the particles'
/// own coordinates; a point that is no particle of the table is an invalid_parameter).
template <int Dim>
class table_scene {
public:
    /// A point.
    using point = std::array<double, static_cast<std::size_t>(Dim)>;

    /// \throws io_error for a missing position array, or a Neumann flag without fluxes
    /// \throws invalid_particles for two particles at one position
    table_scene(const particle_table& t, const particle_array_names& names = {}, std::string name = "particle file")
        : name_(std::move(name))
    {
        const std::array<const std::string*, 3> axes{&names.x, &names.y, &names.z};
        std::array<const std::vector<double>*, Dim> c{};
        for (std::size_t a = 0; a < Dim; ++a) c[a] = &t.column(*axes[a], name_);
        auto optional = [&](const std::string& n, std::vector<double>& out) {
            if (t.has(n)) out = t.column(n);
            return t.has(n);
        };
        optional(names.source, source_);
        optional(names.value, value_);
        has_k_ = optional(names.conductivity, k_);
        has_exact_ = optional(names.exact, exact_);
        if (t.has(names.neumann)) {
            t.require_flags(names.neumann, name_);
            neumann_ = t.column(names.neumann);
            flux_ = t.column(names.flux, name_);
        }
        index_.reserve(t.size());
        for (std::size_t i = 0; i < t.size(); ++i) {
            point x{};
            for (std::size_t a = 0; a < Dim; ++a) x[a] = (*c[a])[i];
            const auto [it, fresh] = index_.emplace(x, i);
            if (!fresh)
                throw invalid_particles(name_ + ": particles " + std::to_string(it->second) + " and " +
                                        std::to_string(i) + " are at the same position");
        }
    }

    /// f at the particle at x.
    double source(const point& x) const { return at(source_, x, 0.0); }
    /// g at the wall particle at x.
    double boundary_value(const point& x) const { return at(value_, x, 0.0); }
    /// k at the particle at x.
    double conductivity(const point& x) const { return at(k_, x, 1.0); }
    /// Whether the table gave k.
    bool has_conductivity() const { return has_k_; }
    /// Whether the table gave the exact Ψ.
    bool has_exact() const { return has_exact_; }
    /// Ψ at the particle at x.
    double exact(const point& x) const { return at(exact_, x, 0.0); }
    /// Whether the wall particle at x carries a Neumann condition.
    bool is_neumann(const point& x) const { return !neumann_.empty() && neumann_[index_of(x)] != 0.0; }
    /// g_N = ∂Ψ/∂n at the Neumann particle at x (the table's flux; n is the particle's normal).
    double normal_flux(const point& x, const point& /*n*/) const { return flux_.empty() ? 0.0 : flux_[index_of(x)]; }
    /// The name given at construction.
    std::string name() const { return name_; }

private:
    struct point_hash {
        std::size_t operator()(const point& x) const
        {
            std::uint64_t h = 1469598103934665603ull;
            for (const double v : x) {
                std::uint64_t bits = 0;
                std::memcpy(&bits, &v, sizeof bits);
                h = (h ^ bits) * 1099511628211ull;
            }
            return static_cast<std::size_t>(h);
        }
    };
    std::size_t index_of(const point& x) const
    {
        const auto it = index_.find(x);
        if (it == index_.end()) {
            std::string where;
            for (std::size_t a = 0; a < Dim; ++a) where += (a ? ", " : "") + to_text(x[a]);
            throw invalid_parameter(name_ + ": (" + where + ") is not a particle of the file");
        }
        return it->second;
    }
    double at(const std::vector<double>& v, const point& x, double absent) const
    {
        const std::size_t i = index_of(x);
        return v.empty() ? absent : v[i];
    }

    std::string name_;
    std::vector<double> source_, value_, k_, exact_, neumann_, flux_;
    bool has_k_ = false, has_exact_ = false;
    std::unordered_map<point, std::size_t, point_hash> index_;
};

} // namespace sphaml::io
