#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <hdf5.h>

#include "demfdm/common/h5_file.hpp"

namespace demfdm {

struct HistoryOptions {
  std::uint64_t chunk_rows = 4096;        // HDF5 chunk length of each column
  int deflate_level = 0;                  // 0: no compression; 1..9: gzip level
  std::uint64_t flush_every_rows = 100;   // rows buffered in memory before they are written and H5Fflush'ed
};

// An appendable table in an HDF5 group: one chunked, unlimited 1D double dataset per named column
// (e.g. /history/time, /history/cycle, /history/top_stress), all of equal length.
//
// Rows are buffered and written every `flush_every_rows` rows, each time followed by H5Fflush, so a killed run
// leaves a readable file holding every row up to the last flush. flush() forces it; the destructor flushes
// too (errors are swallowed there; call flush() to see them). The group gets a string attribute "columns"
// listing the column names, comma separated, in order.
//
// Keeps its own reference to the file, so it may outlive the H5File object it was made from.
class HistoryWriter {
 public:
  HistoryWriter(H5File& file, std::string group_path, std::vector<std::string> column_names,
                HistoryOptions options = {});
  HistoryWriter(HistoryWriter&& other) noexcept;
  HistoryWriter& operator=(HistoryWriter&&) = delete;
  HistoryWriter(const HistoryWriter&) = delete;
  HistoryWriter& operator=(const HistoryWriter&) = delete;
  ~HistoryWriter();

  // One value per column, in the order given at construction.
  void append(std::span<const double> row);
  void append(std::initializer_list<double> row) { append(std::span<const double>(row.begin(), row.size())); }

  // Writes the buffered rows and flushes the file.
  void flush();

  const std::vector<std::string>& column_names() const { return column_names_; }
  std::uint64_t rows_appended() const { return rows_written_ + buffered_rows_; }
  std::uint64_t rows_on_disk() const { return rows_written_; }

 private:
  void close() noexcept;

  hid_t file_id_ = -1;  // own reference (H5Iinc_ref)
  std::string file_path_;
  std::string group_path_;
  std::vector<std::string> column_names_;
  std::vector<hid_t> datasets_;
  HistoryOptions options_;
  std::vector<double> buffer_;  // row-major, buffered_rows_ x columns
  std::uint64_t buffered_rows_ = 0;
  std::uint64_t rows_written_ = 0;
};

}  // namespace demfdm
