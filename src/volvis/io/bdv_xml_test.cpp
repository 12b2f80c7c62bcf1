#include "volvis/io/bdv_xml.h"

#include <gtest/gtest.h>

#include <string>

#include "volvis/util/error.h"

namespace volvis::io {
namespace {

// The problem parse_bdv_xml() reports for `text`, without "PATH: ".
std::string problem_of(const std::string& text) {
    const std::string path = "/data/project.xml";
    try {
        parse_bdv_xml(text, path);
    } catch (const Error& e) {
        std::string message = e.what();
        EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
        return message.substr(std::min(message.size(), path.size() + 2));
    }
    return "(parsed without an error)";
}

std::string spim_data(const std::string& loader, const std::string& setups) {
    return "<?xml version=\"1.0\"?>\n<SpimData version=\"0.2\">\n"
           "<BasePath type=\"relative\">.</BasePath><SequenceDescription>" +
           loader + "<ViewSetups>" + setups +
           "</ViewSetups></SequenceDescription></SpimData>";
}

const std::string kLoader =
    "<ImageLoader format=\"bdv.hdf5\"><hdf5 "
    "type=\"relative\">cells.h5</hdf5></ImageLoader>";

TEST(BdvXml, ReadsTheFileAndEachSetupsVoxelSize) {
    BdvXml xml = parse_bdv_xml(
        spim_data(kLoader,
                  "<ViewSetup><id>0</id><voxelSize><unit>um</unit><size>0.5 0.25 2"
                  "</size></voxelSize></ViewSetup>"
                  "<ViewSetup><id>7</id></ViewSetup>"),
        "/data/project.xml");
    EXPECT_EQ(xml.hdf5_file, "/data/cells.h5");
    ASSERT_EQ(xml.setups.size(), 2u);
    EXPECT_EQ(bdv_voxel_size(xml, 0), (Vec3f{0.5f, 0.25f, 2.f}));
    EXPECT_EQ(bdv_voxel_size(xml, 7), std::nullopt);
    EXPECT_EQ(bdv_voxel_size(xml, 1), std::nullopt);
}

TEST(BdvXml, PathsAreRelativeToTheBasePathOrAbsolute) {
    std::string relative_base =
        "<?xml version=\"1.0\"?><SpimData><BasePath type=\"relative\">"
        "../raw</BasePath><SequenceDescription>" +
        kLoader +
        "<ViewSetups><ViewSetup><id>0</id></ViewSetup>"
        "</ViewSetups></SequenceDescription></SpimData>";
    EXPECT_EQ(parse_bdv_xml(relative_base, "/data/xml/p.xml").hdf5_file,
              "/data/raw/cells.h5");
    std::string absolute = spim_data(
        "<ImageLoader format=\"bdv.hdf5\"><hdf5 type=\"absolute\">/elsewhere/c.h5</hdf5>"
        "</ImageLoader>",
        "<ViewSetup><id>0</id></ViewSetup>");
    EXPECT_EQ(parse_bdv_xml(absolute, "/data/p.xml").hdf5_file, "/elsewhere/c.h5");
}

TEST(BdvXml, TheFullResolutionOfASetupIsItsLevelZero) {
    EXPECT_EQ(bdv_full_resolution_setup("/t00000/s00/0/cells"), 0);
    EXPECT_EQ(bdv_full_resolution_setup("/t00012/s05/0/cells"), 5);
    EXPECT_EQ(bdv_full_resolution_setup("/t00000/s00/1/cells"), std::nullopt);
    EXPECT_EQ(bdv_full_resolution_setup("/volume/raw"), std::nullopt);
}

TEST(BdvXml, MalformedFilesGiveOneLineErrorsNamingThem) {
    const std::string setup = "<ViewSetup><id>0</id></ViewSetup>";
    // libxml2's own words follow, which its versions put differently.
    EXPECT_EQ(problem_of("<SpimData>\n<Sequence").rfind("malformed XML at line 2: '", 0),
              0u);
    EXPECT_EQ(problem_of("").rfind("malformed XML at line 1: '", 0), 0u);
    EXPECT_EQ(problem_of("<?xml version=\"1.0\"?><VTKFile/>"),
              "is XML, but not BigDataViewer's (no <SpimData>)");
    EXPECT_EQ(problem_of("<SpimData/>"), "has no <SequenceDescription><ImageLoader>");
    EXPECT_EQ(problem_of(spim_data("<ImageLoader format=\"bdv.n5\"><n5>x.n5</n5>"
                                   "</ImageLoader>",
                                   setup)),
              "image loader 'bdv.n5' is not read (read: bdv.hdf5)");
    EXPECT_EQ(problem_of(spim_data("<ImageLoader format=\"bdv.hdf5\"/>", setup)),
              "the bdv.hdf5 image loader names no <hdf5> file");
    EXPECT_EQ(problem_of(spim_data(kLoader, "")),
              "has no <SequenceDescription><ViewSetups><ViewSetup>");
    EXPECT_EQ(problem_of(spim_data(kLoader, "<ViewSetup><name>a</name></ViewSetup>")),
              "a <ViewSetup> has no <id>");
    EXPECT_EQ(problem_of(spim_data(kLoader, "<ViewSetup><id>x</id></ViewSetup>")),
              "ViewSetup id: 'x' is not an integer");
    EXPECT_EQ(problem_of(spim_data(kLoader, "<ViewSetup><id>100</id></ViewSetup>")),
              "ViewSetup id 100 is not 0 to 99");
    auto voxel_size = [](const std::string& size) {
        return "<ViewSetup><id>0</id><voxelSize><size>" + size +
               "</size></voxelSize></ViewSetup>";
    };
    EXPECT_EQ(problem_of(spim_data(kLoader, voxel_size("1 2"))),
              "voxelSize size has 2 numbers, not 3 (x y z)");
    EXPECT_EQ(problem_of(spim_data(kLoader, voxel_size("1 -2 3"))),
              "voxelSize size -2 is not a positive number");
    EXPECT_EQ(problem_of(spim_data(kLoader, voxel_size("1 2 1e300"))),
              "voxelSize size 1e+300 is not a positive number");
    EXPECT_EQ(problem_of(spim_data(kLoader, voxel_size("1 2 abc"))),
              "voxelSize size: 'abc' is not a number");
}

TEST(BdvXml, EntitiesAreNotExpanded) {
    // An entity that would name another file, or grow without bound, stays unexpanded.
    std::string text =
        "<?xml version=\"1.0\"?><!DOCTYPE SpimData [<!ENTITY f SYSTEM \"/etc/passwd\">]>"
        "<SpimData><SequenceDescription><ImageLoader format=\"bdv.hdf5\">"
        "<hdf5 type=\"absolute\">/x/&f;.h5</hdf5></ImageLoader><ViewSetups><ViewSetup>"
        "<id>0</id></ViewSetup></ViewSetups></SequenceDescription></SpimData>";
    EXPECT_EQ(parse_bdv_xml(text, "/p.xml").hdf5_file.find("root"), std::string::npos);
}

}  // namespace
}  // namespace volvis::io
