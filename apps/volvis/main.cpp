#include <cstdio>
#include <cstring>
#include <exception>
#include <optional>

#include "commands.h"
#include "volvis/util/atomic_file.h"
#include "volvis/util/error.h"
#include "volvis/util/printable.h"
#ifdef VOLVIS_MPI
#include "volvis/distributed/mpi/mpi_session.h"
#endif

int main(int argc, char** argv) {
    // Ctrl-C during a save leaves neither a partial output nor a temporary file.
    volvis::remove_temporaries_on_signal();
#ifdef VOLVIS_MPI
    // Started by mpirun or srun (or asked for --mpi), every rank runs the command; the
    // render and bench commands render their parts of each frame. Only rank 0 reports.
    std::optional<volvis::distributed::MpiSession> mpi;
    bool asks_for_mpi = false;
    for (int i = 1; i < argc; ++i) asks_for_mpi |= std::strcmp(argv[i], "--mpi") == 0;
    if (volvis::distributed::launched_by_mpi() || asks_for_mpi) mpi.emplace(argc, argv);
    const bool reports = !mpi || mpi->rank() == 0;
#else
    const bool reports = true;
#endif
    CLI::App app{"VolVis: direct volume rendering on the CPU"};
    app.require_subcommand(1);
    volvis::cli::add_info_command(app);
    volvis::cli::add_convert_command(app);
    volvis::cli::add_render_command(app);
    volvis::cli::add_view_command(app);
    volvis::cli::add_bench_command(app);
    volvis::cli::add_quality_command(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return reports ? app.exit(e) : e.get_exit_code();
#ifdef VOLVIS_MPI
    } catch (const volvis::distributed::CollectiveError& e) {
        // Every rank failed alike (one rank's file, say): one line, from rank 0.
        if (reports) std::fprintf(stderr, "volvis: %s\n", e.what());
        return 1;
#endif
    } catch (const std::exception& e) {
        // Every failure the library reports is one line naming the file and the problem;
        // printable() keeps it one line whatever bytes a message took from its input.
        std::fprintf(stderr, "volvis: %s\n", volvis::printable(e.what()).c_str());
#ifdef VOLVIS_MPI
        // A failure of this rank alone: the others would wait for it.
        if (mpi && mpi->size() > 1) mpi->abort(1);
#endif
        return 1;
    }
    return 0;
}
