// The element structure of a DICOM file, checked before GDCM reads it. GDCM 3.0 is built
// with its assertions on, and for many damaged files (an element cut off by the end of
// the file, an item outside a sequence, an undefined length where none may be, an odd
// length) it stops the program on one of them instead of failing. So every file VolVis
// hands to GDCM passes this check first.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace volvis::io {

// What the Per-frame Functional Groups (5200,9230) item of one frame of a multi-frame file
// of the enhanced SOP classes says of where the frame lies and to which volume it belongs.
struct FrameAttributes {
    // Plane Position (Patient) and Plane Orientation (Patient): text values without their
    // padding, empty when absent.
    std::string image_position, image_orientation;
    // Frame Content: Temporal Position Index and Stack ID.
    std::optional<std::uint32_t> temporal_position_index;
    std::string stack_id;
};

// The attributes that VolVis reads a slice by, as the file holds them: its series and
// position, and what describes its pixel data (the Image Pixel module, PS3.3 C.7.6.3,
// the rescale and the spacing).
struct ImageAttributes {
    std::optional<std::uint16_t> samples_per_pixel, rows, columns, bits_allocated,
        bits_stored, high_bit, pixel_representation;
    // Text values without their padding, empty when absent.
    std::string photometric_interpretation, number_of_frames, rescale_slope,
        rescale_intercept, pixel_spacing, slice_thickness, spacing_between_slices,
        image_position, image_orientation, series_instance_uid, series_description;
    bool has_pixel_data = false;
    // The bytes of a value of Float Pixel Data (7fe0,0008): 4, or of Double Float Pixel
    // Data (7fe0,0009): 8; 0 for (integer) Pixel Data (7fe0,0010).
    int float_pixel_bytes = 0;
    // Multi-frame files of the enhanced SOP classes keep the spacing and rescale in
    // functional groups: those of the Shared Functional Groups are read as the attributes
    // above; this says the Per-frame Functional Groups rescale each frame on its own.
    bool per_frame_rescale = false;
    // One per item of the Per-frame Functional Groups, in file order; empty without them.
    // The Shared Functional Groups' Plane Orientation is read as image_orientation.
    std::vector<FrameAttributes> frames;
    // Where the value of Pixel Data starts, and its length when it is uncompressed (none
    // for compressed, encapsulated data); whether the data set is big endian.
    std::uint64_t pixel_data_offset = 0;
    std::optional<std::uint32_t> native_pixel_data_length;
    bool big_endian = false;
};

struct DicomStructure {
    ImageAttributes attributes;  // those met before the problem, if there is one
    std::string problem;         // an Error message naming the file; empty if none
    bool sound() const { return problem.empty(); }
};

// Walks the file and reports the first problem unless it is a DICOM Part 10 file
// (preamble, "DICM", file meta information) whose every element, nested ones included,
// has a known value representation that the DICOM dictionary allows and a length that
// fits where it is: values of defined, even length that end inside their item, sequence
// or the file; undefined lengths only on sequences and on pixel data that the transfer
// syntax compresses, closed by their delimiters. The attributes it returns must also
// have the length DICOM gives them.
DicomStructure check_dicom_structure(const std::string& file);

}  // namespace volvis::io
