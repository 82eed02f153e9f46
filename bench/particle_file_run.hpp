#pragma once
// sphaml-solve --particles FILE: a user's layout read from a particle file (CSV, legacy VTK,
// VTK XML .vtu / .vtp, PySPH HDF5, H5Part), assembled and solved by the one-call solver, and the
// solution written back in the file's format (--out) and as the study's HDF5 + XDMF (--h5).

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>

#include <sphaml/io/csv.hpp>
#include <sphaml/io/hdf5_file.hpp>
#include <sphaml/io/particle_hdf5.hpp>
#include <sphaml/io/particle_layout.hpp>
#include <sphaml/io/vtk_legacy.hpp>
#include <sphaml/io/vtk_xml.hpp>
#include <sphaml/io/xdmf.hpp>
#include <sphaml/sphaml.hpp>

#include "json_writer.hpp"

namespace sphaml_tools {

/// What --particles runs.
struct particle_file_options {
    std::string path;              // the input file
    std::string format = "auto";   // csv, vtk, vtu, vtp, pysph, h5part, or auto (from the extension)
    std::string pysph_type;        // the PySPH particle type (empty: the only one)
    sphaml::io::particle_array_names names;
    double spacing = 0.0;          // 0: from the volumes
    int dim = 0;                   // 0: 3 when a z array holds a non-zero value, else 2
    std::string laplacian = "lsq2";
    double tol = 0.0;              // 0: the one-call solver's default
    std::string out;               // the solution, in the format of its extension (or --format)
    std::string h5;                // the study's HDF5 + XDMF
    bool json = false;
};

/// csv, vtk, vtu, vtp, pysph or h5part from a file name's extension.
/// \throws sphaml::invalid_parameter for another extension
inline std::string particle_format_of(const std::string& path)
{
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext == ".csv") return "csv";
    if (ext == ".vtk") return "vtk";
    if (ext == ".vtu") return "vtu";
    if (ext == ".vtp") return "vtp";
    if (ext == ".h5part") return "h5part";
    if (ext == ".h5" || ext == ".hdf5") return "pysph";
    throw sphaml::invalid_parameter("sphaml-solve: '" + path +
                                    "' has no particle-file extension (.csv, .vtk, .vtu, .vtp, .h5 / .hdf5 for PySPH, "
                                    ".h5part); name the format with --format");
}

inline sphaml::io::particle_table read_particle_file(const std::string& path, const std::string& format,
                                                     const std::string& pysph_type)
{
    if (format == "csv") return sphaml::io::read_csv(path);
    if (format == "vtk") return sphaml::io::read_vtk_legacy(path);
    if (format == "vtu" || format == "vtp") return sphaml::io::read_vtk_xml(path);
    if (format == "h5part") return sphaml::io::read_h5part(path);
    return sphaml::io::read_pysph(path, pysph_type);
}

inline void write_particle_file(const std::string& path, const std::string& format, const sphaml::io::particle_table& t)
{
    if (format == "csv") sphaml::io::write_csv(path, t);
    else if (format == "vtk") sphaml::io::write_vtk_legacy(path, t);
    else if (format == "vtu") sphaml::io::write_vtk_xml(path, t, sphaml::io::vtk_xml_kind::unstructured_grid);
    else if (format == "vtp") sphaml::io::write_vtk_xml(path, t, sphaml::io::vtk_xml_kind::poly_data);
    else if (format == "h5part") sphaml::io::write_h5part(path, t);
    else sphaml::io::write_pysph(path, t);
}

template <int Dim>
int run_particle_file(const particle_file_options& o, const sphaml::io::particle_table& table, const std::string& format)
{
    using namespace sphaml;
    // a bad file is bad input: exit 2, as a bad option
    auto layout = [&] {
        try {
            return std::pair{io::particles_from_table<Dim>(table, o.names, o.spacing, o.path),
                             io::table_scene<Dim>(table, o.names, o.path)};
        } catch (const io_error& e) {
            throw invalid_parameter(e.what());
        } catch (const invalid_particles& e) {
            throw invalid_parameter(e.what());
        }
    }();
    const auto& particles = layout.first;
    const auto& scene = layout.second;
    sph::linear_system<double, std::int32_t> sys;
    try {
        if (o.laplacian == "brookshaw") sys = sph::assemble_poisson(particles, scene, sph::brookshaw_laplacian<sph::quintic_spline<double, Dim>>{});
        else sys = sph::assemble_poisson(particles, scene, sph::least_squares_laplacian<sph::quintic_spline<double, Dim>>{});
    } catch (const invalid_particles& e) {
        throw invalid_parameter(e.what());
    }
    poisson_solver_options opt;
    if (o.tol > 0.0) opt.tolerance = o.tol;
    std::vector<double> psi;
    const auto report = solve(sys, psi, opt);
    const auto field = sys.full_field(psi);
    double linf = -1.0;
    std::vector<double> error;
    if (scene.has_exact()) {
        const auto e = scene::measure_error(particles, sys, scene, psi);
        linf = e.linf;
        error.resize(field.size());
        for (std::size_t p = 0; p < field.size(); ++p) error[p] = field[p] - scene::exact_at(scene, particles.point(p));
    }
    if (!o.out.empty()) {
        io::particle_table out = table;
        out.add("psi", field);
        if (!error.empty()) out.add("error", error);
        const std::string out_format = o.format == "auto" ? particle_format_of(o.out) : format;
        write_particle_file(o.out, out_format, out);
    }
    if (!o.h5.empty()) { // the study's layout: one group of x, y (, z) and the fields, with its XDMF sidecar
        std::vector<std::string> fields{"psi", "boundary"};
        if (!error.empty()) fields.push_back("error");
        io::write_hdf5_atomically(o.h5, "sphaml-solve", [&](const io::group& root) {
            const auto g = root.create_group("particles");
            static const char* axes[] = {"x", "y", "z"};
            for (int a = 0; a < Dim; ++a) g.write(axes[a], particles.coordinate(a));
            std::vector<double> wall(particles.size());
            for (std::size_t p = 0; p < wall.size(); ++p) wall[p] = particles.is_boundary(p) ? 1.0 : 0.0;
            g.write("psi", field);
            g.write("boundary", wall);
            if (!error.empty()) g.write("error", error);
            g.attribute("status", solver::to_string(report.status));
            g.attribute("iterations", report.iterations);
        });
        io::xdmf_grid grid{std::filesystem::path(o.path).filename().string(), "/particles",
                           static_cast<std::int64_t>(particles.size()), fields, "", Dim};
        io::write_xdmf(std::filesystem::path(o.h5).replace_extension(".xdmf").string(),
                       std::filesystem::path(o.h5).filename().string(), {grid});
    }
    if (o.json) {
        json_object j;
        j.add("file", o.path).add("format", format).add("dim", Dim).add("operator", o.laplacian);
        j.add("particles", static_cast<std::int64_t>(particles.size())).add("unknowns", static_cast<std::int64_t>(sys.unknowns()));
        j.add("status", solver::to_string(report.status)).add("configuration", report.configuration);
        j.add("iterations", report.iterations).add("relative_residual", report.relative_residual);
        if (linf >= 0.0) j.add("linf", linf);
        else j.add_null("linf");
        j.add("message", report.message);
        std::cout << j.str() << "\n";
    } else {
        std::printf("%s (%s, %dD): %zu particles, %d unknowns, %s\n", o.path.c_str(), format.c_str(), Dim,
                    particles.size(), sys.unknowns(), o.laplacian.c_str());
        std::printf("%s by %s after %d iterations, |b-Ax|/|b| = %.3e\n", solver::to_string(report.status),
                    report.configuration.c_str(), report.iterations, report.relative_residual);
        if (linf >= 0.0) std::printf("error: Linf %.6e\n", linf);
        if (!report.message.empty()) std::printf("note: %s\n", report.message.c_str());
    }
    return report.converged() ? 0 : 3;
}

/// Reads the file and runs it in its dimension.
inline int run_particle_file(const particle_file_options& o)
{
    const std::string format = o.format == "auto" ? particle_format_of(o.path) : o.format;
    sphaml::io::particle_table table;
    try {
        table = read_particle_file(o.path, format, o.pysph_type);
    } catch (const sphaml::io_error& e) {
        throw sphaml::invalid_parameter(e.what());
    }
    int dim = o.dim;
    if (dim == 0) {
        dim = 2;
        if (table.has(o.names.z))
            for (const double v : table.column(o.names.z)) dim = v != 0.0 ? 3 : dim;
    }
    return dim == 3 ? run_particle_file<3>(o, table, format) : run_particle_file<2>(o, table, format);
}

} // namespace sphaml_tools
