#include "volume_options.h"

#include "volvis/io/read_options_text.h"

namespace volvis::cli {

void VolumeOptions::add_to(CLI::App& command) {
    raw_dims_option_ = command.add_option("--raw-dims", raw_dims_,
                                          "Read headerless data of these dimensions, "
                                          "XxYxZ (a slice stack: XxY, or XxYxZ for "
                                          "the first Z slices)");
    layout_options_ = {
        command.add_option(
            "--raw-type", raw_type_,
            "Voxel type of headerless data: uint8, uint16, int16, float32, or int8, "
            "uint32, int32, uint64, int64, float64 (converted as docs/formats.md says)"),
        command.add_option("--byte-order", byte_order_,
                           "Byte order of headerless data: little (default) or big"),
        command.add_option("--header-bytes", header_bytes_,
                           "Bytes to skip at the start of a raw file (of each slice)"),
        command.add_option("--spacing", spacing_,
                           "Voxel spacing of headerless data, X,Y,Z (default 1,1,1)"),
        command.add_flag(
            "--slice-stack", slice_stack_,
            "The volume is a stack of numbered slice files NAME.1 ... NAME.N, ordered by "
            "number: name it by any one slice (CThead/CThead.1), by NAME (CThead/CThead) "
            "or "
            "by the folder that holds only that stack"),
    };
    command.add_option("--max-memory", max_memory_,
                       "Refuse volumes larger than this, e.g. 8G, 512M (default 8G)");
    command.add_option("--series", series_,
                       "DICOM: the Series Instance UID to read from a folder of several "
                       "series");
    command.add_option("--frame-group", frame_group_,
                       "DICOM: the volume (1, 2, ...) to read from a multi-frame file "
                       "whose frames hold several (time points, stacks)");
    command.add_option("--channel", channel_,
                       "TIFF: the channel (1, 2, ...) to read from an ImageJ or OME "
                       "hyperstack");
    command.add_option("--time", time_,
                       "TIFF: the time point (1, 2, ...) to read from an ImageJ or OME "
                       "hyperstack");
}

io::ReadOptions VolumeOptions::read_options() const {
    io::ReadOptionsText text;
    text.max_memory = max_memory_;
    text.series = series_;
    text.frame_group = frame_group_;
    text.channel = channel_;
    text.time = time_;
    if (raw_dims_option_->count() > 0) text.raw_dims = raw_dims_;
    auto given = [this](const char* name) {
        for (const CLI::Option* option : layout_options_)
            if (option->check_name(name)) return option->count() > 0;
        return false;
    };
    if (given("--raw-type")) text.raw_type = raw_type_;
    if (given("--byte-order")) text.byte_order = byte_order_;
    if (given("--header-bytes")) text.header_bytes = header_bytes_;
    if (given("--spacing")) text.spacing = spacing_;
    text.slice_stack = slice_stack_;
    return io::parse_read_options(text);
}

}  // namespace volvis::cli
