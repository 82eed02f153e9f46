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

/// Writes `path` referencing `h5_name` (a path relative to the XDMF file), through a
/// temporary file renamed at the end, so a failed write leaves no partial sidecar.
/// \throws io_error when the file cannot be written
inline void write_xdmf(const std::string& path, const std::string& h5_name, const std::vector<xdmf_grid>& grids)
{
    std::ostringstream f;
    f << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
      << "  <Grid Name=\"runs\" GridType=\"Collection\" CollectionType=\"Spatial\">\n";
    for (const auto& g : grids) {
        const std::string n = std::to_string(g.points);
        auto item = [&](const std::string& group, const std::string& field) {
            return "<DataItem Dimensions=\"" + n + "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" +
                   h5_name + ":" + group + "/" + field + "</DataItem>";
        };
        const std::string& geo = g.geometry.empty() ? g.group : g.geometry;
        f << "   <Grid Name=\"" << g.name << "\" GridType=\"Uniform\">\n"
          << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\" NodesPerElement=\"1\"/>\n"
          << "    <Geometry GeometryType=\"" << (g.dimension == 3 ? "X_Y_Z" : "X_Y") << "\">\n     "
          << item(geo, "x") << "\n     " << item(geo, "y") << "\n";
        if (g.dimension == 3) f << "     " << item(geo, "z") << "\n";
        f << "    </Geometry>\n";
        for (const auto& field : g.fields)
            f << "    <Attribute Name=\"" << field << "\" AttributeType=\"Scalar\" Center=\"Node\">\n     "
              << item(g.group, field) << "\n    </Attribute>\n";
        f << "   </Grid>\n";
    }
    f << "  </Grid>\n </Domain>\n</Xdmf>\n";
    write_file_atomically(path, f.str(), "xdmf");
}

} // namespace sphaml::io
