#include <cstdio>
#include <exception>

#include "commands.h"
#include "volvis/util/atomic_file.h"
#include "volvis/util/error.h"

int main(int argc, char** argv) {
    // Ctrl-C during a save leaves neither a partial output nor a temporary file.
    volvis::remove_temporaries_on_signal();
    CLI::App app{"VolVis: direct volume rendering on the CPU"};
    app.require_subcommand(1);
    volvis::cli::add_info_command(app);
    volvis::cli::add_convert_command(app);
    volvis::cli::add_render_command(app);
    volvis::cli::add_view_command(app);
    volvis::cli::add_bench_command(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    } catch (const std::exception& e) {
        // Every failure the library reports is one line naming the file and the problem.
        std::fprintf(stderr, "volvis: %s\n", e.what());
        return 1;
    }
    return 0;
}
