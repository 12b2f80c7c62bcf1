#include <cstdio>
#include <string>

#include "commands.h"
#include "volume_options.h"
#include "volvis/io/volume_io.h"

namespace volvis::cli {

namespace {

struct ConvertArguments {
    std::string input, output;
    bool gzip = false;
    VolumeOptions volume;
};

}  // namespace

void add_convert_command(CLI::App& app) {
    auto* cmd = app.add_subcommand(
        "convert",
        "Convert a volume to the format that OUT's extension names (.fld, .raw with "
        "a Voreen .dat beside it, .dat, .nrrd, ...)");
    auto args = std::make_shared<ConvertArguments>();
    cmd->add_option("in", args->input, "Volume file, slice stack or builtin:NAME[:N]")
        ->required();
    cmd->add_option("out", args->output, "Output file")->required();
    cmd->add_flag("--gzip", args->gzip, "Compress the voxels, where the format can");
    args->volume.add_to(*cmd);
    cmd->callback([args] {
        Volume volume = io::read_volume(args->input, args->volume.read_options());
        io::WriteOptions options;
        options.gzip = args->gzip;
        io::write_volume(volume, args->output, options);
        Vec3i d = volume.dims();
        std::printf("%s: %d x %d x %d %s\n", args->output.c_str(), d.x, d.y, d.z,
                    std::string(to_string(volume.type())).c_str());
    });
}

}  // namespace volvis::cli
