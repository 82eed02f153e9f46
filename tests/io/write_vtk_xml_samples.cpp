// Writes the files the ParaView check opens (paraview_reads_vtk_xml.py): one table as a .vtu and
// a .vtp in every encoding of io::write_vtk_xml, and the same table as expected.csv, whose
// shortest exact numbers the script compares with what ParaView reads, bit for bit.
//
//     write_vtk_xml_samples DIR

#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include <sphaml/io/csv.hpp>
#include <sphaml/io/vtk_xml.hpp>

int main(int argc, char** argv)
{
    if (argc != 2) {
        std::fprintf(stderr, "usage: write_vtk_xml_samples DIR\n");
        return 2;
    }
    const std::string dir = argv[1];
    try {
        sphaml::io::particle_table t;
        std::vector<double> x, y, z, dirichlet, psi;
        for (int i = 0; i < 37; ++i) { // values that need every bit, as in test_particle_files.cpp
            x.push_back(i / 3.0);
            y.push_back(std::sin(i * 0.7) * 1e-300 + (i % 5 == 0 ? 1e300 : 0.0));
            z.push_back(i == 3 ? -0.0 : std::exp(-i * 0.1));
            dirichlet.push_back(i % 2);
            psi.push_back(std::nextafter(1.0, 2.0) * i);
        }
        t.add("x", x);
        t.add("y", y);
        t.add("z", z);
        t.add("dirichlet", dirichlet);
        t.add("psi", psi);
        sphaml::io::write_csv(dir + "/expected.csv", t);
        using sphaml::io::vtk_xml_encoding;
        const std::pair<vtk_xml_encoding, const char*> encodings[] = {{vtk_xml_encoding::ascii, "ascii"},
                                                                      {vtk_xml_encoding::binary, "binary"},
                                                                      {vtk_xml_encoding::appended_raw, "appended_raw"},
                                                                      {vtk_xml_encoding::appended_base64, "appended_base64"}};
        for (const auto& [encoding, name] : encodings) {
            sphaml::io::write_vtk_xml(dir + "/" + name + ".vtu", t, sphaml::io::vtk_xml_kind::unstructured_grid, encoding);
            sphaml::io::write_vtk_xml(dir + "/" + name + ".vtp", t, sphaml::io::vtk_xml_kind::poly_data, encoding);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "write_vtk_xml_samples: %s\n", e.what());
        return 1;
    }
    return 0;
}
