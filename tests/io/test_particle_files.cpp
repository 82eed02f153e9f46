// Particle files: every format round-trips a table (bit for bit for the binary ones and for
// CSV's shortest exact numbers), reads the variants other codes write, and refuses bad files
// with one named io_error each.

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>

#include <sphaml/io/csv.hpp>
#include <sphaml/io/particle_hdf5.hpp>
#include <sphaml/io/vtk_legacy.hpp>

using namespace sphaml;
using Catch::Matchers::Contains;

namespace {

std::string temp(const std::string& name) { return (std::filesystem::temp_directory_path() / name).string(); }

// Values that need every bit: thirds, tiny and huge magnitudes, negative zero, integers.
io::particle_table sample_table(bool with_z)
{
    io::particle_table t;
    std::vector<double> x, y, z, flag, value;
    for (int i = 0; i < 37; ++i) {
        x.push_back(i / 3.0);
        y.push_back(std::sin(i * 0.7) * 1e-300 + (i % 5 == 0 ? 1e300 : 0.0));
        z.push_back(i == 3 ? -0.0 : std::exp(-i * 0.1));
        flag.push_back(i % 2);
        value.push_back(std::nextafter(1.0, 2.0) * i);
    }
    t.add("x", x);
    t.add("y", y);
    if (with_z) t.add("z", z);
    t.add("dirichlet", flag);
    t.add("value", value);
    return t;
}

bool bitwise_equal(const std::vector<double>& a, const std::vector<double>& b)
{
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

void require_same(const io::particle_table& written, const io::particle_table& read)
{
    for (const auto& name : written.names()) {
        INFO("array " << name);
        REQUIRE(read.has(name));
        CHECK(bitwise_equal(written.column(name), read.column(name)));
    }
}

} // namespace

TEST_CASE("every particle format round-trips a table bit for bit", "[io][particles]")
{
    const auto t = sample_table(true);
    io::write_csv(temp("sphaml_rt.csv"), t);
    require_same(t, io::read_csv(temp("sphaml_rt.csv")));
    for (const auto encoding : {io::vtk_encoding::binary, io::vtk_encoding::ascii}) {
        io::write_vtk_legacy(temp("sphaml_rt.vtk"), t, encoding);
        require_same(t, io::read_vtk_legacy(temp("sphaml_rt.vtk")));
    }
    io::write_pysph(temp("sphaml_rt_pysph.h5"), t, "fluid");
    require_same(t, io::read_pysph(temp("sphaml_rt_pysph.h5")));
    CHECK(io::pysph_particle_types(temp("sphaml_rt_pysph.h5")) == std::vector<std::string>{"fluid"});
    io::write_h5part(temp("sphaml_rt.h5part"), t);
    require_same(t, io::read_h5part(temp("sphaml_rt.h5part")));
    // a 2D table gets z = 0 in VTK's three-component points
    const auto flat = sample_table(false);
    io::write_vtk_legacy(temp("sphaml_rt2.vtk"), flat);
    const auto back = io::read_vtk_legacy(temp("sphaml_rt2.vtk"));
    require_same(flat, back);
    CHECK(back.column("z") == std::vector<double>(flat.size(), 0.0));
    CHECK_FALSE(std::filesystem::exists(temp("sphaml_rt.csv.tmp")));
}

TEST_CASE("legacy VTK as other codes write it: float points, vectors, field data, cells, version 5.1",
          "[io][particles]")
{
    const std::string ascii = "# vtk DataFile Version 2.0\n"
                              "Case_0001 (DualSPHysics PartVTK)\n"
                              "ASCII\n"
                              "DATASET POLYDATA\n"
                              "FIELD FieldData 1\nTIME 1 1 double\n0.5\n"
                              "POINTS 3 float\n0 0 0  0.5 0 0  1 1 0\n"
                              "VERTICES 3 6\n1 0\n1 1\n1 2\n"
                              "POINT_DATA 3\n"
                              "SCALARS Rhop float\nLOOKUP_TABLE default\n1000 1001 999.5\n"
                              "VECTORS Vel float\n1 0 0 0 1 0 0 0 1\n"
                              "FIELD FieldData 1\nType 1 3 int\n0 1 1\n";
    const auto t = io::parse_vtk_legacy(ascii, "dualsphysics.vtk");
    CHECK(t.size() == 3);
    CHECK(t.column("x") == std::vector<double>{0.0, 0.5, 1.0});
    CHECK(t.column("Rhop") == std::vector<double>{1000.0, 1001.0, 999.5});
    CHECK(t.column("Vel_y") == std::vector<double>{0.0, 1.0, 0.0});
    CHECK(t.column("Type") == std::vector<double>{0.0, 1.0, 1.0});
    CHECK_FALSE(t.has("TIME")); // dataset field data, not per point

    const std::string v51 = "# vtk DataFile Version 5.1\nvtk output\nASCII\nDATASET UNSTRUCTURED_GRID\n"
                            "POINTS 2 double\n0 0 0 1 0 0\n"
                            "CELLS 3 2\nOFFSETS vtktypeint64\n0 1 2\nCONNECTIVITY vtktypeint64\n0 1\n"
                            "CELL_TYPES 2\n1\n1\n"
                            "CELL_DATA 2\nSCALARS cellid int 1\nLOOKUP_TABLE default\n7 8\n"
                            "POINT_DATA 2\nSCALARS h double 1\nLOOKUP_TABLE default\n0.1 0.2\n";
    const auto u = io::parse_vtk_legacy(v51, "v51.vtk");
    CHECK(u.column("h") == std::vector<double>{0.1, 0.2});
    CHECK_FALSE(u.has("cellid"));
}

TEST_CASE("CSV as people write it: CRLF, blanks, a BOM, comments, signs and exponents", "[io][particles]")
{
    const auto t = io::parse_csv("\xEF\xBB\xBF# made by hand\r\n x , y,flag\r\n1, +2.5e-1 ,0\r\n\r\n-3,4E2,1\r\n", "hand.csv");
    CHECK(t.names() == std::vector<std::string>{"x", "y", "flag"});
    CHECK(t.column("y") == std::vector<double>{0.25, 400.0});
    CHECK_NOTHROW(t.require_flags("flag"));
}

TEST_CASE("bad particle files give one named io_error each", "[io][particles][errors]")
{
    // CSV
    CHECK_THROWS_WITH(io::parse_csv("", "e.csv"), Contains("no header line"));
    CHECK_THROWS_WITH(io::parse_csv("x,y\n1,2\n3\n", "short.csv"), Contains("line 3 has 1 fields, expected 2"));
    CHECK_THROWS_WITH(io::parse_csv("x,y\n1,abc\n", "word.csv"), Contains("line 2, array 'y': 'abc' is not a number"));
    CHECK_THROWS_WITH(io::parse_csv("1,2\n", "nohead.csv"), Contains("expected a header line"));
    CHECK_THROWS_WITH(io::parse_csv("x,x\n1,2\n", "dup.csv"), Contains("array 'x' given twice"));
    CHECK_THROWS_WITH(io::read_csv(temp("sphaml_no_such_file.csv")), Contains("cannot open"));
    const auto nan_table = io::parse_csv("x,y\n1,nan\n", "nan.csv");
    CHECK_THROWS_WITH(nan_table.require_finite("nan.csv"), Contains("array 'y' has nan at particle 0"));
    const auto flags = io::parse_csv("x,dirichlet\n1,0\n2,2\n", "flags.csv");
    CHECK_THROWS_WITH(flags.require_flags("dirichlet", "flags.csv"), Contains("has 2.000000 at particle 1, expected 0 or 1"));
    CHECK_THROWS_WITH(flags.column("volume", "flags.csv"), Contains("no array 'volume' (present: x, dirichlet)"));

    // legacy VTK
    const auto t = sample_table(true);
    const std::string good = io::format_vtk_legacy(t, io::vtk_encoding::binary);
    CHECK_THROWS_WITH(io::parse_vtk_legacy(good.substr(0, good.size() / 2), "cut.vtk"), Contains("truncated"));
    CHECK_THROWS_WITH(io::parse_vtk_legacy("hello\n", "hello.vtk"), Contains("not a legacy VTK file"));
    CHECK_THROWS_WITH(io::parse_vtk_legacy("# vtk DataFile Version 3.0\nt\nASCII\nDATASET STRUCTURED_POINTS\n", "sp.vtk"),
                      Contains("dataset 'STRUCTURED_POINTS'"));
    CHECK_THROWS_WITH(io::parse_vtk_legacy("# vtk DataFile Version 3.0\nt\nASCII\nDATASET POLYDATA\n"
                                           "POINTS 2 quaternion\n",
                                           "type.vtk"),
                      Contains("data type 'quaternion'"));
    CHECK_THROWS_WITH(io::parse_vtk_legacy("# vtk DataFile Version 3.0\nt\nASCII\nDATASET POLYDATA\n"
                                           "POINTS 2 double\n0 0 0 1 0 0\nPOINT_DATA 3\n",
                                           "len.vtk"),
                      Contains("POINT_DATA 3 for 2 points"));
    CHECK_THROWS_WITH(io::parse_vtk_legacy("# vtk DataFile Version 3.0\nt\nASCII\nDATASET POLYDATA\n"
                                           "POINTS 2 double\n0 0 0 1 0 0\nPOINT_DATA 2\nSCALARS h double\n"
                                           "LOOKUP_TABLE default\n0.1\n",
                                           "few.vtk"),
                      Contains("truncated"));
    CHECK_THROWS_WITH(io::parse_vtk_legacy("# vtk DataFile Version 3.0\nt\nASCII\nDATASET POLYDATA\nSPLINES 3\n",
                                           "kw.vtk"),
                      Contains("unknown keyword 'SPLINES'"));

    // HDF5 layouts
    io::write_h5part(temp("sphaml_bad.h5part"), t);
    CHECK_THROWS_WITH(io::read_h5part(temp("sphaml_bad.h5part"), 4), Contains("no group Step#4 (present: Step#0)"));
    CHECK_THROWS_WITH(io::read_pysph(temp("sphaml_bad.h5part")), Contains("no /particles group"));
    io::write_pysph(temp("sphaml_bad_pysph.h5"), t, "fluid");
    CHECK_THROWS_WITH(io::read_pysph(temp("sphaml_bad_pysph.h5"), "solid"),
                      Contains("no particle type 'solid' (present: fluid)"));
    {
        io::file f(temp("sphaml_bad_len.h5"), io::file::mode::create);
        const auto arrays = f.root().create_group("particles").create_group("fluid").create_group("arrays");
        arrays.write("x", std::vector<double>{0.0, 1.0});
        arrays.write("y", std::vector<double>{0.0});
        f.close();
    }
    CHECK_THROWS_WITH(io::read_pysph(temp("sphaml_bad_len.h5")), Contains("array 'y' has 1 values, expected 2"));
    CHECK_THROWS_WITH(io::read_h5part(temp("sphaml_no_such_file.h5")), Contains("cannot open"));
}
