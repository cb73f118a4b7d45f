#pragma once
#include <string_view>

namespace demfdm {
// Project version and git description, stamped into every output file's attributes.
std::string_view code_version();
}  // namespace demfdm
