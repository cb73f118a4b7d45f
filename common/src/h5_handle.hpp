#pragma once
// Internal to demfdm_common's HDF5 layer: an owning hid_t and the error-message helpers.
#include <string>
#include <string_view>

#include <hdf5.h>

#include "demfdm/common/h5_error.hpp"

namespace demfdm::h5_detail {

using CloseFunction = herr_t (*)(hid_t);

// Owns one HDF5 identifier and closes it with the matching H5*close.
class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, CloseFunction close) : id_(id), close_(close) {}
  Handle(Handle&& other) noexcept : id_(other.id_), close_(other.close_) { other.id_ = -1; }
  Handle& operator=(Handle&& other) noexcept {
    if (this != &other) {
      reset();
      id_ = other.id_;
      close_ = other.close_;
      other.id_ = -1;
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { reset(); }

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  void reset() {
    if (id_ >= 0 && close_ != nullptr) close_(id_);
    id_ = -1;
  }
  hid_t release() {
    const hid_t id = id_;
    id_ = -1;
    return id;
  }

 private:
  hid_t id_ = -1;
  CloseFunction close_ = nullptr;
};

// The most specific message on the current thread's HDF5 error stack ("" when empty).
std::string innermost_error_message();

// Throws H5Error "HDF5 error: <what> in file '<file>': <innermost message>".
[[noreturn]] void fail(std::string_view what, std::string_view file);

// Checks an id / status returned by the C API; throws via fail() when negative.
hid_t check_id(hid_t id, std::string_view what, std::string_view file);
void check_status(herr_t status, std::string_view what, std::string_view file);

// Link creation property list that creates missing intermediate groups.
Handle intermediate_group_lcpl();

}  // namespace demfdm::h5_detail
