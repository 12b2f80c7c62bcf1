#include "volvis/io/dicom_structure.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "test_support.h"
#include "volvis/util/error.h"

namespace volvis::io {
namespace {

using testing::ScratchDir;

constexpr const char* kExplicitLittle = "1.2.840.10008.1.2.1";
constexpr const char* kImplicitLittle = "1.2.840.10008.1.2";
constexpr const char* kExplicitBig = "1.2.840.10008.1.2.2";
constexpr const char* kRle = "1.2.840.10008.1.2.5";
constexpr std::uint32_t kUndefined = 0xffffffff;

std::string number(std::uint32_t value, int bytes, bool big_endian = false) {
    std::string out;
    for (int i = 0; i < bytes; ++i) {
        int shift = 8 * (big_endian ? bytes - 1 - i : i);
        out += char((value >> shift) & 0xff);
    }
    return out;
}

bool long_length(std::string_view vr) {
    for (std::string_view v :
         {"OB", "OD", "OF", "OL", "OV", "OW", "SQ", "SV", "UC", "UN", "UR", "UT", "UV"})
        if (vr == v) return true;
    return false;
}

// DICOM bytes written by hand, element by element, in one encoding: what GDCM would
// never write.
struct Encoder {
    bool explicit_vr = true;
    bool big_endian = false;

    std::string tag(std::uint32_t tag) const {
        return number(tag >> 16, 2, big_endian) + number(tag & 0xffff, 2, big_endian);
    }
    // The header of an element whose value (of `length` bytes, or undefined) follows.
    std::string header(std::uint32_t t, std::string_view vr, std::uint32_t length) const {
        if (!explicit_vr) return tag(t) + number(length, 4, big_endian);
        if (long_length(vr))
            return tag(t) + std::string(vr) + std::string(2, '\0') +
                   number(length, 4, big_endian);
        return tag(t) + std::string(vr) + number(length, 2, big_endian);
    }
    std::string element(std::uint32_t t, std::string_view vr,
                        const std::string& value) const {
        return header(t, vr, std::uint32_t(value.size())) + value;
    }
    std::string us(std::uint32_t t, std::uint16_t value) const {
        return element(t, "US", number(value, 2, big_endian));
    }
    // Items and delimiters: a tag and a 4-byte length, never a VR.
    std::string item(std::uint32_t t, std::uint32_t length) const {
        return tag(t) + number(length, 4, big_endian);
    }
};

constexpr std::uint32_t kItem = 0xfffee000, kItemEnd = 0xfffee00d,
                        kSequenceEnd = 0xfffee0dd;
constexpr std::uint32_t kPixelData = 0x7fe00010;

// Preamble, "DICM" and file meta information naming `syntax` (none if empty).
std::string meta_information(const std::string& syntax) {
    Encoder meta;
    std::string uid = syntax;
    if (uid.size() % 2) uid += '\0';
    return std::string(128, '\0') + "DICM" + meta.element(0x00020001, "OB", "\0\1") +
           (syntax.empty() ? "" : meta.element(0x00020010, "UI", uid));
}

// The attributes of a greyscale image of 16-bit unsigned pixels, 2 columns wide.
std::string image_attributes(const Encoder& e, std::uint16_t rows = 2) {
    return e.us(0x00280002, 1) + e.element(0x00280004, "CS", "MONOCHROME2 ") +
           e.us(0x00280010, rows) + e.us(0x00280011, 2) + e.us(0x00280100, 16) +
           e.us(0x00280101, 12) + e.us(0x00280102, 11) + e.us(0x00280103, 0) +
           e.element(0x00281053, "DS", "2.5 ");
}

// The attributes of a file made of `bytes`, which must be sound.
ImageAttributes check(const std::string& bytes) {
    ScratchDir dir;
    testing::write_file(dir.file("x.dcm"), bytes);
    DicomStructure structure = check_dicom_structure(dir.file("x.dcm"));
    EXPECT_TRUE(structure.sound()) << structure.problem;
    return structure.attributes;
}

// The problem found in a file made of `bytes`, without the file name it starts with.
std::string refusal(const std::string& bytes) {
    ScratchDir dir;
    std::string file = dir.file("x.dcm");
    testing::write_file(file, bytes);
    DicomStructure structure = check_dicom_structure(file);
    if (structure.sound()) return "(accepted)";
    const std::string& message = structure.problem;
    EXPECT_EQ(message.rfind(file + ": ", 0), 0u) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    return message.substr(file.size() + 2);
}

TEST(DicomStructure, AcceptsNestedSequencesAndReadsTheImageAttributes) {
    Encoder e;
    std::string nested = e.element(0x00081150, "UI", std::string("1.2\0", 4));
    std::string sequences =
        // A sequence of defined length holding an item of defined length...
        e.header(0x00081140, "SQ", 8 + std::uint32_t(nested.size())) +
        e.item(kItem, std::uint32_t(nested.size())) + nested +
        // ...and one of undefined length holding an item of undefined length, in which
        // a sequence nests once more.
        e.header(0x00089215, "SQ", kUndefined) + e.item(kItem, kUndefined) +
        e.header(0x00400260, "SQ", kUndefined) + e.item(kItem, kUndefined) + nested +
        e.item(kItemEnd, 0) + e.item(kSequenceEnd, 0) + e.item(kItemEnd, 0) +
        e.item(kSequenceEnd, 0) +
        // A UN value of undefined length is a sequence in implicit VR.
        e.header(0x00091001, "UN", kUndefined) + e.item(kItem, kUndefined) +
        Encoder{false, false}.element(0x00091002, "", "ab") + e.item(kItemEnd, 0) +
        e.item(kSequenceEnd, 0);
    std::string file = meta_information(kExplicitLittle) + sequences +
                       image_attributes(e) +
                       e.element(kPixelData, "OW", std::string(8, '\1'));
    ImageAttributes a = check(file);
    EXPECT_EQ(a.samples_per_pixel, 1);
    EXPECT_EQ(a.photometric_interpretation, "MONOCHROME2");
    EXPECT_EQ(a.rows, 2);
    EXPECT_EQ(a.columns, 2);
    EXPECT_EQ(a.bits_allocated, 16);
    EXPECT_EQ(a.bits_stored, 12);
    EXPECT_EQ(a.high_bit, 11);
    EXPECT_EQ(a.pixel_representation, 0);
    EXPECT_EQ(a.rescale_slope, "2.5");
    EXPECT_EQ(a.rescale_intercept, "");
    EXPECT_EQ(a.number_of_frames, "");
    EXPECT_TRUE(a.has_pixel_data);
    EXPECT_EQ(a.native_pixel_data_length, 8u);
}

TEST(DicomStructure, ReadsEveryNativeEncoding) {
    for (const char* syntax : {kExplicitLittle, kImplicitLittle, kExplicitBig}) {
        SCOPED_TRACE(syntax);
        Encoder e{syntax != std::string(kImplicitLittle),
                  syntax == std::string(kExplicitBig)};
        ImageAttributes a = check(meta_information(syntax) + image_attributes(e, 0x0102) +
                                  e.element(kPixelData, "OW", std::string(8, '\1')));
        EXPECT_EQ(a.rows, 0x0102);  // read in the data set's byte order
        EXPECT_EQ(a.bits_allocated, 16);
    }
}

TEST(DicomStructure, ReadsTheSpacingAndRescaleOfTheSharedFunctionalGroups) {
    Encoder e;
    auto item_of = [&](std::uint32_t sequence, const std::string& content) {
        return e.header(sequence, "SQ", kUndefined) + e.item(kItem, kUndefined) +
               content + e.item(kItemEnd, 0) + e.item(kSequenceEnd, 0);
    };
    std::string measures =
        item_of(0x00289110, e.element(0x00280030, "DS", "0.25\\0.500") +
                                e.element(0x00180050, "DS", "3 "));
    std::string values = item_of(0x00289145, e.element(0x00281052, "DS", "-1024 ") +
                                                 e.element(0x00281053, "DS", "2 "));
    std::string file = meta_information(kExplicitLittle) +
                       e.element(0x00280030, "DS", "9 ") + image_attributes(e) +
                       item_of(0x52009229, measures + values) +
                       e.element(kPixelData, "OW", std::string(8, '\1'));
    ImageAttributes a = check(file);
    EXPECT_EQ(a.pixel_spacing, "0.25\\0.500");  // the shared group's, not the top level's
    EXPECT_EQ(a.slice_thickness, "3");
    EXPECT_EQ(a.rescale_intercept, "-1024");
    EXPECT_EQ(a.rescale_slope, "2");
    EXPECT_FALSE(a.per_frame_rescale);
    // Elsewhere the same attributes are not the image's: in a per-frame group the rescale
    // is each frame's own.
    a = check(meta_information(kExplicitLittle) + image_attributes(e) +
              item_of(0x52009230, values) + item_of(0x00081140, measures) +
              e.element(kPixelData, "OW", std::string(8, '\1')));
    EXPECT_EQ(a.pixel_spacing, "");
    EXPECT_EQ(a.rescale_intercept, "");
    EXPECT_EQ(a.rescale_slope, "2.5");  // image_attributes' own
    EXPECT_TRUE(a.per_frame_rescale);
}

TEST(DicomStructure, AcceptsEncapsulatedPixelData) {
    Encoder e;
    ImageAttributes a = check(meta_information(kRle) + image_attributes(e) +
                              e.header(kPixelData, "OB", kUndefined) + e.item(kItem, 0) +
                              e.item(kItem, 4) + "abcd" + e.item(kSequenceEnd, 0));
    EXPECT_TRUE(a.has_pixel_data);
    EXPECT_FALSE(a.native_pixel_data_length);
}

// One hand-made damaged file and the start of the message it must get.
struct Damaged {
    const char* what;
    std::string bytes;
    std::string message;
};

std::vector<Damaged> damaged_files() {
    Encoder e;
    const std::string meta = meta_information(kExplicitLittle);
    const std::size_t data_set = meta.size();  // where the data set starts
    auto at = [&](std::size_t offset) { return std::to_string(data_set + offset); };
    const std::string rle_meta = meta_information(kRle);
    const std::string rle_at = std::to_string(rle_meta.size());
    const std::string seq = e.header(0x00081140, "SQ", kUndefined);
    std::string deep = meta;
    for (int i = 0; i < 17; ++i) deep += seq + e.item(kItem, kUndefined);
    return {
        {"no DICM", std::string(132, '\0'), "not a DICOM file (no \"DICM\" at byte 128)"},
        {"no transfer syntax", meta_information("") + e.us(0x00280010, 2),
         "no Transfer Syntax UID (0002,0010) in the file meta information"},
        {"deflated", meta_information("1.2.840.10008.1.2.1.99") + e.us(0x00280010, 2),
         "the deflated transfer syntax 1.2.840.10008.1.2.1.99 is not read"},
        {"meta information only", meta, "no data set after the file meta information"},
        {"sequence in the meta information", meta + Encoder{}.header(0x00020999, "SQ", 0),
         "element (0002,0999) at byte " + at(0) +
             " is a sequence in the file meta information"},
        {"value cut off", meta + e.header(kPixelData, "OW", 8) + "1234",
         "truncated: element (7fe0,0010) at byte " + at(0) +
             " needs 8 bytes, 4 are left in "
             "the file"},
        {"header cut off", meta + e.us(0x00280010, 2) + "\x28\0\x11",
         "truncated: the element header at byte " + at(10) +
             " runs past the end of the file"},
        {"odd length", meta + e.element(0x00100010, "PN", "Doe"),
         "element (0010,0010) at byte " + at(0) + " has the odd length 3"},
        {"part of a UL value", meta + e.element(0x00091010, "UL", "123456"),
         "element (0009,1010) at byte " + at(0) +
             " holds 6 bytes, not a whole number of UL "
             "values"},
        {"unknown VR", meta + e.element(0x00100010, "ZZ", "ab"),
         "element (0010,0010) at byte " + at(0) +
             " has the unknown value representation "
             "\"ZZ\""},
        {"VR of no letters", meta + e.tag(0x00100010) + std::string("\0\1\2\0", 4) + "ab",
         "element (0010,0010) at byte " + at(0) +
             " has the unknown value representation "
             "0x0001"},
        {"undefined length on OB", meta + e.header(0x00091010, "OB", kUndefined),
         "element (0009,1010) at byte " + at(0) +
             " has an undefined length, which only "
             "sequences and pixel data may have"},
        {"item outside a sequence", meta + e.item(kItem, 0),
         "element (fffe,e000) at byte " + at(0) +
             " is an item or delimiter outside a "
             "sequence"},
        {"element where an item should be", meta + seq + e.us(0x00280010, 2),
         "element (0028,0010) at byte " + at(12) +
             " stands where sequence (0008,1140) "
             "needs an item"},
        {"sequence never closed", meta + seq + e.item(kItem, 0),
         "truncated: the element header at byte " + at(20) +
             " runs past the end of the "
             "file"},
        {"item longer than its sequence",
         meta + e.header(0x00081140, "SQ", 8) + e.item(kItem, 10) +
             e.element(0x00100010, "PN", "ab"),
         "element (fffe,e000) at byte " + at(12) +
             " needs 10 bytes, 0 are left in its "
             "sequence"},
        {"element longer than its item",
         meta + e.header(0x00081140, "SQ", 18) + e.item(kItem, 10) +
             e.element(0x00100010, "PN", "abcd"),
         "element (0010,0010) at byte " + at(20) +
             " needs 4 bytes, 2 are left in its item"},
        {"delimiter with a length", meta + seq + e.item(kSequenceEnd, 4),
         "element (fffe,e0dd) at byte " + at(12) + " is a delimiter of length 4, not 0"},
        {"sequences nested 17 deep", deep,
         "element (0008,1140) at byte " + at(16 * 20) +
             " nests sequences more than 16 deep"},
        {"pixel data as a sequence", meta + e.header(kPixelData, "SQ", 0),
         "element (7fe0,0010) at byte " + at(0) +
             " has VR SQ, where DICOM gives it OB or "
             "OW"},
        {"encapsulated pixel data in a native syntax",
         meta + e.header(kPixelData, "OB", kUndefined) + e.item(kSequenceEnd, 0),
         "element (7fe0,0010) at byte " + at(0) +
             " (Pixel Data) is encapsulated, in "
             "transfer syntax 1.2.840.10008.1.2.1"},
        {"native pixel data in a compressed syntax",
         rle_meta + e.element(kPixelData, "OB", "ab"),
         "element (7fe0,0010) at byte " + rle_at +
             " (Pixel Data) is not encapsulated, in transfer syntax 1.2.840.10008.1.2.5"},
        {"encapsulated pixel data without its offset table",
         rle_meta + e.header(kPixelData, "OB", kUndefined) + e.item(kSequenceEnd, 0),
         "element (fffe,e0dd) at byte " + std::to_string(rle_meta.size() + 12) +
             " stands where the pixel data needs its Basic Offset Table"},
        {"Rows of two values", meta + e.element(0x00280010, "US", "abcd"),
         "element (0028,0010) at byte " + at(0) + " holds 4 bytes, not one US value"},
        {"Rows of another VR", meta + e.element(0x00280010, "SS", "ab"),
         "element (0028,0010) at byte " + at(0) + " has VR SS, where DICOM gives it US"},
        {"photometric interpretation too long",
         meta + e.element(0x00280004, "CS", std::string(18, 'M')),
         "element (0028,0004) at byte " + at(0) +
             " holds 18 bytes, more than a CS value "
             "may"},
    };
}

TEST(DicomStructure, RefusesDamagedFilesNamingTheElement) {
    for (const Damaged& d : damaged_files()) {
        SCOPED_TRACE(d.what);
        std::string message = refusal(d.bytes);
        EXPECT_EQ(message.substr(0, d.message.size()), d.message) << message;
    }
}

}  // namespace
}  // namespace volvis::io
