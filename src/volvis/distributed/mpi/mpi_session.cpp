#include "volvis/distributed/mpi/mpi_session.h"

#include <mpi.h>

#include <chrono>
#include <cstdlib>
#include <thread>

namespace volvis::distributed {

namespace {
bool session_open = false;
}

bool launched_by_mpi() {
    // Open MPI's mpirun; PMIx (srun --mpi=pmix, Open MPI 5); PMI-1/2 (srun --mpi=pmi2,
    // MPICH's hydra).
    for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK"})
        if (std::getenv(name)) return true;
    return false;
}

MpiSession::MpiSession(int& argc, char**& argv) {
    int provided = 0;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    session_open = true;
}

MpiSession::~MpiSession() {
    session_open = false;
    MPI_Finalize();
}

void MpiSession::abort(int code) const {
    MPI_Abort(MPI_COMM_WORLD, code);
    std::abort();  // MPI_Abort does not return
}

bool MpiSession::active() { return session_open; }

int world_rank() {
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    return rank;
}

int world_size() {
    int size = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    return size;
}

void barrier_asleep() {
    MPI_Request request;
    MPI_Ibarrier(MPI_COMM_WORLD, &request);
    for (int done = 0;;) {
        MPI_Test(&request, &done, MPI_STATUS_IGNORE);
        if (done) return;
        std::this_thread::sleep_for(std::chrono::microseconds(100));
    }
}

void agree(const std::optional<std::string>& failure) {
    barrier_asleep();
    const int rank = world_rank(), size = world_size();
    int mine = failure ? rank : size, first = size;
    MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    if (first == size) return;
    std::string message;
    if (rank == first)
        message =
            size > 1 ? str_cat(*failure, " (rank ", rank, " of ", size, ")") : *failure;
    int length = int(message.size());
    MPI_Bcast(&length, 1, MPI_INT, first, MPI_COMM_WORLD);
    message.resize(std::size_t(length));
    MPI_Bcast(message.data(), length, MPI_CHAR, first, MPI_COMM_WORLD);
    throw CollectiveError(message);
}

}  // namespace volvis::distributed
