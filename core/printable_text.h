// Text from a file or a user, made safe to put in a message: printable ASCII as is, every other
// byte as \xNN, cut at a limit with "..." so a hostile name cannot flood or garble a terminal.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace hst::core {

std::string PrintableText(std::string_view text, std::size_t limit);

}  // namespace hst::core
