#include "volvis/util/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "volvis/util/error.h"

namespace volvis {

namespace {

// The temporaries of live AtomicFiles, for the signal handler, which may only make
// async-signal-safe calls: a fixed table of paths, each slot claimed with an atomic
// compare-exchange. A temporary that finds no free slot (more than kSlots open at once,
// or a path longer than PATH_MAX) is still removed by the destructor, only not on a
// signal.
constexpr int kSlots = 64;
enum SlotState : int { kFree, kFilling, kLive };
struct Slot {
    std::atomic<int> state{kFree};
    char path[PATH_MAX];
};
Slot registry[kSlots];

int register_temporary(const std::string& path) {
    if (path.size() >= PATH_MAX) return -1;
    for (int i = 0; i < kSlots; ++i) {
        int expected = kFree;
        if (!registry[i].state.compare_exchange_strong(expected, kFilling)) continue;
        std::memcpy(registry[i].path, path.c_str(), path.size() + 1);
        registry[i].state.store(kLive);
        return i;
    }
    return -1;
}

void unregister_temporary(int slot) {
    if (slot >= 0) registry[slot].state.store(kFree);
}

extern "C" void remove_temporaries_and_reraise(int signal_number) {
    for (Slot& slot : registry)
        if (slot.state.load() == kLive) ::unlink(slot.path);
    // The default action ends the process, so the parent sees the signal as the cause.
    std::signal(signal_number, SIG_DFL);
    std::raise(signal_number);
}

}  // namespace

void remove_temporaries_on_signal() {
    for (int signal_number : {SIGINT, SIGTERM})
        std::signal(signal_number, remove_temporaries_and_reraise);
}

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
    // The temporary name carries the pid so that two processes writing the same target do
    // not share a temporary; it is dot-prefixed so folder listings ignore it.
    std::filesystem::path target(path_);
    std::filesystem::path temporary =
        target.parent_path() /
        str_cat(".", target.filename().string(), ".tmp", ::getpid());
    temporary_path_ = temporary.string();
    registry_slot_ = register_temporary(temporary_path_);
    stream_.open(temporary_path_, std::ios::binary | std::ios::trunc);
    if (!stream_) {
        unregister_temporary(registry_slot_);
        throw Error(path_, str_cat("cannot write: ", std::strerror(errno)));
    }
}

AtomicFile::~AtomicFile() {
    if (committed_) return;
    stream_.close();
    std::remove(temporary_path_.c_str());
    unregister_temporary(registry_slot_);
}

void AtomicFile::commit() {
    stream_.flush();
    bool ok = bool(stream_);
    stream_.close();
    if (!ok || stream_.fail()) throw Error(path_, "write failed (disk full?)");
    if (std::rename(temporary_path_.c_str(), path_.c_str()) != 0)
        throw Error(path_, str_cat("cannot replace file: ", std::strerror(errno)));
    committed_ = true;
    unregister_temporary(registry_slot_);
}

}  // namespace volvis
