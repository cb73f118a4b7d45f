#pragma once
#include <cstdint>
#include <string>

#include "demfdm/common/h5_file.hpp"

namespace demfdm {

// "/snapshots/000042" for index 42 (six digits, zero padded, so lexical order is time order up to 999999).
std::string snapshot_group_path(std::uint64_t index);

// Creates /snapshots/NNNNNN with attributes "time" (s, real) and "cycle" (integer) and returns its path; the
// caller writes the snapshot's datasets below it and then flushes the file.
std::string create_snapshot_group(H5File& file, std::uint64_t index, double time, std::uint64_t cycle);

}  // namespace demfdm
