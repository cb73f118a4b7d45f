#include "demfdm/common/history_writer.hpp"

#include <set>

#include <fmt/format.h>

#include "h5_handle.hpp"

namespace demfdm {

using h5_detail::check_id;
using h5_detail::check_status;
using h5_detail::Handle;

HistoryWriter::HistoryWriter(H5File& file, std::string group_path, std::vector<std::string> column_names,
                             HistoryOptions options)
    : file_path_(file.path()),
      group_path_(std::move(group_path)),
      column_names_(std::move(column_names)),
      options_(options) {
  if (!file.is_open()) throw H5Error(fmt::format("HDF5 error: file '{}' is closed", file_path_));
  if (column_names_.empty()) {
    throw H5Error(fmt::format("HDF5 error: history '{}' in file '{}' needs at least one column", group_path_,
                              file_path_));
  }
  std::set<std::string> seen;
  for (const auto& name : column_names_) {
    if (name.empty() || name.find('/') != std::string::npos || name == "." || !seen.insert(name).second) {
      throw H5Error(fmt::format("HDF5 error: history '{}' in file '{}': column name '{}' is empty, has a '/' or is "
                                "repeated",
                                group_path_, file_path_, name));
    }
  }
  if (options_.chunk_rows == 0 || options_.flush_every_rows == 0 || options_.deflate_level < 0 ||
      options_.deflate_level > 9) {
    throw H5Error(fmt::format("HDF5 error: history '{}' in file '{}': chunk_rows and flush_every_rows must be > 0 and "
                              "deflate_level within 0..9",
                              group_path_, file_path_));
  }
  file.ensure_group(group_path_);
  std::string joined;
  for (const auto& name : column_names_) joined += (joined.empty() ? "" : ",") + name;
  file.set_string_attribute(group_path_, "columns", joined);

  const std::string what = fmt::format("cannot create history '{}'", group_path_);
  const hsize_t initial = 0;
  const hsize_t unlimited = H5S_UNLIMITED;
  const hsize_t chunk = options_.chunk_rows;
  Handle space(check_id(H5Screate_simple(1, &initial, &unlimited), what, file_path_), H5Sclose);
  Handle dcpl(check_id(H5Pcreate(H5P_DATASET_CREATE), what, file_path_), H5Pclose);
  check_status(H5Pset_chunk(dcpl.get(), 1, &chunk), what, file_path_);
  if (options_.deflate_level > 0) {
    if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) <= 0) {
      throw H5Error(fmt::format("HDF5 error: history '{}' in file '{}': this HDF5 has no deflate filter", group_path_,
                                file_path_));
    }
    check_status(H5Pset_deflate(dcpl.get(), static_cast<unsigned>(options_.deflate_level)), what, file_path_);
  }
  // Own reference to the file: the datasets stay writable if the H5File object goes first.
  check_status(H5Iinc_ref(file.id()), what, file_path_);
  file_id_ = file.id();
  try {
    for (const auto& name : column_names_) {
      const std::string path = group_path_ == "/" ? "/" + name : group_path_ + "/" + name;
      datasets_.push_back(check_id(H5Dcreate2(file_id_, path.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT,
                                              dcpl.get(), H5P_DEFAULT),
                                   fmt::format("cannot create history column '{}'", path), file_path_));
    }
  } catch (...) {
    close();
    throw;
  }
  buffer_.reserve(column_names_.size() * options_.flush_every_rows);
}

HistoryWriter::HistoryWriter(HistoryWriter&& other) noexcept
    : file_id_(other.file_id_),
      file_path_(std::move(other.file_path_)),
      group_path_(std::move(other.group_path_)),
      column_names_(std::move(other.column_names_)),
      datasets_(std::move(other.datasets_)),
      options_(other.options_),
      buffer_(std::move(other.buffer_)),
      buffered_rows_(other.buffered_rows_),
      rows_written_(other.rows_written_) {
  other.file_id_ = -1;
  other.datasets_.clear();
  other.buffered_rows_ = 0;
}

HistoryWriter::~HistoryWriter() {
  try {
    if (file_id_ >= 0) flush();
  } catch (...) {
    // A destructor must not throw; flush() explicitly to see write errors.
  }
  close();
}

void HistoryWriter::close() noexcept {
  for (const hid_t dataset : datasets_) H5Dclose(dataset);
  datasets_.clear();
  if (file_id_ >= 0) H5Idec_ref(file_id_);
  file_id_ = -1;
}

void HistoryWriter::append(std::span<const double> row) {
  if (file_id_ < 0) throw H5Error(fmt::format("HDF5 error: history '{}' in file '{}' is closed", group_path_, file_path_));
  if (row.size() != column_names_.size()) {
    throw H5Error(fmt::format("HDF5 error: history '{}' in file '{}': row has {} values, expected {} columns",
                              group_path_, file_path_, row.size(), column_names_.size()));
  }
  buffer_.insert(buffer_.end(), row.begin(), row.end());
  ++buffered_rows_;
  if (buffered_rows_ >= options_.flush_every_rows) flush();
}

void HistoryWriter::flush() {
  if (file_id_ < 0) throw H5Error(fmt::format("HDF5 error: history '{}' in file '{}' is closed", group_path_, file_path_));
  if (buffered_rows_ > 0) {
    const std::string what = fmt::format("cannot append to history '{}'", group_path_);
    const hsize_t start = rows_written_;
    const hsize_t count = buffered_rows_;
    const hsize_t new_size = start + count;
    Handle memory_space(check_id(H5Screate_simple(1, &count, nullptr), what, file_path_), H5Sclose);
    std::vector<double> column(buffered_rows_);
    const std::size_t width = column_names_.size();
    for (std::size_t c = 0; c < width; ++c) {
      for (std::size_t r = 0; r < buffered_rows_; ++r) column[r] = buffer_[r * width + c];
      check_status(H5Dset_extent(datasets_[c], &new_size), what, file_path_);
      Handle file_space(check_id(H5Dget_space(datasets_[c]), what, file_path_), H5Sclose);
      check_status(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, &start, nullptr, &count, nullptr), what,
                   file_path_);
      check_status(H5Dwrite(datasets_[c], H5T_NATIVE_DOUBLE, memory_space.get(), file_space.get(), H5P_DEFAULT,
                            column.data()),
                   what, file_path_);
    }
    rows_written_ += buffered_rows_;
    buffered_rows_ = 0;
    buffer_.clear();
  }
  check_status(H5Fflush(file_id_, H5F_SCOPE_GLOBAL), fmt::format("cannot flush history '{}'", group_path_),
               file_path_);
}

}  // namespace demfdm
