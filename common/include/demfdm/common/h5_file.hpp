#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <hdf5.h>

#include "demfdm/common/h5_error.hpp"

namespace demfdm {

// Shape of a dataset: one entry for 1D, two (rows, columns; row-major) for 2D.
using H5Dims = std::vector<std::uint64_t>;

// RAII handle on one HDF5 file (C API, HDF5 1.10). Closed in the destructor; objects opened through it are
// closed before each call returns, so no handle leaks.
//
// Paths are absolute slash paths ("/snapshots/000001/position"); the groups on the way are created on demand.
// Attributes may be set on "/" (the file), on groups and on datasets.
//
// Durability: data reaches the disk on flush() and on close. A run killed with SIGKILL keeps what was
// written up to the last flush only, so long runs should flush after each snapshot (HistoryWriter flushes by
// itself every N rows). A kill during a flush itself can still leave a damaged file. Files use the default
// (HDF5 1.8-compatible) format, which has no "file open" flag, so a file left by a killed run opens normally.
// HDF5 1.10 locks files it has open for writing: to peek at a running job's output (state at its last
// flush), read it with HDF5_USE_FILE_LOCKING=FALSE in the reader's environment.
//
// Not thread-safe (the Debian HDF5 build is not): use one H5File from one thread.
class H5File {
 public:
  // Creates (truncating an existing file) for writing.
  static H5File create(const std::string& path);
  static H5File open_read_only(const std::string& path);
  static H5File open_read_write(const std::string& path);

  H5File(H5File&& other) noexcept;
  H5File& operator=(H5File&& other) noexcept;
  H5File(const H5File&) = delete;
  H5File& operator=(const H5File&) = delete;
  ~H5File();

  // Creates the group and every missing parent (no-op for an existing group).
  void ensure_group(std::string_view group_path);
  // True when a group or dataset exists at the path.
  bool exists(std::string_view object_path) const;

  // Whole datasets, written once (an existing dataset at the path is an error). values.size() must equal the
  // product of dims. The 1D overloads use dims = {values.size()}.
  void write_dataset(std::string_view path, std::span<const double> values, const H5Dims& dims);
  void write_dataset(std::string_view path, std::span<const std::int64_t> values, const H5Dims& dims);
  void write_dataset(std::string_view path, std::span<const std::int32_t> values, const H5Dims& dims);
  void write_dataset(std::string_view path, std::span<const std::uint8_t> values, const H5Dims& dims);
  void write_dataset(std::string_view path, std::span<const double> values);
  void write_dataset(std::string_view path, std::span<const std::int64_t> values);
  void write_dataset(std::string_view path, std::span<const std::int32_t> values);
  void write_dataset(std::string_view path, std::span<const std::uint8_t> values);
  // A scalar string dataset (for texts longer than an attribute may hold, ~64 KiB).
  void write_string_dataset(std::string_view path, std::string_view text);

  // Readers (whole datasets, converted by HDF5 to the requested element type).
  H5Dims dataset_dims(std::string_view path) const;
  std::vector<double> read_real_dataset(std::string_view path) const;
  std::vector<std::int64_t> read_integer_dataset(std::string_view path) const;
  std::string read_string_dataset(std::string_view path) const;

  // Attributes on "/" (the file), a group or a dataset; an existing attribute of that name is replaced.
  // String attributes are limited to kMaxStringAttributeBytes (HDF5's object header limit).
  static constexpr std::size_t kMaxStringAttributeBytes = 60000;
  void set_string_attribute(std::string_view object_path, std::string_view name, std::string_view value);
  void set_real_attribute(std::string_view object_path, std::string_view name, double value);
  void set_integer_attribute(std::string_view object_path, std::string_view name, std::int64_t value);
  std::string read_string_attribute(std::string_view object_path, std::string_view name) const;
  double read_real_attribute(std::string_view object_path, std::string_view name) const;
  std::int64_t read_integer_attribute(std::string_view object_path, std::string_view name) const;
  bool has_attribute(std::string_view object_path, std::string_view name) const;

  // Writes every buffer of this file to disk (H5Fflush, global scope).
  void flush();
  // Closes now (the destructor does the same and never throws); later calls throw.
  void close();

  const std::string& path() const { return path_; }
  // The raw file id, for HDF5 calls this class does not wrap. Owned by this object.
  hid_t id() const { return file_id_; }
  bool is_open() const { return file_id_ >= 0; }

 private:
  H5File(hid_t file_id, std::string path) : file_id_(file_id), path_(std::move(path)) {}

  hid_t file_id_ = -1;
  std::string path_;
};

// Turns off HDF5's automatic printing of its error stack (every H5File does this; call it before using the
// C API directly elsewhere).
void silence_hdf5_error_printing();

}  // namespace demfdm
