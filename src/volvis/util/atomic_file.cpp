#include "volvis/util/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <streambuf>
#include <vector>

#include "volvis/util/error.h"

namespace volvis {

namespace detail {

// An output stream buffer on a file descriptor, so that a failed write keeps its errno
// (ENOSPC on a full disk or /dev/full) for the message.
class FdBuffer : public std::streambuf {
  public:
    // `owned`: closed by close() and the destructor (not so for standard output).
    FdBuffer(int fd, bool owned) : fd_(fd), owned_(owned), buffer_(kBufferBytes) {
        setp(buffer_.data(), buffer_.data() + buffer_.size());
    }
    // Closes without writing what is buffered: an abandoned output stays unfinished.
    ~FdBuffer() override {
        if (owned_ && fd_ >= 0) ::close(fd_);
    }
    FdBuffer(const FdBuffer&) = delete;
    FdBuffer& operator=(const FdBuffer&) = delete;

    // The errno of the first failed write or close; 0 if none failed.
    int error() const { return error_; }

    // Writes what is buffered and closes the descriptor if owned; false on failure.
    bool close() {
        bool ok = drain();
        if (owned_ && fd_ >= 0) {
            if (::close(fd_) != 0 && errno != EINTR && error_ == 0) error_ = errno;
            fd_ = -1;
        }
        return ok && error_ == 0;
    }

  protected:
    int_type overflow(int_type c) override {
        if (!drain()) return traits_type::eof();
        if (!traits_type::eq_int_type(c, traits_type::eof())) {
            *pptr() = traits_type::to_char_type(c);
            pbump(1);
        }
        return traits_type::not_eof(c);
    }

    std::streamsize xsputn(const char* data, std::streamsize n) override {
        if (n < std::streamsize(buffer_.size())) return std::streambuf::xsputn(data, n);
        // Large blocks (the voxels) go straight to the descriptor.
        if (!drain() || !write_all(data, std::size_t(n))) return 0;
        return n;
    }

    int sync() override { return drain() ? 0 : -1; }

  private:
    static constexpr std::size_t kBufferBytes = std::size_t(1) << 16;

    bool drain() {
        bool ok = write_all(pbase(), std::size_t(pptr() - pbase()));
        setp(buffer_.data(), buffer_.data() + buffer_.size());
        return ok;
    }

    bool write_all(const char* data, std::size_t n) {
        if (error_ != 0) return false;
        while (n > 0) {
            ssize_t written = ::write(fd_, data, n);
            if (written < 0) {
                if (errno == EINTR) continue;
                error_ = errno;
                return false;
            }
            data += written;
            n -= std::size_t(written);
        }
        return true;
    }

    int fd_;
    bool owned_;
    std::vector<char> buffer_;
    int error_ = 0;
};

}  // namespace detail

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

[[noreturn]] void throw_cannot_write(const std::string& path, int error) {
    throw Error(path, str_cat("cannot write: ", std::strerror(error)));
}

// The file that `path` names once every symbolic link on its last component is followed
// (a link's relative target is taken from the link's folder); `path` itself when it is
// no link. The target need not exist: writing through a dangling link creates it.
std::filesystem::path final_target(const std::string& path) {
    constexpr int kMaxLinks = 40;  // as the kernel's ELOOP limit
    std::filesystem::path target(path);
    for (int links = 0;; ++links) {
        struct stat st {};
        if (::lstat(target.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return target;
        if (links == kMaxLinks) throw_cannot_write(path, ELOOP);
        std::error_code ec;
        std::filesystem::path next = std::filesystem::read_symlink(target, ec);
        if (ec) throw Error(path, str_cat("cannot read the link: ", ec.message()));
        target = next.is_absolute() ? next : target.parent_path() / next;
    }
}

// True if `path` is the file `st` describes.
bool is_file(const std::filesystem::path& path, const struct stat& st) {
    struct stat other {};
    return ::stat(path.c_str(), &other) == 0 && other.st_dev == st.st_dev &&
           other.st_ino == st.st_ino;
}

// The path of the file `path` names with every link resolved by the kernel, for links
// that name no path of their own: /dev/stdout, when standard output is a file.
std::filesystem::path real_path(const std::string& path) {
    std::unique_ptr<char, decltype(&std::free)> real(::realpath(path.c_str(), nullptr),
                                                     &std::free);
    if (!real) throw_cannot_write(path, errno);
    return real.get();
}

// /dev holds devices: a name there that is none (/dev/nul, /dev/full.nrrd) is refused
// rather than made a file, so that writing as root never leaves files among the devices.
void refuse_new_file_in_dev(const std::string& path,
                            const std::filesystem::path& target) {
    std::error_code ec;
    std::filesystem::path folder = std::filesystem::weakly_canonical(
        std::filesystem::absolute(target, ec).parent_path(), ec);
    if (!ec && folder == "/dev")
        throw Error(path, "cannot write: no such device (no new files are made in /dev)");
}

// Opens the temporary for writing, replacing a stale one left by an earlier process of
// the same pid; O_EXCL never follows a link someone put there.
int open_temporary(const std::string& temporary) {
    for (int attempt = 0;; ++attempt) {
        int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd >= 0 || errno != EEXIST || attempt == 1) return fd;
        ::unlink(temporary.c_str());
    }
}

}  // namespace

void remove_temporaries_on_signal() {
    for (int signal_number : {SIGINT, SIGTERM})
        std::signal(signal_number, remove_temporaries_and_reraise);
}

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
    if (is_standard_output(path_)) {
        target_path_ = path_;
        std::fflush(stdout);  // what printf buffered comes first
        buffer_ = std::make_unique<detail::FdBuffer>(STDOUT_FILENO, false);
        stream_.rdbuf(buffer_.get());
        return;
    }
    struct stat st {};
    bool exists = ::stat(path_.c_str(), &st) == 0;  // through every link
    if (!exists && errno != ENOENT) throw_cannot_write(path_, errno);
    if (exists && S_ISDIR(st.st_mode)) throw Error(path_, "cannot write: is a folder");
    if (exists && !S_ISREG(st.st_mode)) {
        // A device, FIFO or socket: renaming a file over it would destroy it (as root,
        // even /dev/null), so it is written in place.
        int fd = ::open(path_.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
        if (fd < 0) throw_cannot_write(path_, errno);
        target_path_ = path_;
        buffer_ = std::make_unique<detail::FdBuffer>(fd, true);
        stream_.rdbuf(buffer_.get());
        return;
    }
    std::filesystem::path target = final_target(path_);
    if (exists && !is_file(target, st)) target = real_path(path_);
    if (!exists) refuse_new_file_in_dev(path_, target);
    target_path_ = target.string();
    // The temporary name carries the pid so that two processes writing the same target do
    // not share a temporary; it is dot-prefixed so folder listings ignore it.
    std::filesystem::path temporary =
        target.parent_path() /
        str_cat(".", target.filename().string(), ".tmp", ::getpid());
    temporary_path_ = temporary.string();
    registry_slot_ = register_temporary(temporary_path_);
    int fd = open_temporary(temporary_path_);
    if (fd < 0) {
        int error = errno;
        unregister_temporary(registry_slot_);
        throw_cannot_write(path_, error);
    }
    // A file replaced keeps its permissions: a private file does not become readable.
    if (exists) ::fchmod(fd, st.st_mode & 0777);
    buffer_ = std::make_unique<detail::FdBuffer>(fd, true);
    stream_.rdbuf(buffer_.get());
}

AtomicFile::~AtomicFile() {
    if (committed_) return;
    stream_.rdbuf(nullptr);
    buffer_.reset();
    if (direct()) return;
    ::unlink(temporary_path_.c_str());
    unregister_temporary(registry_slot_);
}

void AtomicFile::commit() {
    bool written = bool(stream_.flush());
    bool closed = buffer_->close();
    if (!written || !closed) {
        int error = buffer_->error() ? buffer_->error() : EIO;
        throw Error(is_standard_output(path_) ? "standard output" : path_,
                    str_cat("write failed: ", std::strerror(error)));
    }
    if (!direct() && std::rename(temporary_path_.c_str(), target_path_.c_str()) != 0)
        throw Error(path_, str_cat("cannot replace file: ", std::strerror(errno)));
    committed_ = true;
    unregister_temporary(registry_slot_);
}

}  // namespace volvis
