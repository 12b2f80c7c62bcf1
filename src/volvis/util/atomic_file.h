// Writes an output file so that a reader never sees half of it: the bytes go to a
// temporary file in the same folder, which is renamed over the target only when
// everything succeeded.
#pragma once

#include <fstream>
#include <string>

namespace volvis {

class AtomicFile {
  public:
    // Opens a temporary file beside `path`; throws Error if that is impossible.
    explicit AtomicFile(std::string path);
    // Removes the temporary file unless commit() succeeded.
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    std::ofstream& stream() { return stream_; }
    const std::string& path() const { return path_; }
    const std::string& temporary_path() const { return temporary_path_; }

    // Flushes, closes and renames the temporary file onto the target; throws Error on
    // failure.
    void commit();

  private:
    std::string path_;
    std::string temporary_path_;
    std::ofstream stream_;
    bool committed_ = false;
    int registry_slot_ = -1;  // see remove_temporaries_on_signal()
};

// Installs handlers for SIGINT and SIGTERM that remove the temporary file of every
// AtomicFile not yet committed, so that an interrupted program leaves neither a partial
// output nor a temporary behind, and then end the process by the same signal. For
// programs to call once at start; the library never installs handlers itself.
void remove_temporaries_on_signal();

}  // namespace volvis
