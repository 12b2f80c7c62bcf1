#include "volvis/io/dicom_structure.h"

#include <gdcmDict.h>
#include <gdcmDicts.h>
#include <gdcmGlobal.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include "volvis/io/voxel_data.h"
#include "volvis/util/error.h"

namespace volvis::io {

namespace {

constexpr std::uint32_t kUndefinedLength = 0xffffffff;
constexpr std::uint32_t kItem = 0xfffee000;
constexpr std::uint32_t kItemDelimitation = 0xfffee00d;
constexpr std::uint32_t kSequenceDelimitation = 0xfffee0dd;
constexpr std::uint32_t kPixelData = 0x7fe00010;
constexpr std::uint32_t kFloatPixelData = 0x7fe00008, kDoubleFloatPixelData = 0x7fe00009;
constexpr std::uint32_t kTransferSyntaxUid = 0x00020010;
constexpr std::uint32_t kSharedFunctionalGroups = 0x52009229;
constexpr std::uint32_t kPerFrameFunctionalGroups = 0x52009230;
constexpr std::uint64_t kMetaInformationStart = 132;  // after the preamble and "DICM"
// Real files nest sequences a few levels deep; GDCM reads each level recursively.
constexpr std::size_t kMaxSequenceDepth = 16;

// The value representations of PS3.5 table 6.2-1. `long_length`: in explicit VR a 4-byte
// length follows 2 reserved bytes (a 2-byte length follows the others). `value_size`: the
// bytes of one value of the fixed-size binary VRs, 1 for the rest.
struct ValueRepresentation {
    std::string_view name;
    bool long_length;
    std::uint32_t value_size;
};
constexpr std::array<ValueRepresentation, 34> kValueRepresentations = {{
    {"AE", false, 1}, {"AS", false, 1}, {"AT", false, 4}, {"CS", false, 1},
    {"DA", false, 1}, {"DS", false, 1}, {"DT", false, 1}, {"FD", false, 8},
    {"FL", false, 4}, {"IS", false, 1}, {"LO", false, 1}, {"LT", false, 1},
    {"OB", true, 1},  {"OD", true, 8},  {"OF", true, 4},  {"OL", true, 4},
    {"OV", true, 8},  {"OW", true, 2},  {"PN", false, 1}, {"SH", false, 1},
    {"SL", false, 4}, {"SQ", true, 1},  {"SS", false, 2}, {"ST", false, 1},
    {"SV", true, 8},  {"TM", false, 1}, {"UC", true, 1},  {"UI", false, 1},
    {"UL", false, 4}, {"UN", true, 1},  {"UR", true, 1},  {"US", false, 2},
    {"UT", true, 1},  {"UV", true, 8},
}};

const ValueRepresentation* find_value_representation(const unsigned char* bytes) {
    for (const ValueRepresentation& vr : kValueRepresentations)
        if (vr.name[0] == char(bytes[0]) && vr.name[1] == char(bytes[1])) return &vr;
    return nullptr;
}

struct Encoding {
    bool explicit_vr = true;
    bool big_endian = false;
};
constexpr Encoding kExplicitLittleEndian{true, false};

std::uint32_t number(const unsigned char* bytes, int count, bool big_endian) {
    std::uint32_t value = 0;
    for (int i = 0; i < count; ++i)
        value = value << 8 | bytes[big_endian ? i : count - 1 - i];
    return value;
}

std::string tag_name(std::uint32_t tag) {
    char name[16];
    std::snprintf(name, sizeof name, "(%04x,%04x)", unsigned(tag >> 16),
                  unsigned(tag & 0xffff));
    return name;
}

// Two bytes that should name a value representation, quoted if they are letters.
std::string vr_bytes(const unsigned char* bytes) {
    auto letter = [](unsigned char c) { return c >= 'A' && c <= 'Z'; };
    if (letter(bytes[0]) && letter(bytes[1]))
        return str_cat("\"", char(bytes[0]), char(bytes[1]), "\"");
    char hex[8];
    std::snprintf(hex, sizeof hex, "0x%02x%02x", bytes[0], bytes[1]);
    return hex;
}

struct Element {
    std::uint32_t tag = 0;
    const ValueRepresentation* vr = nullptr;  // none in implicit VR, items and delimiters
    std::uint32_t length = 0;
    std::uint64_t at = 0;        // where its header starts
    std::uint64_t value_at = 0;  // where its value starts

    bool undefined_length() const { return length == kUndefinedLength; }
    std::uint64_t value_end() const { return value_at + length; }
    std::string_view vr_name() const { return vr ? vr->name : ""; }
};

// Where elements must end: the file, a sequence or an item of defined length.
struct Extent {
    std::uint64_t end;
    const char* name;
};

class StructureCheck {
  public:
    explicit StructureCheck(const std::string& file)
        : file_(file), size_(file_size(file)), in_(file, std::ios::binary) {
        if (!in_) throw Error(file, "cannot open");
    }

    void run() {
        char magic[4];
        if (!read(128, magic, sizeof magic) || std::memcmp(magic, "DICM", 4) != 0)
            throw Error(file_, "not a DICOM file (no \"DICM\" at byte 128)");
        const Extent file{size_, "the file"};
        auto [data_set_at, encoding] = walk_meta_information(file);
        if (data_set_at == size_)
            throw Error(file_, "no data set after the file meta information");
        walk_data_set(data_set_at, file, /*until_delimiter=*/false, encoding);
    }

    const ImageAttributes& attributes() const { return attributes_; }

  private:
    bool read(std::uint64_t at, void* bytes, std::size_t count) {
        if (at > size_ || count > size_ - at) return false;
        in_.clear();
        in_.seekg(std::streamoff(at));
        in_.read(static_cast<char*>(bytes), std::streamsize(count));
        return in_.gcount() == std::streamsize(count);
    }

    std::string where(const Element& e) const {
        return str_cat("element ", tag_name(e.tag), " at byte ", e.at);
    }

    [[noreturn]] void fail(const Element& e, std::string_view problem) const {
        throw Error(file_, str_cat(where(e), " ", problem));
    }

    // The group 0002 elements after "DICM", always explicit VR little endian. Returns
    // where the data set starts and its encoding, which the Transfer Syntax UID names.
    std::pair<std::uint64_t, Encoding> walk_meta_information(const Extent& file) {
        std::uint64_t at = kMetaInformationStart;
        unsigned char group[2];
        while (read(at, group, sizeof group) && number(group, 2, false) == 0x0002) {
            Element e = read_element(at, file, kExplicitLittleEndian);
            if (e.undefined_length() || e.vr_name() == "SQ")
                fail(e, "is a sequence in the file meta information");
            check_defined_value(e, file);
            if (e.tag == kTransferSyntaxUid) syntax_ = read_text(e, "UI", 64);
            at = e.value_end();
        }
        if (syntax_.empty())
            throw Error(
                file_, "no Transfer Syntax UID (0002,0010) in the file meta information");
        // Deflated data sets cannot be walked without inflating them.
        if (syntax_ == "1.2.840.10008.1.2.1.99")
            throw Error(file_,
                        "the deflated transfer syntax " + syntax_ + " is not read");
        if (syntax_ == "1.2.840.10008.1.2") return {at, {false, false}};  // implicit VR
        if (syntax_ == "1.2.840.10008.1.2.2") return {at, {true, true}};  // big endian
        return {at, kExplicitLittleEndian};  // the others, compressed ones included
    }

    // Whether the transfer syntax stores pixel data as it is (native) rather than
    // compressed in fragments (encapsulated).
    bool native_pixel_data() const {
        return syntax_ == "1.2.840.10008.1.2" || syntax_ == "1.2.840.10008.1.2.1" ||
               syntax_ == "1.2.840.10008.1.2.2";
    }

    // The header of the element at `at`: tag, value representation (in explicit VR, where
    // items and delimiters still have none) and length.
    Element read_element(std::uint64_t at, const Extent& extent, Encoding encoding) {
        Element e;
        e.at = at;
        unsigned char bytes[12];
        auto header_fits = [&](std::uint64_t count) {
            if (count <= extent.end - at && read(at, bytes, count)) return;
            throw Error(file_, str_cat(at + count > size_ ? "truncated: " : "",
                                       "the element header at byte ", at,
                                       " runs past the end of ", extent.name));
        };
        header_fits(8);
        bool big = encoding.big_endian;
        e.tag = number(bytes, 2, big) << 16 | number(bytes + 2, 2, big);
        e.value_at = at + 8;
        if (!encoding.explicit_vr || e.tag >> 16 == 0xfffe) {
            e.length = number(bytes + 4, 4, big);
            return e;
        }
        e.vr = find_value_representation(bytes + 4);
        if (!e.vr) fail(e, "has the unknown value representation " + vr_bytes(bytes + 4));
        check_dictionary_vr(e);
        if (!e.vr->long_length) {
            e.length = number(bytes + 6, 2, big);
            return e;
        }
        header_fits(12);
        e.length = number(bytes + 8, 4, big);
        e.value_at = at + 12;
        return e;
    }

    // A value of defined length: even (PS3.5 7.1.1), whole values of its VR, and ending
    // inside `extent`.
    void check_defined_value(const Element& e, const Extent& extent) const {
        if (e.length % 2) fail(e, str_cat("has the odd length ", e.length));
        if (e.vr && e.length % e.vr->value_size)
            fail(e, str_cat("holds ", e.length, " bytes, not a whole number of ",
                            e.vr->name, " values"));
        std::uint64_t left = extent.end - e.value_at;
        if (e.length > left)
            throw Error(file_, str_cat(e.value_end() > size_ ? "truncated: " : "",
                                       where(e), " needs ", e.length, " bytes, ", left,
                                       " are left in ", extent.name));
    }

    // A Sequence or Item Delimitation Item, which has no value.
    std::uint64_t delimiter_end(const Element& e) const {
        if (e.length != 0)
            fail(e, str_cat("is a delimiter of length ", e.length, ", not 0"));
        return e.value_at;
    }

    // The elements of a data set from `at` to the end of `extent` or, in an item of
    // undefined length, to its Item Delimitation Item. Returns the position after them.
    std::uint64_t walk_data_set(std::uint64_t at, const Extent& extent,
                                bool until_delimiter, Encoding encoding) {
        while (until_delimiter || at < extent.end) {
            Element e = read_element(at, extent, encoding);
            if (until_delimiter && e.tag == kItemDelimitation) return delimiter_end(e);
            if (e.tag >> 16 == 0xfffe)
                fail(e, "is an item or delimiter outside a sequence");
            at = walk_value(e, extent, encoding);
            record_attribute(e, encoding);
        }
        return at;
    }

    // The value of `e`, sequences and encapsulated pixel data included. Returns the
    // position after it.
    std::uint64_t walk_value(const Element& e, const Extent& extent, Encoding encoding) {
        std::string_view vr = e.vr_name();
        bool pixel_data = e.tag == kPixelData;
        // GDCM picks its decoder by the transfer syntax alone.
        if (pixel_data && e.undefined_length() == native_pixel_data())
            fail(e, str_cat("(Pixel Data) is ", native_pixel_data() ? "" : "not ",
                            "encapsulated, in transfer syntax ", syntax_));
        if (e.undefined_length()) {
            if (pixel_data && (vr.empty() || vr == "OB" || vr == "OW" || vr == "UN"))
                return walk_fragments(e, extent, encoding);
            // A UN value of undefined length is a sequence in implicit VR (PS3.5 6.2.2).
            if (!pixel_data && (vr.empty() || vr == "SQ" || vr == "UN"))
                return walk_items(
                    e, extent,
                    vr == "UN" ? Encoding{false, encoding.big_endian} : encoding);
            fail(e,
                 "has an undefined length, which only sequences and pixel data may have");
        }
        check_defined_value(e, extent);
        if (vr == "SQ") walk_items(e, {e.value_end(), "its sequence"}, encoding);
        return e.value_end();
    }

    // The items of sequence `sequence`: up to the end of `extent` when the sequence has a
    // defined length (the extent is then the sequence), up to its Sequence Delimitation
    // Item otherwise. Returns the position after them.
    std::uint64_t walk_items(const Element& sequence, const Extent& extent,
                             Encoding encoding) {
        if (sequences_.size() >= kMaxSequenceDepth)
            fail(sequence,
                 str_cat("nests sequences more than ", kMaxSequenceDepth, " deep"));
        bool until_delimiter = sequence.undefined_length();
        std::uint64_t at = sequence.value_at;
        sequences_.push_back(sequence.tag);
        while (until_delimiter || at < extent.end) {
            Element item = read_element(at, extent, encoding);
            if (until_delimiter && item.tag == kSequenceDelimitation) {
                at = delimiter_end(item);
                break;
            }
            if (item.tag != kItem)
                fail(item, str_cat("stands where sequence ", tag_name(sequence.tag),
                                   " needs an item"));
            if (sequences_.size() == 1 && sequence.tag == kPerFrameFunctionalGroups)
                attributes_.frames.emplace_back();  // each item is one frame's
            if (item.undefined_length()) {
                at = walk_data_set(item.value_at, extent, true, encoding);
            } else {
                check_defined_value(item, extent);
                walk_data_set(item.value_at, {item.value_end(), "its item"}, false,
                              encoding);
                at = item.value_end();
            }
        }
        sequences_.pop_back();
        return at;
    }

    // The fragments of encapsulated pixel data, the Basic Offset Table first, up to their
    // Sequence Delimitation Item. Returns the position after it.
    std::uint64_t walk_fragments(const Element& pixel_data, const Extent& extent,
                                 Encoding encoding) {
        std::uint64_t at = pixel_data.value_at;
        for (bool first = true;; first = false) {
            Element item = read_element(at, extent, encoding);
            if (!first && item.tag == kSequenceDelimitation) return delimiter_end(item);
            if (item.tag != kItem || item.undefined_length())
                fail(item,
                     first ? "stands where the pixel data needs its Basic Offset Table"
                           : "stands where the pixel data needs a fragment");
            check_defined_value(item, extent);
            at = item.value_end();
        }
    }

    // Where in the data set an element lies, for the attributes that VolVis reads both at
    // the top level and inside functional groups.
    enum class Where {
        Top,
        SharedPixelMeasures,
        SharedPixelValues,
        SharedPlaneOrientation,
        PerFramePixelValues,
        PerFramePlanePosition,
        PerFramePlaneOrientation,
        PerFrameContent
    };

    std::optional<Where> where_now() const {
        constexpr std::uint32_t kShared = kSharedFunctionalGroups;
        constexpr std::uint32_t kPerFrame = kPerFrameFunctionalGroups;
        constexpr std::uint32_t kPixelMeasures = 0x00289110, kPixelValues = 0x00289145;
        constexpr std::uint32_t kPlanePosition = 0x00209113,
                                kPlaneOrientation = 0x00209116;
        constexpr std::uint32_t kFrameContent = 0x00209111;
        if (sequences_.empty()) return Where::Top;
        if (sequences_.size() != 2) return std::nullopt;
        static constexpr std::pair<std::pair<std::uint32_t, std::uint32_t>, Where>
            kGroups[] = {
                {{kShared, kPixelMeasures}, Where::SharedPixelMeasures},
                {{kShared, kPixelValues}, Where::SharedPixelValues},
                {{kShared, kPlaneOrientation}, Where::SharedPlaneOrientation},
                {{kPerFrame, kPixelValues}, Where::PerFramePixelValues},
                {{kPerFrame, kPlanePosition}, Where::PerFramePlanePosition},
                {{kPerFrame, kPlaneOrientation}, Where::PerFramePlaneOrientation},
                {{kPerFrame, kFrameContent}, Where::PerFrameContent}};
        for (auto [group, where] : kGroups)
            if (sequences_[0] == group.first && sequences_[1] == group.second)
                return where;
        return std::nullopt;
    }

    // The attributes of one frame's Per-frame Functional Groups item.
    void record_frame_attribute(const Element& e, Where where, Encoding encoding) {
        if (attributes_.frames.empty()) return;
        FrameAttributes& frame = attributes_.frames.back();
        if (where == Where::PerFramePlanePosition && e.tag == 0x00200032)
            frame.image_position = read_text(e, "DS", 64);
        if (where == Where::PerFramePlaneOrientation && e.tag == 0x00200037)
            frame.image_orientation = read_text(e, "DS", 128);
        if (where == Where::PerFrameContent && e.tag == 0x00209128)
            frame.temporal_position_index = read_ul(e, encoding);
        if (where == Where::PerFrameContent && e.tag == 0x00209056)
            frame.stack_id = read_text(e, "SH", 16);
    }

    // Keeps the value of `e` if it is one of the ImageAttributes. Multi-frame files of the
    // enhanced SOP classes keep their spacing and rescale in functional groups, where the
    // shared ones hold what applies to every frame.
    void record_attribute(const Element& e, Encoding encoding) {
        using A = ImageAttributes;
        std::optional<Where> where = where_now();
        if (!where) return;
        if (*where == Where::PerFramePixelValues) {
            if (e.tag == 0x00281053) attributes_.per_frame_rescale = true;
            return;
        }
        if (*where == Where::PerFramePlanePosition ||
            *where == Where::PerFramePlaneOrientation || *where == Where::PerFrameContent)
            return record_frame_attribute(e, *where, encoding);
        static constexpr std::pair<std::uint32_t, std::optional<std::uint16_t> A::*>
            kNumbers[] = {{0x00280002, &A::samples_per_pixel},
                          {0x00280010, &A::rows},
                          {0x00280011, &A::columns},
                          {0x00280100, &A::bits_allocated},
                          {0x00280101, &A::bits_stored},
                          {0x00280102, &A::high_bit},
                          {0x00280103, &A::pixel_representation}};
        struct Text {
            Where where;
            std::uint32_t tag;
            std::string_view vr;
            std::uint32_t max_bytes;  // the most its VR and multiplicity allow
            std::string A::*field;
        };
        static constexpr Text kTexts[] = {
            {Where::Top, 0x00280004, "CS", 16, &A::photometric_interpretation},
            {Where::Top, 0x00280008, "IS", 12, &A::number_of_frames},
            {Where::Top, 0x00281052, "DS", 16, &A::rescale_intercept},
            {Where::Top, 0x00281053, "DS", 16, &A::rescale_slope},
            {Where::Top, 0x0020000e, "UI", 64, &A::series_instance_uid},
            {Where::Top, 0x0008103e, "LO", 64, &A::series_description},
            {Where::Top, 0x00280030, "DS", 64, &A::pixel_spacing},
            {Where::Top, 0x00180050, "DS", 16, &A::slice_thickness},
            {Where::Top, 0x00180088, "DS", 16, &A::spacing_between_slices},
            {Where::Top, 0x00200032, "DS", 64, &A::image_position},
            {Where::Top, 0x00200037, "DS", 128, &A::image_orientation},
            {Where::SharedPixelMeasures, 0x00280030, "DS", 64, &A::pixel_spacing},
            {Where::SharedPixelMeasures, 0x00180050, "DS", 16, &A::slice_thickness},
            {Where::SharedPixelMeasures, 0x00180088, "DS", 16,
             &A::spacing_between_slices},
            {Where::SharedPlaneOrientation, 0x00200037, "DS", 128, &A::image_orientation},
            {Where::SharedPixelValues, 0x00281052, "DS", 16, &A::rescale_intercept},
            {Where::SharedPixelValues, 0x00281053, "DS", 16, &A::rescale_slope}};
        // Float and Double Float Pixel Data are never encapsulated (PS3.5 8.2).
        const bool float_pixel_data =
            e.tag == kFloatPixelData || e.tag == kDoubleFloatPixelData;
        if (*where == Where::Top && float_pixel_data && !e.undefined_length()) {
            attributes_.has_pixel_data = true;
            attributes_.float_pixel_bytes = e.tag == kFloatPixelData ? 4 : 8;
            attributes_.native_pixel_data_length = e.length;
            attributes_.pixel_data_offset = e.value_at;
            attributes_.big_endian = encoding.big_endian;
        }
        if (*where == Where::Top && e.tag == kPixelData) {
            attributes_.has_pixel_data = true;
            attributes_.float_pixel_bytes = 0;
            if (!e.undefined_length()) attributes_.native_pixel_data_length = e.length;
            attributes_.pixel_data_offset = e.value_at;
            attributes_.big_endian = encoding.big_endian;
        }
        if (*where == Where::Top)
            for (auto [tag, field] : kNumbers)
                if (e.tag == tag) attributes_.*field = read_us(e, encoding);
        for (const Text& text : kTexts)
            if (text.where == *where && e.tag == text.tag)
                attributes_.*text.field = read_text(e, text.vr, text.max_bytes);
    }

    // GDCM asserts, wherever it interprets an attribute, that its explicit VR is one the
    // DICOM dictionary allows (or UN).
    void check_dictionary_vr(const Element& e) const {
        if ((e.tag >> 16) % 2) return;  // private: not in the dictionary
        gdcm::Tag tag(std::uint16_t(e.tag >> 16), std::uint16_t(e.tag & 0xffff));
        const gdcm::Dict& dict = gdcm::Global::GetInstance().GetDicts().GetPublicDict();
        if (!dict.GetKeywordFromTag(tag)) return;  // unknown, and GetDictEntry may assert
        gdcm::VR allowed = dict.GetDictEntry(tag).GetVR();
        gdcm::VR vr = gdcm::VR::GetVRType(std::string(e.vr->name).c_str());
        if (allowed != gdcm::VR::INVALID && !allowed.Compatible(vr))
            fail(e, str_cat("has VR ", e.vr->name, ", where DICOM gives it ",
                            gdcm::VR::GetVRString(allowed)));
    }

    std::uint16_t read_us(const Element& e, Encoding encoding) {
        unsigned char bytes[2];
        if (e.length != 2 || !read(e.value_at, bytes, 2))
            fail(e, str_cat("holds ", e.length, " bytes, not one US value"));
        return std::uint16_t(number(bytes, 2, encoding.big_endian));
    }

    std::uint32_t read_ul(const Element& e, Encoding encoding) {
        unsigned char bytes[4];
        if (e.length != 4 || !read(e.value_at, bytes, 4))
            fail(e, str_cat("holds ", e.length, " bytes, not one UL value"));
        return number(bytes, 4, encoding.big_endian);
    }

    // A text value without its padding.
    std::string read_text(const Element& e, std::string_view vr,
                          std::uint32_t max_bytes) {
        if (e.length > max_bytes)
            fail(e,
                 str_cat("holds ", e.length, " bytes, more than a ", vr, " value may"));
        std::string text(e.length, '\0');
        read(e.value_at, text.data(), text.size());
        constexpr std::string_view padding("\0 ", 2);
        text.erase(text.find_last_not_of(padding) + 1);
        text.erase(0, text.find_first_not_of(padding));
        return text;
    }

    std::string file_;
    std::uint64_t size_;
    std::ifstream in_;
    std::string syntax_;                    // the Transfer Syntax UID
    std::vector<std::uint32_t> sequences_;  // those the walk is in, outermost first
    ImageAttributes attributes_;
};

}  // namespace

DicomStructure check_dicom_structure(const std::string& file) {
    DicomStructure result;
    std::optional<StructureCheck> check;
    try {
        check.emplace(file);
        check->run();
    } catch (const Error& e) {
        result.problem = e.what();
    }
    if (check) result.attributes = check->attributes();
    return result;
}

}  // namespace volvis::io
