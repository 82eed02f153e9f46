// Particle files: every format round-trips a table (bit for bit for the binary ones and for
// CSV's shortest exact numbers), reads the variants other codes write, and refuses bad files
// with one named io_error each.

#include <catch2/catch.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>

#include <sphaml/io/csv.hpp>
#include <sphaml/io/particle_hdf5.hpp>
#include <sphaml/io/vtk_legacy.hpp>
#include <sphaml/io/vtk_xml.hpp>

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

// One block of a VTK XML file's appended data as VTK writes it: the byte count (a Header),
// then the values, in the given byte order.
template <class Header, class T>
void append_block(std::string& out, const std::vector<T>& values, bool big_endian)
{
    auto put = [&](auto v) {
        unsigned char raw[sizeof v];
        std::memcpy(raw, &v, sizeof v);
        if (big_endian != (std::endian::native == std::endian::big)) std::reverse(raw, raw + sizeof v);
        out.append(reinterpret_cast<const char*>(raw), sizeof v);
    };
    put(static_cast<Header>(values.size() * sizeof(T)));
    for (const T v : values) put(v);
}

// A PolyData of two points, the point data h given as a DataArray's attributes and text.
std::string vtp_with(const std::string& h_array, const std::string& file_attributes = "")
{
    return "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\"" + file_attributes +
           "><PolyData><Piece NumberOfPoints=\"2\" NumberOfVerts=\"0\">"
           "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">0 0 0 1 0 0</DataArray></Points>"
           "<PointData>" + h_array + "</PointData></Piece></PolyData></VTKFile>";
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

TEST_CASE("VTK XML round-trips a table bit for bit in every encoding, as a .vtu and a .vtp", "[io][particles][vtk_xml]")
{
    const auto t = sample_table(true);
    const auto flat = sample_table(false);
    for (const auto kind : {io::vtk_xml_kind::unstructured_grid, io::vtk_xml_kind::poly_data})
        for (const auto encoding : {io::vtk_xml_encoding::ascii, io::vtk_xml_encoding::binary,
                                    io::vtk_xml_encoding::appended_raw, io::vtk_xml_encoding::appended_base64}) {
            INFO("kind " << static_cast<int>(kind) << ", encoding " << static_cast<int>(encoding));
            const std::string path = temp(kind == io::vtk_xml_kind::poly_data ? "sphaml_rt.vtp" : "sphaml_rt.vtu");
            io::write_vtk_xml(path, t, kind, encoding);
            const auto back = io::read_vtk_xml(path);
            require_same(t, back);
            CHECK(back.names().size() == t.names().size());
            CHECK_FALSE(std::filesystem::exists(path + ".tmp"));
            // a 2D table gets z = 0 in the three-component points
            const auto flat_back = io::parse_vtk_xml(io::format_vtk_xml(flat, kind, encoding), "flat");
            require_same(flat, flat_back);
            CHECK(flat_back.column("z") == std::vector<double>(flat.size(), 0.0));
        }
    // what ParaView needs to draw the particles: a vertex cell each
    const auto vtu = io::format_vtk_xml(t, io::vtk_xml_kind::unstructured_grid, io::vtk_xml_encoding::ascii);
    CHECK_THAT(vtu, Contains("<Piece NumberOfPoints=\"37\" NumberOfCells=\"37\">"));
    CHECK_THAT(vtu, Contains("Name=\"types\" format=\"ascii\">1 1 1"));
    const auto vtp = io::format_vtk_xml(t, io::vtk_xml_kind::poly_data, io::vtk_xml_encoding::ascii);
    CHECK_THAT(vtp, Contains("NumberOfVerts=\"37\""));
    CHECK_THAT(vtp, Contains("Name=\"offsets\" format=\"ascii\">1 2 3"));
    // an empty table is a file of no points
    io::particle_table none;
    none.add("x", {});
    none.add("y", {});
    CHECK(io::parse_vtk_xml(io::format_vtk_xml(none), "none").size() == 0);
}

TEST_CASE("VTK XML as ParaView and the SPH codes write it", "[io][particles][vtk_xml]")
{
    SECTION("ParaView: appended raw data with UInt64 headers, Float32 points, a vector, integer arrays")
    {
        std::string data;
        std::vector<std::size_t> offset;
        offset.push_back(data.size());
        append_block<std::uint64_t>(data, std::vector<double>{0.1, -2.0, 1e300}, false); // psi
        offset.push_back(data.size());
        append_block<std::uint64_t>(data, std::vector<float>{1, 2, 3, 4, 5, 6, 7, 8, 9.5f}, false); // velocity
        offset.push_back(data.size());
        append_block<std::uint64_t>(data, std::vector<std::int32_t>{-7, 0, 2147483647}, false); // id
        offset.push_back(data.size());
        append_block<std::uint64_t>(data, std::vector<std::uint8_t>{0, 1, 255}, false); // vtkGhostType
        offset.push_back(data.size());
        append_block<std::uint64_t>(data, std::vector<float>{0, 0, 0, 0.5f, 0, 0, 1, 1, 0.25f}, false); // points
        offset.push_back(data.size());
        append_block<std::uint64_t>(data, std::vector<std::int64_t>{0, 1, 2}, false); // connectivity
        offset.push_back(data.size());
        append_block<std::uint64_t>(data, std::vector<std::int64_t>{1, 2, 3}, false); // offsets
        offset.push_back(data.size());
        append_block<std::uint64_t>(data, std::vector<std::uint8_t>{1, 1, 1}, false); // types
        offset.push_back(data.size());
        data += std::string("<&\0\x01", 4); // bytes XML would refuse, after the last block
        auto at = [&](int k) { return "offset=\"" + std::to_string(offset[k]) + "\"                   "; };
        const std::string vtu =
            "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
            "  <UnstructuredGrid>\n"
            "    <Piece NumberOfPoints=\"3\"                    NumberOfCells=\"3\"                   >\n"
            "      <PointData Scalars=\"psi\" Vectors=\"velocity\">\n"
            "        <DataArray type=\"Float64\" Name=\"psi\" format=\"appended\" RangeMin=\"-2\" RangeMax=\"1e+300\" " +
            at(0) + ">\n        </DataArray>\n"
            "        <DataArray type=\"Float32\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"appended\" " + at(1) +
            ">\n          <InformationKey name=\"L2_NORM_RANGE\" location=\"vtkDataArray\" length=\"2\">\n"
            "            <Value index=\"0\">\n              3.7416573868\n            </Value>\n"
            "          </InformationKey>\n        </DataArray>\n"
            "        <DataArray type=\"Int32\" Name=\"id\" format=\"appended\" " + at(2) + "/>\n"
            "        <DataArray type=\"UInt8\" Name=\"vtkGhostType\" format=\"appended\" " + at(3) + "/>\n"
            "      </PointData>\n      <CellData>\n      </CellData>\n"
            "      <Points>\n        <DataArray type=\"Float32\" Name=\"Points\" NumberOfComponents=\"3\" format=\"appended\" " +
            at(4) + "/>\n      </Points>\n"
            "      <Cells>\n"
            "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"appended\" " + at(5) + "/>\n"
            "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"appended\" " + at(6) + "/>\n"
            "        <DataArray type=\"UInt8\" Name=\"types\" format=\"appended\" " + at(7) + "/>\n"
            "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n"
            "  <AppendedData encoding=\"raw\">\n   _" + data + "\n  </AppendedData>\n</VTKFile>\n";
        const auto t = io::parse_vtk_xml(vtu, "paraview.vtu");
        CHECK(t.names() == std::vector<std::string>{"x", "y", "z", "psi", "velocity_x", "velocity_y", "velocity_z", "id",
                                                    "vtkGhostType"});
        CHECK(t.column("x") == std::vector<double>{0.0, 0.5, 1.0});
        CHECK(t.column("z") == std::vector<double>{0.0, 0.0, 0.25});
        CHECK(t.column("psi") == std::vector<double>{0.1, -2.0, 1e300});
        CHECK(t.column("velocity_y") == std::vector<double>{2.0, 5.0, 8.0});
        CHECK(t.column("velocity_z") == std::vector<double>{3.0, 6.0, 9.5});
        CHECK(t.column("id") == std::vector<double>{-7.0, 0.0, 2147483647.0});
        CHECK(t.column("vtkGhostType") == std::vector<double>{0.0, 1.0, 255.0});
        CHECK_THROWS_WITH(io::parse_vtk_xml(vtu.substr(0, vtu.size() - 40), "cut.vtu"), Contains("truncated appended data"));
    }
    SECTION("big-endian appended data with UInt32 headers")
    {
        std::string data;
        append_block<std::uint32_t>(data, std::vector<double>{0, 0, 0, 1, 2, 3}, true);
        const std::size_t h = data.size();
        append_block<std::uint32_t>(data, std::vector<std::int16_t>{-300, 300}, true);
        const std::string vtp = "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"BigEndian\">"
                                "<PolyData><Piece NumberOfPoints=\"2\" NumberOfVerts=\"0\">"
                                "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"appended\" offset=\"0\"/></Points>"
                                "<PointData><DataArray type=\"Int16\" Name=\"k\" format=\"appended\" offset=\"" +
                                std::to_string(h) + "\"/></PointData></Piece></PolyData>"
                                "<AppendedData encoding=\"raw\">_" + data + "</AppendedData></VTKFile>";
        const auto t = io::parse_vtk_xml(vtp, "big.vtp");
        CHECK(t.column("y") == std::vector<double>{0.0, 2.0});
        CHECK(t.column("k") == std::vector<double>{-300.0, 300.0});
    }
    SECTION("a binary VTP as VTK's writer makes it in binary mode (SPHinXsys with VTK), DualSPHysics' arrays")
    {
        // base64 of a UInt32 byte count and the little-endian values, from Python's struct and base64
        const std::string vtp =
            "<?xml version=\"1.0\"?>\n"
            "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
            "  <PolyData>\n"
            "    <FieldData>\n"
            "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"binary\">\n"
            "        CAAAAAAAAAAAAOA/\n      </DataArray>\n    </FieldData>\n"
            "    <Piece NumberOfPoints=\"3\" NumberOfVerts=\"3\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
            "      <PointData Scalars=\"Rhop\" Vectors=\"Vel\">\n"
            "        <DataArray type=\"UInt32\" Name=\"Idp\" format=\"binary\">\n          DAAAAAcAAAAIAAAACQAAAA==\n"
            "        </DataArray>\n"
            "        <DataArray type=\"Float32\" Name=\"Vel\" NumberOfComponents=\"3\" format=\"binary\">\n"
            "          JAAAAAAAgD8AAAAAAAAAAAAAAAAAAIA/AAAAAAAAAAAAAAAAAAAgwA==\n        </DataArray>\n"
            "        <DataArray type=\"Float32\" Name=\"Rhop\" format=\"binary\">DAAAAAAAekQAQHpEAOB5RA==</DataArray>\n"
            "        <DataArray type=\"UInt8\" Name=\"Type\" format=\"binary\">AwAAAAABAQ==</DataArray>\n"
            "      </PointData>\n"
            "      <Points>\n"
            "        <DataArray type=\"Float32\" Name=\"Points\" NumberOfComponents=\"3\" format=\"binary\">\n"
            "          JAAAAAAAAAAAAAAAAAAAAAAAAD8AAAAAAAAAAAAAgD8AAIA/AACAPg==\n        </DataArray>\n"
            "      </Points>\n"
            "      <Verts>\n"
            "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"binary\">GAAAAAAAAAAAAAAAAQAAAAAAAAACAAAAAAAAAA==</DataArray>\n"
            "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"binary\">GAAAAAEAAAAAAAAAAgAAAAAAAAADAAAAAAAAAA==</DataArray>\n"
            "      </Verts>\n"
            "    </Piece>\n  </PolyData>\n</VTKFile>\n";
        const auto t = io::parse_vtk_xml(vtp, "dualsphysics.vtp");
        CHECK(t.names() == std::vector<std::string>{"x", "y", "z", "Idp", "Vel_x", "Vel_y", "Vel_z", "Rhop", "Type"});
        CHECK(t.column("x") == std::vector<double>{0.0, 0.5, 1.0});
        CHECK(t.column("z") == std::vector<double>{0.0, 0.0, 0.25});
        CHECK(t.column("Idp") == std::vector<double>{7.0, 8.0, 9.0});
        CHECK(t.column("Vel_z") == std::vector<double>{0.0, 0.0, -2.5});
        CHECK(t.column("Rhop") == std::vector<double>{1000.0, 1001.0, 999.5});
        CHECK(t.column("Type") == std::vector<double>{0.0, 1.0, 1.0});
        CHECK_FALSE(t.has("TimeValue")); // dataset field data, not per point
    }
    SECTION("SPHinXsys' hand-written ASCII VTP, ParaView's ASCII with InformationKey after the numbers")
    {
        const std::string vtp =
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
            " <PolyData>\n<FieldData>\n<DataArray type=\"Float64\"  Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">\n"
            "0.250000000\n </DataArray>\n</FieldData>\n"
            "  <Piece Name =\"WaterBody\" NumberOfPoints=\"2\" NumberOfVerts=\"2\">\n"
            "   <Points>\n    <DataArray Name=\"Position\" type=\"Float32\"  NumberOfComponents=\"3\" format=\"ascii\">\n"
            "    0.5 0.25 0 1 0.75 0 \n    </DataArray>\n   </Points>\n"
            "   <PointData  Vectors=\"vector\">\n"
            "    <DataArray Name=\"Density\" type=\"Float32\" format=\"ascii\">\n    1000 1000.5 \n"
            "     <InformationKey name=\"L2_NORM_RANGE\" location=\"vtkDataArray\" length=\"2\">\n"
            "      <Value index=\"0\">1000</Value>\n     </InformationKey>\n    </DataArray>\n"
            "    <DataArray Name=\"Velocity\" type=\"Float32\"  NumberOfComponents=\"3\" format=\"ascii\">\n"
            "    0 -1 0 0.5 -1 0 \n    </DataArray>\n"
            "    <DataArray Name=\"Stress\" type=\"Float32\"  NumberOfComponents=\"4\">1 2 3 4 5 6 7 8</DataArray>\n"
            "   </PointData>\n"
            "   <Verts>\n    <DataArray type=\"Int32\"  Name=\"connectivity\"  format=\"ascii\">\n    0 1 \n    </DataArray>\n"
            "    <DataArray type=\"Int32\"  Name=\"offsets\"  format=\"ascii\">\n    1 2 \n    </DataArray>\n   </Verts>\n"
            "  </Piece>\n </PolyData>\n</VTKFile>\n";
        const auto t = io::parse_vtk_xml(vtp, "sphinxsys.vtp");
        CHECK(t.column("y") == std::vector<double>{0.25, 0.75});
        CHECK(t.column("Density") == std::vector<double>{1000.0, 1000.5});
        CHECK(t.column("Velocity_x") == std::vector<double>{0.0, 0.5});
        CHECK(t.column("Stress_3") == std::vector<double>{4.0, 8.0}); // more than 3 components: name_0 ... name_3
        CHECK_FALSE(t.has("TimeValue"));
    }
    SECTION("appended base64, a block's header and data encoded apart (as VTK does for compressed blocks)")
    {
        const std::string vtp = "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">"
                                "<PolyData><Piece NumberOfPoints=\"2\">"
                                "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">0 0 0 1 0 0</DataArray></Points>"
                                "<PointData><DataArray type=\"Float64\" Name=\"h\" format=\"appended\" offset=\"0\"/></PointData>"
                                "</Piece></PolyData><AppendedData encoding=\"base64\">\n _EAAAAAAAAAA=AAAAAAAA0D8AAAAAAADwvw==\n"
                                "</AppendedData></VTKFile>";
        CHECK(io::parse_vtk_xml(vtp, "b64.vtp").column("h") == std::vector<double>{0.25, -1.0});
    }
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

TEST_CASE("bad VTK XML files give one named io_error each", "[io][particles][vtk_xml][errors]")
{
    const auto t = sample_table(true);
    CHECK_THROWS_WITH(io::parse_vtk_xml("# vtk DataFile Version 3.0\n", "legacy.vtu"), Contains("vtk xml legacy.vtu: not XML"));
    CHECK_THROWS_WITH(io::parse_vtk_xml("<a><b></a>", "broken.vtu"), Contains("not XML (Start-end tags mismatch"));
    CHECK_THROWS_WITH(io::parse_vtk_xml("<Xdmf/>", "xdmf.vtu"), Contains("not a VTKFile (the root element is <Xdmf>)"));
    CHECK_THROWS_WITH(io::parse_vtk_xml("<VTKFile type=\"ImageData\"/>", "image.vti"),
                      Contains("type 'ImageData', expected UnstructuredGrid (.vtu) or PolyData (.vtp)"));
    CHECK_THROWS_WITH(io::parse_vtk_xml("<VTKFile type=\"PolyData\"><PolyData><Piece NumberOfPoints=\"2\"/></PolyData></VTKFile>",
                                        "nopoints.vtp"),
                      Contains("no Points"));
    CHECK_THROWS_WITH(io::parse_vtk_xml("<VTKFile type=\"PolyData\"><PolyData><Piece/><Piece/></PolyData></VTKFile>", "two.vtp"),
                      Contains("2 Pieces, expected one"));
    CHECK_THROWS_WITH(io::parse_vtk_xml(vtp_with("", " compressor=\"vtkZLibDataCompressor\""), "zlib.vtp"),
                      Contains("compressed data (compressor 'vtkZLibDataCompressor') is not supported, write uncompressed"));
    CHECK_THROWS_WITH(io::parse_vtk_xml(vtp_with("", " header_type=\"UInt16\""), "header.vtp"),
                      Contains("header_type 'UInt16', expected UInt32 or UInt64"));
    CHECK_THROWS_WITH(io::parse_vtk_xml(vtp_with("<DataArray type=\"Float64\" Name=\"h\">0.5</DataArray>"), "short.vtp"),
                      Contains("array 'h' has 1 values, expected 2 (2 points × 1 component)"));
    CHECK_THROWS_WITH(io::parse_vtk_xml(vtp_with("<DataArray type=\"Float64\" Name=\"h\">1 2 3</DataArray>"), "long.vtp"),
                      Contains("array 'h' has more than 2 (2 points × 1 component) values"));
    CHECK_THROWS_WITH(io::parse_vtk_xml(vtp_with("<DataArray type=\"Float64\" Name=\"h\">1 abc</DataArray>"), "word.vtp"),
                      Contains("array 'h': 'abc' is not a number"));
    CHECK_THROWS_WITH(io::parse_vtk_xml(vtp_with("<DataArray type=\"Float16\" Name=\"h\">1 2</DataArray>"), "type.vtp"),
                      Contains("array 'h': data type 'Float16' is not one of Float32"));
    CHECK_THROWS_WITH(io::parse_vtk_xml(vtp_with("<DataArray type=\"Float64\" Name=\"h\" format=\"binary\">EAAA!AAA</DataArray>"),
                                        "b64.vtp"),
                      Contains("array 'h': bad base64 (character '!')"));
    CHECK_THROWS_WITH(io::parse_vtk_xml(vtp_with("<DataArray type=\"Float64\" Name=\"h\" format=\"binary\">EAAAAA</DataArray>"),
                                        "b64end.vtp"),
                      Contains("bad base64 (the text ends inside a group"));
    // a byte count of 16 (two doubles) where the text holds one
    CHECK_THROWS_WITH(io::parse_vtk_xml(vtp_with("<DataArray type=\"Float64\" Name=\"h\" format=\"binary\">"
                                                 "EAAAAAAAAAAAAOA/</DataArray>"),
                                        "b64short.vtp"),
                      Contains("truncated: array 'h' announces 16 bytes"));
    // a well-formed block of one double for two points
    CHECK_THROWS_WITH(io::parse_vtk_xml(vtp_with("<DataArray type=\"Float64\" Name=\"h\" format=\"binary\">"
                                                 "CAAAAAAAAAAAAOA/</DataArray>"),
                                        "b64one.vtp"),
                      Contains("array 'h' holds 8 bytes (1 values of Float64), expected 2 (2 points × 1 component)"));
    CHECK_THROWS_WITH(io::parse_vtk_xml(vtp_with("<DataArray type=\"Float64\" Name=\"h\" format=\"appended\" offset=\"0\"/>"),
                                        "noappended.vtp"),
                      Contains("array 'h' is appended, and the file has no AppendedData"));
    CHECK_THROWS_WITH(io::parse_vtk_xml(vtp_with("<DataArray type=\"Float64\" Name=\"h\" format=\"zipped\">1 2</DataArray>"),
                                        "format.vtp"),
                      Contains("array 'h': format 'zipped', expected ascii, binary or appended"));
    CHECK_THROWS_WITH(io::parse_vtk_xml(vtp_with("<DataArray type=\"Float64\" Name=\"x\">1 2</DataArray>"), "dup.vtp"),
                      Contains("array 'x' given twice"));
    // a huge point count in a small file: refused before anything is allocated for it
    CHECK_THROWS_WITH(io::parse_vtk_xml("<VTKFile type=\"PolyData\"><PolyData><Piece NumberOfPoints=\"4000000000000000000\">"
                                        "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">0 0 0"
                                        "</DataArray></Points></Piece></PolyData></VTKFile>",
                                        "huge.vtp"),
                      Contains("truncated: array 'Points' of 4000000000000000000 points × 3 components"));
    // appended data cut short, and an offset past its end
    const auto raw = io::format_vtk_xml(t, io::vtk_xml_kind::poly_data, io::vtk_xml_encoding::appended_raw);
    CHECK_THROWS_WITH(io::parse_vtk_xml(raw.substr(0, raw.size() - 200), "cut.vtp"), Contains("truncated appended data"));
    auto far = raw;
    far.replace(far.find("offset=\"0\""), 10, "offset=\"99999999\"");
    CHECK_THROWS_WITH(io::parse_vtk_xml(far, "offset.vtp"),
                      Contains("truncated appended data: array 'dirichlet' at offset 99999999"));
    const auto b64 = io::format_vtk_xml(t, io::vtk_xml_kind::poly_data, io::vtk_xml_encoding::appended_base64);
    CHECK_THROWS_WITH(io::parse_vtk_xml(b64.substr(0, b64.size() / 2), "cut64.vtp"), Contains("truncated appended data"));
    CHECK_THROWS_WITH(io::read_vtk_xml(temp("sphaml_no_such_file.vtu")), Contains("cannot open"));
    // a NaN is read as the other readers read it; the table's check names it
    const auto nan_ascii = io::parse_vtk_xml(vtp_with("<DataArray type=\"Float64\" Name=\"h\">0.5 nan</DataArray>"), "nan.vtp");
    CHECK_THROWS_WITH(nan_ascii.require_finite("nan.vtp"), Contains("array 'h' has nan at particle 1"));
    auto with_nan = t;
    with_nan.add("bad", std::vector<double>(t.size(), std::numeric_limits<double>::quiet_NaN()));
    const auto nan_binary = io::parse_vtk_xml(io::format_vtk_xml(with_nan, io::vtk_xml_kind::unstructured_grid,
                                                                 io::vtk_xml_encoding::appended_raw), "nan.vtu");
    CHECK_THROWS_WITH(nan_binary.require_finite("nan.vtu"), Contains("array 'bad' has nan at particle 0"));
    // a table without positions cannot be written
    io::particle_table no_y;
    no_y.add("x", {1.0});
    CHECK_THROWS_WITH(io::format_vtk_xml(no_y), Contains("no array 'y'"));
}
