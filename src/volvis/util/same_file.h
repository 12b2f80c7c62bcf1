// Whether two names are one file, for the commands that must never write over what they
// read: `volvis convert be.nhdr be.mhd` would otherwise rewrite be.raw, its own input.
#pragma once

#include <string>
#include <vector>

namespace volvis {

// True if `a` and `b` name the same regular file: both exist with the same device and
// inode (so also through hard and symbolic links), or neither exists yet and they are the
// same path once made absolute and normal. "-" names standard output: the same file as
// the regular file standard output was redirected to, and as "-". Devices, FIFOs and
// sockets hold nothing to lose and are the same file as nothing else.
bool same_file(const std::string& a, const std::string& b);

// The first of `files` that is the same file as `path`, or nullptr.
const std::string* find_same_file(const std::string& path,
                                  const std::vector<std::string>& files);

// Throws Error "OUTPUT: would overwrite the input INPUT; nothing was written (choose
// another output name)" if an output is the same file as an input, and "OUTPUT: is also
// the output OTHER" if two outputs are. For a command to call before it writes anything.
void check_outputs_spare_inputs(const std::vector<std::string>& outputs,
                                const std::vector<std::string>& inputs);

}  // namespace volvis
