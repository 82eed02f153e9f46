#pragma once
/// \file
/// Particle tables in the HDF5 layouts of particle codes: PySPH's (`/particles/TYPE/arrays/PROP`,
/// one group per particle type) and H5Part's (`/Step#N/PROP`, one group per time step), through the HDF5 C library (sphaml::io).

#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "../core/error.hpp"
#include "hdf5_file.hpp"
#include "particle_table.hpp"

namespace sphaml::io {

namespace detail {
/// Every 1-D dataset of a group as a column, in the group's (alphabetical) order.
inline particle_table read_group_arrays(const group& g, const std::string& where)
{
    particle_table table;
    for (const auto& name : g.children()) {
        auto values = g.read<double>(name);
        if (table.size() > 0 && values.size() != table.size())
            throw io_error(where + ": array '" + name + "' has " + std::to_string(values.size()) + " values, expected " +
                           std::to_string(table.size()) + " (one per particle)");
        table.add(name, std::move(values));
    }
    if (table.names().empty()) throw io_error(where + ": no arrays in " + g.path());
    return table;
}

} // namespace detail

/// Writes an HDF5 file through a temporary renamed at the end, `fill(root)` writing into its
/// root group, so a failed write leaves no half-written file.
/// \param path  the file
/// \param what  the writer's name, for the message
/// \param fill  writes the contents
/// \throws io_error when the file cannot be written or renamed
template <class Fill>
void write_hdf5_atomically(const std::string& path, const std::string& what, Fill fill)
{
    const std::string tmp = path + ".tmp";
    try {
        file f(tmp, file::mode::create);
        fill(f.root());
        f.close();
    } catch (...) {
        std::error_code ignored;
        std::filesystem::remove(tmp, ignored);
        throw;
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw io_error(what + ": cannot rename " + tmp + " to " + path + ": " + ec.message());
}

/// The particle types of a PySPH file (the groups under /particles).
/// \throws io_error when the file cannot be opened or has no /particles group
inline std::vector<std::string> pysph_particle_types(const std::string& path)
{
    const file f(path, file::mode::read);
    if (!f.root().has("particles")) throw io_error("pysph " + path + ": no /particles group (not a PySPH file)");
    return f.root().open_group("particles").children();
}

/// Reads one particle type of a PySPH HDF5 file, every array of `/particles/TYPE/arrays`.
/// \param path  the file
/// \param type  the particle type; empty: the file's only one
/// \throws io_error when the file, the type or its arrays are missing (naming the types
///         present), or the arrays' lengths differ
inline particle_table read_pysph(const std::string& path, const std::string& type = "")
{
    const std::string where = "pysph " + path;
    const auto types = pysph_particle_types(path);
    std::string list;
    for (const auto& t : types) list += (list.empty() ? "" : ", ") + t;
    std::string chosen = type;
    if (chosen.empty()) {
        if (types.size() != 1)
            throw io_error(where + ": " + std::to_string(types.size()) + " particle types (" + list +
                           "), name the one to read");
        chosen = types.front();
    }
    const file f(path, file::mode::read);
    const group particles = f.root().open_group("particles");
    if (!particles.has(chosen)) throw io_error(where + ": no particle type '" + chosen + "' (present: " + list + ")");
    const group t = particles.open_group(chosen);
    if (!t.has("arrays")) throw io_error(where + ": particle type '" + chosen + "' has no arrays group");
    return detail::read_group_arrays(t.open_group("arrays"), where);
}

/// Writes the table as a PySPH HDF5 file with one particle type: `/particles/TYPE/arrays/COLUMN`,
/// and /solver_data with t = 0, dt = 0, count = 0.
/// \throws io_error when the file cannot be written
inline void write_pysph(const std::string& path, const particle_table& table, const std::string& type = "fluid")
{
    write_hdf5_atomically(path, "pysph", [&](const group& root) {
        const group arrays = root.create_group("particles").create_group(type).create_group("arrays");
        for (const auto& name : table.names()) arrays.write(name, table.column(name));
        const group solver = root.create_group("solver_data");
        solver.attribute("t", 0.0);
        solver.attribute("dt", 0.0);
        solver.attribute("count", std::int64_t{0});
    });
}

/// Reads time step `step` of an H5Part file, every dataset of `/Step#STEP`.
/// \throws io_error when the file or the step is missing (naming the steps present), or the
///         arrays' lengths differ
inline particle_table read_h5part(const std::string& path, std::int64_t step = 0)
{
    const std::string where = "h5part " + path;
    const file f(path, file::mode::read);
    const std::string name = "Step#" + std::to_string(step);
    if (!f.root().has(name)) {
        std::string list;
        for (const auto& c : f.root().children()) list += (list.empty() ? "" : ", ") + c;
        throw io_error(where + ": no group " + name + " (present: " + (list.empty() ? "none" : list) + ")");
    }
    return detail::read_group_arrays(f.root().open_group(name), where);
}

/// Writes the table as an H5Part file with one time step, `/Step#0/COLUMN`, and the step's
/// attribute NumParticles.
/// \throws io_error when the file cannot be written
inline void write_h5part(const std::string& path, const particle_table& table)
{
    write_hdf5_atomically(path, "h5part", [&](const group& root) {
        const group step = root.create_group("Step#0");
        step.attribute("NumParticles", static_cast<std::int64_t>(table.size()));
        for (const auto& name : table.names()) step.write(name, table.column(name));
    });
}

} // namespace sphaml::io
