// Shared by the fuzz targets of the HDF5 reader's parts: the rule that a refusal is a
// volvis::Error of one line naming its subject, checked, so that a message that breaks
// it is a finding too.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

#include "volvis/util/error.h"

namespace volvis::fuzz {

// Runs `f` and returns true, or false if it threw an Error of one line that starts with
// "SUBJECT: "; aborts, a finding, on an Error of another message.
template <typename F>
bool runs_or_refuses(const std::string& subject, F&& f) {
    try {
        f();
        return true;
    } catch (const Error& e) {
        const std::string message = e.what();
        if (message.rfind(subject + ": ", 0) == 0 &&
            message.find_first_of("\n\r") == std::string::npos)
            return false;
        std::fprintf(stderr, "not a one-line error naming '%s': %s\n", subject.c_str(),
                     message.c_str());
        std::abort();
    }
}

}  // namespace volvis::fuzz
