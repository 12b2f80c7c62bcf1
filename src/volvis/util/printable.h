// Text from outside the program (file names, header values, messages of the system and of
// libraries) made safe to print inside a one-line message.
#pragma once

#include <string>
#include <string_view>

namespace volvis {

// `text` with every byte that is not printable escaped: control characters as \n, \r,
// \t or \xNN, and bytes that are not part of valid UTF-8, or that encode a C1 control
// character, as \xNN. Printable ASCII and other valid UTF-8 (names such as "Köpfe") are
// kept as they are.
std::string printable(std::string_view text);

}  // namespace volvis
