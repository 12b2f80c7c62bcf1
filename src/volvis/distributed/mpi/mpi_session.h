// The MPI side of distributed rendering, kept to this folder (built with VOLVIS_MPI):
// the session that initialises and finalises MPI, and the error every rank throws alike.
// The renderer and the rest of the library know nothing of MPI.
#pragma once

#include <exception>
#include <optional>
#include <string>
#include <type_traits>

#include "volvis/util/error.h"

namespace volvis::distributed {

// Whether an MPI launcher started this process (mpirun / mpiexec of Open MPI, srun or
// another PMI-based launcher): then `volvis render` renders its part of the frame.
bool launched_by_mpi();

// MPI_Init_thread on construction (funneled: only the main thread calls MPI; the
// render threads never do), MPI_Finalize on destruction.
class MpiSession {
  public:
    MpiSession(int& argc, char**& argv);
    ~MpiSession();
    MpiSession(const MpiSession&) = delete;
    MpiSession& operator=(const MpiSession&) = delete;

    int rank() const { return rank_; }
    int size() const { return size_; }
    // Ends every rank of the job at once: for a failure on one rank that the others do
    // not know of, which would otherwise leave them waiting for it.
    [[noreturn]] void abort(int code) const;

    // Whether a session is open in this process.
    static bool active();

  private:
    int rank_ = 0, size_ = 1;
};

// This process's rank in MPI_COMM_WORLD, and the number of ranks.
int world_rank();
int world_size();

// A failure that every rank of a collective step throws alike, with the message of the
// first rank that failed: only rank 0 reports it, and every rank exits with it.
class CollectiveError : public Error {
  public:
    using Error::Error;
};

// Collective: MPI_Barrier, but waiting asleep. A rank that arrives early polls the
// barrier every 100 microseconds instead of spinning in MPI, leaving the cores to the
// ranks (and render threads) still at work: on a machine with fewer cores than ranks a
// spinning rank slows the others down several times.
void barrier_asleep();

// Collective: every rank learns whether any rank's step failed (`failure` set); if one
// did, every rank throws CollectiveError with the message of the lowest failing rank
// (naming the rank where there are several).
void agree(const std::optional<std::string>& failure);

// Collective: runs `step` on this rank and agrees on its outcome with the other ranks
// (agree()); returns what it returns where no rank failed. The ranks that finish
// first wait asleep (barrier_asleep()).
template <typename F>
auto collectively(F&& step) -> decltype(step()) {
    using R = decltype(step());
    std::optional<std::string> failure;
    if constexpr (std::is_void_v<R>) {
        try {
            step();
        } catch (const std::exception& e) {
            failure = e.what();
        }
        agree(failure);
    } else {
        std::optional<R> result;
        try {
            result.emplace(step());
        } catch (const std::exception& e) {
            failure = e.what();
        }
        agree(failure);
        return std::move(*result);
    }
}

}  // namespace volvis::distributed
