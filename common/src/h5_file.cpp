#include "demfdm/common/h5_file.hpp"

#include <cstring>
#include <mutex>
#include <numeric>

#include <fmt/format.h>

#include "h5_handle.hpp"

namespace demfdm {

namespace h5_detail {

namespace {

herr_t collect_innermost(unsigned n, const H5E_error2_t* error, void* client_data) {
  auto* out = static_cast<std::string*>(client_data);
  if (n == 0 && error != nullptr) {
    if (error->desc != nullptr && error->desc[0] != '\0') {
      *out = error->desc;
    } else {
      char minor[256] = {0};
      if (H5Eget_msg(error->min_num, nullptr, minor, sizeof minor) > 0) *out = minor;
    }
  }
  return 0;
}

}  // namespace

// HDF5's POSIX driver reports a failed system call in one long description, "file write failed: time = <ctime(),
// which ends in a newline>, filename = '...', file descriptor = 3, errno = 28, error message = 'No space left on
// device', buf = ..., total write size = ...": keep what failed and the system's message, on one line.
std::string system_error_in(const std::string& desc) {
  const std::string marker = "error message = '";
  const auto start = desc.find(marker);
  if (start == std::string::npos) return desc;
  const auto end = desc.find('\'', start + marker.size());
  const std::string system = desc.substr(start + marker.size(), end == std::string::npos ? end : end - start - marker.size());
  const auto colon = desc.find(':');
  return (colon == std::string::npos ? std::string() : desc.substr(0, colon) + ": ") + system;
}

std::string innermost_error_message() {
  std::string message;
  // Upward: the first entry is where the error was raised, the most specific message.
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, collect_innermost, &message);
  H5Eclear2(H5E_DEFAULT);
  message = system_error_in(message);
  for (auto& c : message) {
    if (c == '\n' || c == '\r') c = ' ';  // one `error:` line per failure
  }
  return message;
}

void fail(std::string_view what, std::string_view file) {
  const std::string detail = innermost_error_message();
  if (detail.empty()) throw H5Error(fmt::format("HDF5 error: {} in file '{}'", what, file));
  throw H5Error(fmt::format("HDF5 error: {} in file '{}': {}", what, file, detail));
}

hid_t check_id(hid_t id, std::string_view what, std::string_view file) {
  if (id < 0) fail(what, file);
  return id;
}

void check_status(herr_t status, std::string_view what, std::string_view file) {
  if (status < 0) fail(what, file);
}

Handle intermediate_group_lcpl() {
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  if (!lcpl.valid() || H5Pset_create_intermediate_group(lcpl.get(), 1) < 0) {
    throw H5Error("HDF5 error: cannot create a link creation property list");
  }
  return lcpl;
}

}  // namespace h5_detail

using h5_detail::check_id;
using h5_detail::check_status;
using h5_detail::Handle;

void silence_hdf5_error_printing() {
  static std::once_flag once;
  std::call_once(once, [] {
    // No library shutdown at exit: after a failed H5Fclose (a flush that hit a full disk) HDF5 keeps the file's
    // id half torn down, and H5close's atexit handler then crashes in H5F__close_cb closing it again. Every file
    // we open is closed (and so flushed) by its owner before exit; only such a broken one is left.
    H5dont_atexit();
    H5open();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  });
  // The automatic printer is per thread in thread-safe builds; turning it off again is cheap.
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

namespace {

void check_absolute(std::string_view path, std::string_view file) {
  if (path.empty() || path.front() != '/') {
    throw H5Error(fmt::format("HDF5 error: object path '{}' in file '{}' is not absolute (must start with '/')", path,
                              file));
  }
  if (path.find("//") != std::string_view::npos) {
    throw H5Error(fmt::format("HDF5 error: object path '{}' in file '{}' has an empty component", path, file));
  }
}

template <typename T>
struct TypeTraits;
template <>
struct TypeTraits<double> {
  static hid_t file_type() { return H5T_IEEE_F64LE; }
  static hid_t memory_type() { return H5T_NATIVE_DOUBLE; }
};
template <>
struct TypeTraits<std::int64_t> {
  static hid_t file_type() { return H5T_STD_I64LE; }
  static hid_t memory_type() { return H5T_NATIVE_INT64; }
};
template <>
struct TypeTraits<std::int32_t> {
  static hid_t file_type() { return H5T_STD_I32LE; }
  static hid_t memory_type() { return H5T_NATIVE_INT32; }
};
template <>
struct TypeTraits<std::uint8_t> {
  static hid_t file_type() { return H5T_STD_U8LE; }
  static hid_t memory_type() { return H5T_NATIVE_UINT8; }
};

template <typename T>
void write_whole_dataset(H5File& file, std::string_view path, std::span<const T> values, const H5Dims& dims) {
  check_absolute(path, file.path());
  if (dims.empty() || dims.size() > 3) {
    throw H5Error(fmt::format("HDF5 error: dataset '{}' in file '{}' needs 1 to 3 dimensions, got {}", path,
                              file.path(), dims.size()));
  }
  const std::uint64_t count = std::accumulate(dims.begin(), dims.end(), std::uint64_t{1}, std::multiplies<>());
  if (count != values.size()) {
    throw H5Error(fmt::format("HDF5 error: dataset '{}' in file '{}': dims hold {} values but {} were given", path,
                              file.path(), count, values.size()));
  }
  const std::string what = fmt::format("cannot write dataset '{}'", path);
  std::vector<hsize_t> h5_dims(dims.begin(), dims.end());
  Handle space(check_id(H5Screate_simple(static_cast<int>(h5_dims.size()), h5_dims.data(), nullptr), what,
                        file.path()),
               H5Sclose);
  Handle lcpl = h5_detail::intermediate_group_lcpl();
  Handle dataset(check_id(H5Dcreate2(file.id(), std::string(path).c_str(), TypeTraits<T>::file_type(), space.get(),
                                     lcpl.get(), H5P_DEFAULT, H5P_DEFAULT),
                          what, file.path()),
                 H5Dclose);
  if (count > 0) {
    check_status(H5Dwrite(dataset.get(), TypeTraits<T>::memory_type(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
                 what, file.path());
  }
}

Handle make_string_type(std::size_t length, std::string_view what, std::string_view file) {
  Handle type(check_id(H5Tcopy(H5T_C_S1), what, file), H5Tclose);
  check_status(H5Tset_size(type.get(), length + 1), what, file);
  check_status(H5Tset_strpad(type.get(), H5T_STR_NULLTERM), what, file);
  check_status(H5Tset_cset(type.get(), H5T_CSET_UTF8), what, file);
  return type;
}

// Reads a scalar string from an attribute or dataset, fixed-length or variable-length.
template <typename ReadFn>
std::string read_string_value(hid_t stored_type, ReadFn read, std::string_view what, std::string_view file) {
  const htri_t is_variable = H5Tis_variable_str(stored_type);
  check_status(is_variable < 0 ? -1 : 0, what, file);
  // The memory type copies the stored one (size, padding, character set), so no conversion is needed.
  Handle memory_type(check_id(H5Tcopy(stored_type), what, file), H5Tclose);
  if (is_variable > 0) {
    char* value = nullptr;
    check_status(read(memory_type.get(), &value), what, file);
    std::string text = value != nullptr ? value : "";
    H5free_memory(value);
    return text;
  }
  const std::size_t size = H5Tget_size(stored_type);
  if (size == 0) h5_detail::fail(what, file);
  std::string buffer(size, '\0');
  check_status(read(memory_type.get(), buffer.data()), what, file);
  const std::size_t end = buffer.find('\0');
  if (end != std::string::npos) buffer.resize(end);
  return buffer;
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------

H5File H5File::create(const std::string& path) {
  silence_hdf5_error_printing();
  const hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  check_id(id, "cannot create file", path);
  return H5File(id, path);
}

H5File H5File::open_read_only(const std::string& path) {
  silence_hdf5_error_printing();
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  check_id(id, "cannot open file for reading", path);
  return H5File(id, path);
}

H5File H5File::open_read_write(const std::string& path) {
  silence_hdf5_error_printing();
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  check_id(id, "cannot open file for writing", path);
  return H5File(id, path);
}

H5File::H5File(H5File&& other) noexcept : file_id_(other.file_id_), path_(std::move(other.path_)) {
  other.file_id_ = -1;
}

H5File& H5File::operator=(H5File&& other) noexcept {
  if (this != &other) {
    if (file_id_ >= 0) H5Fclose(file_id_);
    file_id_ = other.file_id_;
    path_ = std::move(other.path_);
    other.file_id_ = -1;
  }
  return *this;
}

H5File::~H5File() {
  if (file_id_ >= 0) H5Fclose(file_id_);
}

void H5File::close() {
  if (file_id_ < 0) return;
  const herr_t status = H5Fclose(file_id_);
  file_id_ = -1;
  check_status(status, "cannot close file", path_);
}

void H5File::flush() {
  if (file_id_ < 0) throw H5Error(fmt::format("HDF5 error: file '{}' is closed", path_));
  check_status(H5Fflush(file_id_, H5F_SCOPE_GLOBAL), "cannot flush", path_);
}

bool H5File::exists(std::string_view object_path) const {
  check_absolute(object_path, path_);
  if (object_path == "/") return true;
  // Check each prefix: H5Lexists fails (rather than answers false) when an intermediate link is missing.
  std::size_t position = 1;
  while (true) {
    const std::size_t slash = object_path.find('/', position);
    const std::string prefix(object_path.substr(0, slash));
    if (prefix.size() > 1 && prefix.back() == '/') return true;  // trailing slash
    const htri_t link = H5Lexists(file_id_, prefix.c_str(), H5P_DEFAULT);
    if (link <= 0) {
      H5Eclear2(H5E_DEFAULT);
      return false;
    }
    if (slash == std::string_view::npos) break;
    position = slash + 1;
    if (position >= object_path.size()) break;
  }
  const htri_t object = H5Oexists_by_name(file_id_, std::string(object_path).c_str(), H5P_DEFAULT);
  if (object < 0) H5Eclear2(H5E_DEFAULT);
  return object > 0;
}

void H5File::ensure_group(std::string_view group_path) {
  check_absolute(group_path, path_);
  if (exists(group_path)) {
    Handle object(check_id(H5Oopen(file_id_, std::string(group_path).c_str(), H5P_DEFAULT),
                           fmt::format("cannot inspect '{}'", group_path), path_),
                  H5Oclose);
    if (H5Iget_type(object.get()) != H5I_GROUP) {
      throw H5Error(fmt::format("HDF5 error: '{}' in file '{}' exists and is not a group", group_path, path_));
    }
    return;
  }
  Handle lcpl = h5_detail::intermediate_group_lcpl();
  Handle group(check_id(H5Gcreate2(file_id_, std::string(group_path).c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT),
                        fmt::format("cannot create group '{}'", group_path), path_),
               H5Gclose);
}

void H5File::write_dataset(std::string_view path, std::span<const double> values, const H5Dims& dims) {
  write_whole_dataset(*this, path, values, dims);
}
void H5File::write_dataset(std::string_view path, std::span<const std::int64_t> values, const H5Dims& dims) {
  write_whole_dataset(*this, path, values, dims);
}
void H5File::write_dataset(std::string_view path, std::span<const std::int32_t> values, const H5Dims& dims) {
  write_whole_dataset(*this, path, values, dims);
}
void H5File::write_dataset(std::string_view path, std::span<const std::uint8_t> values, const H5Dims& dims) {
  write_whole_dataset(*this, path, values, dims);
}
void H5File::write_dataset(std::string_view path, std::span<const double> values) {
  write_whole_dataset(*this, path, values, {values.size()});
}
void H5File::write_dataset(std::string_view path, std::span<const std::int64_t> values) {
  write_whole_dataset(*this, path, values, {values.size()});
}
void H5File::write_dataset(std::string_view path, std::span<const std::int32_t> values) {
  write_whole_dataset(*this, path, values, {values.size()});
}
void H5File::write_dataset(std::string_view path, std::span<const std::uint8_t> values) {
  write_whole_dataset(*this, path, values, {values.size()});
}

void H5File::write_string_dataset(std::string_view path, std::string_view text) {
  check_absolute(path, path_);
  const std::string what = fmt::format("cannot write string dataset '{}'", path);
  Handle type = make_string_type(text.size(), what, path_);
  Handle space(check_id(H5Screate(H5S_SCALAR), what, path_), H5Sclose);
  Handle lcpl = h5_detail::intermediate_group_lcpl();
  Handle dataset(check_id(H5Dcreate2(file_id_, std::string(path).c_str(), type.get(), space.get(), lcpl.get(),
                                     H5P_DEFAULT, H5P_DEFAULT),
                          what, path_),
                 H5Dclose);
  const std::string buffer(text);  // NUL terminated
  check_status(H5Dwrite(dataset.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.c_str()), what, path_);
}

H5Dims H5File::dataset_dims(std::string_view path) const {
  check_absolute(path, path_);
  const std::string what = fmt::format("cannot open dataset '{}'", path);
  Handle dataset(check_id(H5Dopen2(file_id_, std::string(path).c_str(), H5P_DEFAULT), what, path_), H5Dclose);
  Handle space(check_id(H5Dget_space(dataset.get()), what, path_), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) h5_detail::fail(what, path_);
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  if (rank > 0) check_status(H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr), what, path_);
  return H5Dims(dims.begin(), dims.end());
}

namespace {

template <typename T>
std::vector<T> read_whole_dataset(const H5File& file, std::string_view path) {
  const H5Dims dims = file.dataset_dims(path);
  const std::uint64_t count = std::accumulate(dims.begin(), dims.end(), std::uint64_t{1}, std::multiplies<>());
  const std::string what = fmt::format("cannot read dataset '{}'", path);
  Handle dataset(check_id(H5Dopen2(file.id(), std::string(path).c_str(), H5P_DEFAULT), what, file.path()), H5Dclose);
  std::vector<T> values(count);
  if (count > 0) {
    check_status(H5Dread(dataset.get(), TypeTraits<T>::memory_type(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
                 what, file.path());
  }
  return values;
}

}  // namespace

std::vector<double> H5File::read_real_dataset(std::string_view path) const {
  return read_whole_dataset<double>(*this, path);
}

std::vector<std::int64_t> H5File::read_integer_dataset(std::string_view path) const {
  return read_whole_dataset<std::int64_t>(*this, path);
}

std::string H5File::read_string_dataset(std::string_view path) const {
  check_absolute(path, path_);
  const std::string what = fmt::format("cannot read string dataset '{}'", path);
  Handle dataset(check_id(H5Dopen2(file_id_, std::string(path).c_str(), H5P_DEFAULT), what, path_), H5Dclose);
  Handle type(check_id(H5Dget_type(dataset.get()), what, path_), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_STRING) {
    throw H5Error(fmt::format("HDF5 error: dataset '{}' in file '{}' is not a string", path, path_));
  }
  return read_string_value(
      type.get(),
      [&](hid_t memory_type, void* buffer) {
        return H5Dread(dataset.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer);
      },
      what, path_);
}

// ---------------------------------------------------------------------------------------------------------
// Attributes

namespace {

Handle open_object(hid_t file_id, std::string_view object_path, std::string_view what, std::string_view file) {
  check_absolute(object_path, file);
  return Handle(check_id(H5Oopen(file_id, std::string(object_path).c_str(), H5P_DEFAULT), what, file), H5Oclose);
}

void write_attribute(hid_t file_id, const std::string& file, std::string_view object_path, std::string_view name,
                     hid_t file_type, hid_t memory_type, const void* value) {
  const std::string what = fmt::format("cannot write attribute '{}' of '{}'", name, object_path);
  Handle object = open_object(file_id, object_path, what, file);
  const std::string attribute_name(name);
  const htri_t present = H5Aexists(object.get(), attribute_name.c_str());
  check_status(present < 0 ? -1 : 0, what, file);
  if (present > 0) check_status(H5Adelete(object.get(), attribute_name.c_str()), what, file);
  Handle space(check_id(H5Screate(H5S_SCALAR), what, file), H5Sclose);
  Handle attribute(
      check_id(H5Acreate2(object.get(), attribute_name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
               what, file),
      H5Aclose);
  check_status(H5Awrite(attribute.get(), memory_type, value), what, file);
}

Handle open_attribute(hid_t file_id, const std::string& file, std::string_view object_path, std::string_view name,
                      std::string_view what) {
  Handle object = open_object(file_id, object_path, what, file);
  return Handle(check_id(H5Aopen(object.get(), std::string(name).c_str(), H5P_DEFAULT), what, file), H5Aclose);
}

}  // namespace

void H5File::set_string_attribute(std::string_view object_path, std::string_view name, std::string_view value) {
  if (value.size() > kMaxStringAttributeBytes) {
    throw H5Error(fmt::format(
        "HDF5 error: attribute '{}' of '{}' in file '{}' is {} bytes; allowed at most {} (use write_string_dataset)",
        name, object_path, path_, value.size(), kMaxStringAttributeBytes));
  }
  const std::string what = fmt::format("cannot write attribute '{}' of '{}'", name, object_path);
  Handle type = make_string_type(value.size(), what, path_);
  const std::string buffer(value);
  write_attribute(file_id_, path_, object_path, name, type.get(), type.get(), buffer.c_str());
}

void H5File::set_real_attribute(std::string_view object_path, std::string_view name, double value) {
  write_attribute(file_id_, path_, object_path, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value);
}

void H5File::set_integer_attribute(std::string_view object_path, std::string_view name, std::int64_t value) {
  write_attribute(file_id_, path_, object_path, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &value);
}

bool H5File::has_attribute(std::string_view object_path, std::string_view name) const {
  if (!exists(object_path)) return false;
  const std::string what = fmt::format("cannot inspect attributes of '{}'", object_path);
  Handle object = open_object(file_id_, object_path, what, path_);
  const htri_t present = H5Aexists(object.get(), std::string(name).c_str());
  check_status(present < 0 ? -1 : 0, what, path_);
  return present > 0;
}

std::string H5File::read_string_attribute(std::string_view object_path, std::string_view name) const {
  const std::string what = fmt::format("cannot read attribute '{}' of '{}'", name, object_path);
  Handle attribute = open_attribute(file_id_, path_, object_path, name, what);
  Handle type(check_id(H5Aget_type(attribute.get()), what, path_), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_STRING) {
    throw H5Error(fmt::format("HDF5 error: attribute '{}' of '{}' in file '{}' is not a string", name, object_path,
                              path_));
  }
  return read_string_value(
      type.get(), [&](hid_t memory_type, void* buffer) { return H5Aread(attribute.get(), memory_type, buffer); }, what,
      path_);
}

double H5File::read_real_attribute(std::string_view object_path, std::string_view name) const {
  const std::string what = fmt::format("cannot read attribute '{}' of '{}'", name, object_path);
  Handle attribute = open_attribute(file_id_, path_, object_path, name, what);
  double value = 0.0;
  check_status(H5Aread(attribute.get(), H5T_NATIVE_DOUBLE, &value), what, path_);
  return value;
}

std::int64_t H5File::read_integer_attribute(std::string_view object_path, std::string_view name) const {
  const std::string what = fmt::format("cannot read attribute '{}' of '{}'", name, object_path);
  Handle attribute = open_attribute(file_id_, path_, object_path, name, what);
  std::int64_t value = 0;
  check_status(H5Aread(attribute.get(), H5T_NATIVE_INT64, &value), what, path_);
  return value;
}

}  // namespace demfdm
