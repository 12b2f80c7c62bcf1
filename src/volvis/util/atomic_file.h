// Writes an output file so that a reader never sees half of it: the bytes go to a
// temporary file in the same folder, which is renamed over the target only when
// everything succeeded.
//
// What the path names decides how:
// - a regular file, or nothing yet: the temporary and the rename, as above;
// - a symbolic link (or a chain of them): the same for the file the link finally names,
//   so the link stays a link and its target gets the new bytes;
// - a character or block device, a FIFO or a socket: opened and written directly, never
//   renamed over (writing /dev/full fails with the disk's error, /dev/null swallows it);
// - "-": standard output.
// A folder is an error, and so is a name in /dev that is no device (/dev/nul): no file is
// ever left among the devices.
#pragma once

#include <memory>
#include <ostream>
#include <string>

namespace volvis {

namespace detail {
class FdBuffer;
}

class AtomicFile {
  public:
    // Opens a temporary file beside `path` (or `path` itself, see above); throws Error if
    // that is impossible.
    explicit AtomicFile(std::string path);
    // Removes the temporary file unless commit() succeeded.
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    std::ostream& stream() { return stream_; }
    const std::string& path() const { return path_; }
    // The file the bytes finally land in: `path` itself, or the target of its links.
    const std::string& target_path() const { return target_path_; }
    // Empty when the target is written directly (a device, a FIFO, standard output).
    const std::string& temporary_path() const { return temporary_path_; }
    // True when the target is written directly.
    bool direct() const { return temporary_path_.empty(); }

    // Flushes and closes, then renames the temporary file onto the target; throws Error on
    // failure ("write failed: No space left on device").
    void commit();

  private:
    std::string path_, target_path_, temporary_path_;
    std::unique_ptr<detail::FdBuffer> buffer_;
    std::ostream stream_{nullptr};
    bool committed_ = false;
    int registry_slot_ = -1;  // see remove_temporaries_on_signal()
};

// True for "-", the name of standard output to AtomicFile and so to every writer.
inline bool is_standard_output(const std::string& path) { return path == "-"; }

// Installs handlers for SIGINT and SIGTERM that remove the temporary file of every
// AtomicFile not yet committed, so that an interrupted program leaves neither a partial
// output nor a temporary behind, and then end the process by the same signal. For
// programs to call once at start; the library never installs handlers itself.
void remove_temporaries_on_signal();

}  // namespace volvis
