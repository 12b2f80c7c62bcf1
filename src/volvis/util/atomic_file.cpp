#include "volvis/util/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "volvis/util/error.h"

namespace volvis {

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
    // The temporary name carries the pid so that two processes writing the same target do
    // not share a temporary; it is dot-prefixed so folder listings ignore it.
    std::filesystem::path target(path_);
    std::filesystem::path temporary =
        target.parent_path() /
        str_cat(".", target.filename().string(), ".tmp", ::getpid());
    temporary_path_ = temporary.string();
    stream_.open(temporary_path_, std::ios::binary | std::ios::trunc);
    if (!stream_) throw Error(path_, str_cat("cannot write: ", std::strerror(errno)));
}

AtomicFile::~AtomicFile() {
    if (committed_) return;
    stream_.close();
    std::remove(temporary_path_.c_str());
}

void AtomicFile::commit() {
    stream_.flush();
    bool ok = bool(stream_);
    stream_.close();
    if (!ok || stream_.fail()) throw Error(path_, "write failed (disk full?)");
    if (std::rename(temporary_path_.c_str(), path_.c_str()) != 0)
        throw Error(path_, str_cat("cannot replace file: ", std::strerror(errno)));
    committed_ = true;
}

}  // namespace volvis
