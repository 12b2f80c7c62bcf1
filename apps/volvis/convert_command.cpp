#include <cstdio>
#include <memory>
#include <string>

#include "commands.h"
#include "volume_options.h"
#include "volvis/io/volume_io.h"
#include "volvis/util/atomic_file.h"
#include "volvis/util/progress.h"

namespace volvis::cli {

namespace {

struct ConvertArguments {
    std::string input, output, format;
    bool gzip = false;
    std::string compression;
    VolumeOptions volume;
};

}  // namespace

void add_convert_command(CLI::App& app) {
    auto* cmd = app.add_subcommand(
        "convert",
        "Convert a volume to the format that OUT's extension names (.fld, .raw with "
        "a Voreen .dat beside it, .dat, .nrrd, ...). Files the input was read from are "
        "never overwritten");
    auto args = std::make_shared<ConvertArguments>();
    cmd->add_option("in", args->input, "Volume file, slice stack or builtin:NAME[:N]")
        ->required();
    cmd->add_option("out", args->output,
                    "Output file; - for standard output (with --format, of one file: "
                    "nrrd, mha, fld, vti or vtk)")
        ->required();
    cmd->add_option("--format", args->format,
                    "Write this format (an extension: nrrd, nhdr, mha, mhd, nii, "
                    "nii.gz, fld, dat, raw, vti, vtk) whatever OUT is called: for - and "
                    "devices");
    cmd->add_flag("--gzip", args->gzip, "Compress the voxels, where the format can");
    cmd->add_option("--compression", args->compression,
                    "Chunk compression of an .ome.zarr store (default blosc, with lz4)")
        ->check(CLI::IsMember({"none", "zlib", "blosc"}));
    args->volume.add_to(*cmd);
    cmd->callback([args] {
        io::WriteOptions options;
        options.gzip = args->gzip;
        options.compression = args->compression;
        options.format = args->format;
        std::unique_ptr<ProgressReporter> bar = terminal_progress_bar(stderr);
        ScopedProgressReporter reporting(bar.get());
        Volume volume =
            io::read_volume(args->input, args->volume.read_options(), &options.inputs);
        if (!io::keeps_orientation(volume, args->output, options))
            std::fprintf(stderr,
                         "note: %s cannot hold the volume's orientation (%s, origin and "
                         "axes); it is written without it\n",
                         args->output.c_str(),
                         volume.has_patient_coordinates()
                             ? anatomical_code(volume.orientation()->axes).c_str()
                             : "a frame without anatomy");
        io::write_volume(volume, args->output, options);
        Vec3i d = volume.dims();
        // Standard output carries the volume, so the summary goes to stderr then.
        std::fprintf(is_standard_output(args->output) ? stderr : stdout,
                     "%s: %d x %d x %d %s\n", args->output.c_str(), d.x, d.y, d.z,
                     std::string(to_string(volume.type())).c_str());
    });
}

}  // namespace volvis::cli
