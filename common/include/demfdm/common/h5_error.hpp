#pragma once
#include <stdexcept>
#include <string>

namespace demfdm {

// A failed HDF5 operation. what() names the operation, the file and the object, plus the innermost message
// of HDF5's error stack, e.g. "HDF5 error: cannot open dataset '/history/time' in file 'run.h5': object not found".
// HDF5's own automatic error printing is turned off by every H5File, so this is the only report.
class H5Error : public std::runtime_error {
 public:
  explicit H5Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace demfdm
