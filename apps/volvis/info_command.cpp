#include <cstdio>
#include <string>

#include "commands.h"
#include "volvis/io/volume_io.h"

namespace volvis::cli {

void add_info_command(CLI::App& app) {
    auto* cmd = app.add_subcommand(
        "info", "Print the dimensions, spacing, type and range of a volume");
    auto path = std::make_shared<std::string>();
    cmd->add_option("volume", *path, "Volume file or builtin:NAME[:N]")->required();
    cmd->callback([path] {
        Volume volume = io::read_volume(*path);
        Vec3i d = volume.dims();
        Vec3f s = volume.spacing();
        std::printf("file:    %s\n", path->c_str());
        std::printf("dims:    %d x %d x %d\n", d.x, d.y, d.z);
        std::printf("spacing: %g x %g x %g\n", s.x, s.y, s.z);
        std::printf("type:    %s\n", std::string(to_string(volume.type())).c_str());
        std::printf("range:   %g .. %g\n", volume.range().min, volume.range().max);
    });
}

}  // namespace volvis::cli
