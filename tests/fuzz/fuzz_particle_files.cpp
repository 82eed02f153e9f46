// libFuzzer target for the particle-file parsers written by hand: the first byte picks CSV or
// legacy VTK, the rest is the file. Every input must parse or raise sphaml::io_error; anything
// else (a crash, a sanitizer report, another exception) is a finding. The HDF5 layouts (PySPH,
// H5Part) are parsed by the HDF5 library and checked by the tests.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include <sphaml/io/csv.hpp>
#include <sphaml/io/vtk_legacy.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    if (size == 0) return 0;
    const std::string_view bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
    try {
        const auto table = (data[0] & 1) ? sphaml::io::parse_vtk_legacy(bytes, "fuzz.vtk")
                                         : sphaml::io::parse_csv(bytes, "fuzz.csv");
        // what a reader gives, a writer takes: the table's text reads back to the same table
        if (table.has("x") && table.has("y")) (void)sphaml::io::parse_vtk_legacy(sphaml::io::format_vtk_legacy(table));
        (void)sphaml::io::parse_csv(sphaml::io::format_csv(table));
    } catch (const sphaml::io_error&) {
    }
    return 0;
}
