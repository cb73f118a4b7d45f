#include "demfdm/common/snapshot_group.hpp"

#include <fmt/format.h>

namespace demfdm {

std::string snapshot_group_path(std::uint64_t index) { return fmt::format("/snapshots/{:06d}", index); }

std::string create_snapshot_group(H5File& file, std::uint64_t index, double time, std::uint64_t cycle) {
  const std::string path = snapshot_group_path(index);
  if (file.exists(path)) {
    throw H5Error(fmt::format("HDF5 error: snapshot '{}' already exists in file '{}'", path, file.path()));
  }
  file.ensure_group(path);
  file.set_real_attribute(path, "time", time);
  file.set_integer_attribute(path, "cycle", static_cast<std::int64_t>(cycle));
  return path;
}

}  // namespace demfdm
