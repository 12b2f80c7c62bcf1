// libFuzzer target for BigDataViewer's XML (parse_bdv_xml in io/bdv_xml.h), in-process:
// the input is the text of the XML. It parses or is refused with a one-line Error naming
// the file; a parse gives at least one setup, and voxel sizes that are positive.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "one_line_error.h"
#include "volvis/io/bdv_xml.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    const std::string path = "/fuzz/project.xml";
    volvis::io::BdvXml xml;
    if (!volvis::fuzz::runs_or_refuses(
            path, [&] { xml = volvis::io::parse_bdv_xml(text, path); }))
        return 0;
    if (xml.setups.empty() || xml.hdf5_file.empty()) std::abort();
    for (const volvis::io::BdvSetup& setup : xml.setups)
        if (setup.voxel_size && !(setup.voxel_size->x > 0 && setup.voxel_size->y > 0 &&
                                  setup.voxel_size->z > 0))
            std::abort();
    return 0;
}
