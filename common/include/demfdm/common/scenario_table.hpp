#pragma once
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "demfdm/common/array_size.hpp"
#include "demfdm/common/scenario_error.hpp"
#include "demfdm/common/value_range.hpp"

namespace demfdm {

// Typed, validating reader over one scenario (a TOML document) or one of its sub-tables.
//
// Every getter takes the key (relative to this table; dots descend into sub-tables, e.g. "damping.local"),
// optionally a default, and what is allowed (a range, a set of strings, an array size). Anything else throws
// ScenarioError naming the source, the full dotted key, the value found and what is allowed.
// Getters without a default throw "missing required key" when the key is absent.
//
// The reader remembers every key it was asked for. finish() (call it once all parameters are read, on the
// root table) throws for the first key present in the file that nobody read, with a did-you-mean suggestion
// taken from the keys that were asked for. Sub-tables returned by table()/table_array() share this record,
// so they can be handed to the DEM and FDM parameter parsers while the root still checks the whole file.
//
// Copies are cheap views of the same document. Not thread-safe.
class ScenarioTable {
 public:
  // Upper limit of a scenario file's size; larger files are rejected before reading.
  static constexpr std::size_t kMaxTextBytes = 16u * 1024u * 1024u;

  // Reads and parses a file; `path` is also the name used in messages.
  static ScenarioTable from_file(const std::string& path);
  // Parses text held in memory (built-in default scenes); `source_name` is used in messages.
  static ScenarioTable from_string(std::string text, std::string source_name);

  // Real numbers: TOML integers are accepted and converted. NaN and infinities are always rejected.
  double real(std::string_view key, const RealRange& allowed) const;
  double real(std::string_view key, double default_value, const RealRange& allowed) const;

  std::int64_t integer(std::string_view key, const IntegerRange& allowed) const;
  std::int64_t integer(std::string_view key, std::int64_t default_value, const IntegerRange& allowed) const;

  bool boolean(std::string_view key) const;
  bool boolean(std::string_view key, bool default_value) const;

  // Strings restricted to a set (an empty set allows any string).
  std::string string(std::string_view key, std::initializer_list<std::string_view> allowed) const;
  std::string string(std::string_view key, std::string_view default_value,
                     std::initializer_list<std::string_view> allowed) const;
  std::string string(std::string_view key, const std::vector<std::string>& allowed) const;
  std::string string(std::string_view key, std::string_view default_value, const std::vector<std::string>& allowed) const;

  // Arrays of numbers (integers accepted), each element in `allowed`, count within `size`.
  std::vector<double> real_array(std::string_view key, const ArraySize& size, const RealRange& allowed) const;
  std::vector<double> real_array(std::string_view key, const std::vector<double>& default_value, const ArraySize& size,
                                 const RealRange& allowed) const;

  // Arrays of strings, each in `allowed` (empty: any string), count within `size`.
  std::vector<std::string> string_array(std::string_view key, const ArraySize& size,
                                        const std::vector<std::string>& allowed) const;
  std::vector<std::string> string_array(std::string_view key, const std::vector<std::string>& default_value,
                                        const ArraySize& size, const std::vector<std::string>& allowed) const;

  // Sub-table; the required form throws when absent, optional_table returns nullopt.
  ScenarioTable table(std::string_view key) const;
  std::optional<ScenarioTable> optional_table(std::string_view key) const;

  // Array of tables ([[key]] in TOML); an absent key gives an empty vector unless `size` forbids it.
  std::vector<ScenarioTable> table_array(std::string_view key, const ArraySize& size = ArraySize::any()) const;

  // True when the key is present (whatever its type). Records the key as asked for (for did-you-mean) but
  // not as read.
  bool contains(std::string_view key) const;

  // Accepts the key and everything below it without reading it (e.g. a section for another tool).
  void ignore(std::string_view key) const;

  // Throws ScenarioError "unknown key ..." for the first key (in file order) that was never read, listing
  // any further ones after "; also unknown:". On a sub-table, checks that sub-table only.
  void finish() const;

  // For checks across keys that the getters cannot express: an error in the standard form
  // "<source>: key '<full dotted key>' <problem>", e.g.
  //   throw dem.error("radius_max", fmt::format("= {} must exceed 'dem.radius_min' = {}", hi, lo));
  ScenarioError error(std::string_view key, std::string_view problem) const;

  // The full dotted path of this table ("" for the root, "dem.damping", "fdm.layers[2]").
  const std::string& path() const { return path_; }
  // File path or built-in scene name, as used in messages.
  const std::string& source_name() const;
  // The raw scenario text exactly as read (stored as an attribute in output files).
  const std::string& text() const;
  // fnv1a_64(text()): identifies the scenario in handshakes and output files.
  std::uint64_t text_hash() const;

  struct Document;  // parsed tree plus the record of keys asked for and read (defined in the .cpp)

 private:
  ScenarioTable(std::shared_ptr<Document> document, std::size_t table_id, std::string path);

  std::shared_ptr<Document> document_;
  std::size_t table_id_ = 0;  // index of this table in the document's table list
  std::string path_;
};

}  // namespace demfdm
