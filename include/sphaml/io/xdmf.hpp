#pragma once
/// \file
/// An XDMF 3 sidecar that lets ParaView open particle fields stored in an HDF5 file.

#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "../core/error.hpp"
#include "atomic_file.hpp"

namespace sphaml::io {

/// One particle set in the HDF5 file: its group holds 1-D datasets x, y (, z) and the fields.
struct xdmf_grid {
    /// Grid name shown in ParaView.
    std::string name;
    std::string group; ///< absolute group path of the fields inside the HDF5 file
    /// Number of particles: the length of every dataset.
    std::int64_t points = 0;
    /// Names of the datasets in `group` shown as node attributes (double values).
    std::vector<std::string> fields;
    std::string geometry; ///< group holding x, y (and z); empty: the same group
    int dimension = 2;    ///< 2: geometry X_Y, 3: X_Y_Z
};

namespace detail {
/// The Grid element of one particle set, its datasets in `h5_name`.
inline std::string xdmf_grid_text(const xdmf_grid& g, const std::string& h5_name, const std::string& time)
{
    std::ostringstream f;
    const std::string n = std::to_string(g.points);
    auto item = [&](const std::string& group, const std::string& field) {
        return "<DataItem Dimensions=\"" + n + "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" + h5_name +
               ":" + group + "/" + field + "</DataItem>";
    };
    const std::string& geo = g.geometry.empty() ? g.group : g.geometry;
    f << "   <Grid Name=\"" << g.name << "\" GridType=\"Uniform\">\n";
    if (!time.empty()) f << "    <Time Value=\"" << time << "\"/>\n";
    f << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\" NodesPerElement=\"1\"/>\n"
      << "    <Geometry GeometryType=\"" << (g.dimension == 3 ? "X_Y_Z" : "X_Y") << "\">\n     " << item(geo, "x")
      << "\n     " << item(geo, "y") << "\n";
    if (g.dimension == 3) f << "     " << item(geo, "z") << "\n";
    f << "    </Geometry>\n";
    for (const auto& field : g.fields)
        f << "    <Attribute Name=\"" << field << "\" AttributeType=\"Scalar\" Center=\"Node\">\n     "
          << item(g.group, field) << "\n    </Attribute>\n";
    f << "   </Grid>\n";
    return f.str();
}

/// A collection of `grids` ("Spatial", or "Temporal" with one time per grid) into `path`.
inline void write_xdmf_collection(const std::string& path, const std::string& h5_name,
                                  const std::vector<xdmf_grid>& grids, const std::vector<double>* times)
{
    std::ostringstream f;
    f << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
      << "  <Grid Name=\"" << (times ? "steps" : "runs") << "\" GridType=\"Collection\" CollectionType=\""
      << (times ? "Temporal" : "Spatial") << "\">\n";
    for (std::size_t k = 0; k < grids.size(); ++k) {
        std::string time;
        if (times) {
            std::ostringstream t;
            t.precision(17);
            t << (*times)[k];
            time = t.str();
        }
        f << xdmf_grid_text(grids[k], h5_name, time);
    }
    f << "  </Grid>\n </Domain>\n</Xdmf>\n";
    write_file_atomically(path, f.str(), "xdmf");
}
} // namespace detail

/// Writes `path` referencing `h5_name` (a path relative to the XDMF file), through a
/// temporary file renamed at the end, so a failed write leaves no partial sidecar.
/// \throws io_error when the file cannot be written
inline void write_xdmf(const std::string& path, const std::string& h5_name, const std::vector<xdmf_grid>& grids)
{
    detail::write_xdmf_collection(path, h5_name, grids, nullptr);
}

/// As write_xdmf, the grids as the steps of a time series (ParaView plays them as an
/// animation): grid k at time times[k].
/// \throws invalid_parameter when times has not one value per grid; io_error when the file
///         cannot be written
inline void write_xdmf_series(const std::string& path, const std::string& h5_name, const std::vector<xdmf_grid>& grids,
                              const std::vector<double>& times)
{
    if (times.size() != grids.size())
        throw invalid_parameter("write_xdmf_series: " + std::to_string(times.size()) + " times for " +
                                std::to_string(grids.size()) + " grids, expected one per grid");
    detail::write_xdmf_collection(path, h5_name, grids, &times);
}

} // namespace sphaml::io
