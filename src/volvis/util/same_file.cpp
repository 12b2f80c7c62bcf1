#include "volvis/util/same_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <optional>

#include "volvis/util/error.h"
#include "volvis/util/printable.h"

namespace volvis {

namespace {

struct Identity {
    dev_t device;
    ino_t inode;
    bool operator==(const Identity&) const = default;
};

// Only regular files can lose what they hold: a device or FIFO written twice, or read and
// written, is the caller's intent.
struct Status {
    bool exists = false;
    std::optional<Identity> regular;
};

Status status_of(const std::string& path) {
    struct stat st {};
    int failed = path == "-" ? ::fstat(STDOUT_FILENO, &st) : ::stat(path.c_str(), &st);
    if (failed) return {};
    if (!S_ISREG(st.st_mode)) return {true, std::nullopt};
    return {true, Identity{st.st_dev, st.st_ino}};
}

// The path made absolute, its links resolved as far as they exist, and normal.
std::string normal_path(const std::string& path) {
    std::error_code ec;
    std::filesystem::path absolute = std::filesystem::absolute(path, ec);
    if (ec) return std::filesystem::path(path).lexically_normal().string();
    std::filesystem::path canonical = std::filesystem::weakly_canonical(absolute, ec);
    return (ec ? absolute.lexically_normal() : canonical).string();
}

}  // namespace

bool same_file(const std::string& a, const std::string& b) {
    if (a == "-" && b == "-") return true;
    Status sa = status_of(a), sb = status_of(b);
    if (sa.regular || sb.regular) return sa.regular == sb.regular;
    if (sa.exists || sb.exists || a == "-" || b == "-") return false;
    return normal_path(a) == normal_path(b);
}

const std::string* find_same_file(const std::string& path,
                                  const std::vector<std::string>& files) {
    for (const std::string& file : files)
        if (same_file(path, file)) return &file;
    return nullptr;
}

void check_outputs_spare_inputs(const std::vector<std::string>& outputs,
                                const std::vector<std::string>& inputs) {
    for (std::size_t i = 0; i < outputs.size(); ++i) {
        if (const std::string* input = find_same_file(outputs[i], inputs))
            throw Error(printable(outputs[i]),
                        str_cat("would overwrite the input ", printable(*input),
                                "; nothing was written (choose another output name)"));
        for (std::size_t j = 0; j < i; ++j)
            if (same_file(outputs[i], outputs[j]))
                throw Error(printable(outputs[i]),
                            str_cat("is also the output ", printable(outputs[j]),
                                    "; nothing was written (give each output its own "
                                    "name)"));
    }
}

}  // namespace volvis
