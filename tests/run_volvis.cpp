// run_volvis(), apart from the other helpers because it runs the volvis binary: only the
// test executables of the command (and of its viewer) link it, and they depend on the
// binary; the library's tests neither run it nor wait for it to build.
#include <sys/wait.h>

#include <cstdlib>

#include "test_support.h"

namespace volvis::testing {

CommandResult run_volvis(const std::string& arguments) {
    ScratchDir scratch;
    std::string out_path = scratch.file("stdout"), err_path = scratch.file("stderr");
    std::string command = std::string("'") + VOLVIS_BINARY + "' " + arguments + " >'" +
                          out_path + "' 2>'" + err_path + "' </dev/null";
    int status = std::system(command.c_str());
    CommandResult result;
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    result.out = read_file(out_path);
    result.err = read_file(err_path);
    return result;
}

}  // namespace volvis::testing
