#include "demfdm/common/scenario_table.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <map>
#include <set>
#include <stdexcept>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "demfdm/common/text_hash.hpp"

namespace demfdm {

struct ScenarioTable::Document {
  std::string source_name;
  std::string text;
  std::uint64_t hash = 0;
  toml::table root;
  std::vector<const toml::table*> tables;  // id 0 is the root
  std::set<std::string> read;              // full paths of values read and tables entered
  std::set<std::string> ignored;           // full paths accepted with everything below them
  // Keys asked for, by parent path with array indices removed ("fdm.layers[]"): the did-you-mean candidates.
  std::map<std::string, std::set<std::string>> asked;

  std::size_t add_table(const toml::table* table) {
    tables.push_back(table);
    return tables.size() - 1;
  }
};

namespace {

std::string join_path(std::string_view parent, std::string_view key) {
  if (parent.empty()) return std::string(key);
  return fmt::format("{}.{}", parent, key);
}

// "fdm.layers[2].x" -> "fdm.layers[].x": array elements share one set of did-you-mean candidates.
std::string without_indices(std::string_view path) {
  std::string out;
  bool in_index = false;
  for (const char c : path) {
    if (c == '[') {
      in_index = true;
      out += "[]";
    } else if (c == ']') {
      in_index = false;
    } else if (!in_index) {
      out += c;
    }
  }
  return out;
}

std::vector<std::string_view> split_key(std::string_view key) {
  if (key.empty()) throw std::invalid_argument("scenario key must not be empty");
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    const std::string_view part = key.substr(start, dot == std::string_view::npos ? std::string_view::npos : dot - start);
    if (part.empty()) throw std::invalid_argument(fmt::format("malformed scenario key '{}'", key));
    parts.push_back(part);
    if (dot == std::string_view::npos) break;
    start = dot + 1;
  }
  return parts;
}

std::string type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table: return "table";
    case toml::node_type::array: return "array";
    case toml::node_type::string: return "string";
    case toml::node_type::integer: return "integer";
    case toml::node_type::floating_point: return "float";
    case toml::node_type::boolean: return "boolean";
    case toml::node_type::date: return "date";
    case toml::node_type::time: return "time";
    case toml::node_type::date_time: return "date-time";
    default: return "none";
  }
}

std::string quoted(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          out += fmt::format("\\u{:04x}", static_cast<unsigned>(c));
        } else {
          out += c;
        }
    }
  }
  out += '"';
  return out;
}

std::string allowed_strings_text(const std::vector<std::string>& allowed) {
  std::string text = "one of ";
  for (std::size_t i = 0; i < allowed.size(); ++i) {
    if (i > 0) text += ", ";
    text += quoted(allowed[i]);
  }
  return text;
}

// Optimal string alignment distance (Levenshtein plus adjacent transpositions, so "dampign" -> "damping" is 1).
std::size_t edit_distance(std::string_view a, std::string_view b) {
  const std::size_t n = a.size();
  const std::size_t m = b.size();
  std::vector<std::size_t> d((n + 1) * (m + 1));
  auto at = [m, &d](std::size_t i, std::size_t j) -> std::size_t& { return d[i * (m + 1) + j]; };
  for (std::size_t i = 0; i <= n; ++i) at(i, 0) = i;
  for (std::size_t j = 0; j <= m; ++j) at(0, j) = j;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      std::size_t best = std::min({at(i - 1, j) + 1, at(i, j - 1) + 1, at(i - 1, j - 1) + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) best = std::min(best, at(i - 2, j - 2) + 1);
      at(i, j) = best;
    }
  }
  return at(n, m);
}

std::vector<std::string> to_strings(std::initializer_list<std::string_view> list) {
  std::vector<std::string> out;
  out.reserve(list.size());
  for (const auto& s : list) out.emplace_back(s);
  return out;
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------
// Construction

ScenarioTable::ScenarioTable(std::shared_ptr<Document> document, std::size_t table_id, std::string path)
    : document_(std::move(document)), table_id_(table_id), path_(std::move(path)) {}

ScenarioTable ScenarioTable::from_string(std::string text, std::string source_name) {
  auto document = std::make_shared<Document>();
  document->source_name = std::move(source_name);
  if (text.size() > kMaxTextBytes) {
    throw ScenarioError(fmt::format("{}: scenario text is {} bytes; allowed at most {} bytes", document->source_name,
                                    text.size(), kMaxTextBytes));
  }
  document->text = std::move(text);
  document->hash = fnv1a_64(document->text);
  try {
    document->root = toml::parse(document->text, document->source_name);
  } catch (const toml::parse_error& error) {
    const auto& begin = error.source().begin;
    throw ScenarioError(fmt::format("{}:{}:{}: TOML parse error: {}", document->source_name, begin.line, begin.column,
                                    error.description()));
  }
  const std::size_t root_id = document->add_table(&document->root);
  return ScenarioTable(std::move(document), root_id, "");
}

ScenarioTable ScenarioTable::from_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    throw ScenarioError(fmt::format("cannot open scenario file '{}': {}", path, std::strerror(errno)));
  }
  struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
  } closer{fd};
  struct stat info {};
  if (::fstat(fd, &info) != 0) {
    throw ScenarioError(fmt::format("cannot open scenario file '{}': {}", path, std::strerror(errno)));
  }
  if (S_ISDIR(info.st_mode)) {
    throw ScenarioError(fmt::format("cannot open scenario file '{}': {}", path, std::strerror(EISDIR)));
  }
  if (!S_ISREG(info.st_mode)) {
    throw ScenarioError(fmt::format("cannot open scenario file '{}': not a regular file", path));
  }
  if (static_cast<std::uint64_t>(info.st_size) > kMaxTextBytes) {
    throw ScenarioError(fmt::format("scenario file '{}' is {} bytes; allowed at most {} bytes", path, info.st_size,
                                    kMaxTextBytes));
  }
  std::string text(static_cast<std::size_t>(info.st_size), '\0');
  std::size_t got = 0;
  while (got < text.size()) {
    const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw ScenarioError(fmt::format("cannot read scenario file '{}': {}", path, std::strerror(errno)));
    }
    if (n == 0) break;  // file shrank while reading: parse what is there
    got += static_cast<std::size_t>(n);
  }
  text.resize(got);
  return from_string(std::move(text), path);
}

const std::string& ScenarioTable::source_name() const { return document_->source_name; }
const std::string& ScenarioTable::text() const { return document_->text; }
std::uint64_t ScenarioTable::text_hash() const { return document_->hash; }

// ---------------------------------------------------------------------------------------------------------
// Lookup

namespace {

struct Lookup {
  const toml::node* node = nullptr;  // nullptr: absent
  std::string full_path;             // full dotted path of the key asked for
};

}  // namespace

// Resolves a (possibly dotted) key relative to this table, recording every component as asked for and
// every intermediate table as entered.
static Lookup resolve(ScenarioTable::Document& document, const toml::table* table, const std::string& base_path,
                      std::string_view key, bool mark_intermediates) {
  const auto parts = split_key(key);
  Lookup result;
  std::string path = base_path;
  const toml::table* current = table;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    document.asked[without_indices(path)].insert(std::string(parts[i]));
    const std::string child_path = join_path(path, parts[i]);
    const toml::node* child = current->get(parts[i]);
    if (child == nullptr) {
      result.full_path = join_path(base_path, key);
      return result;
    }
    if (i + 1 == parts.size()) {
      result.node = child;
      result.full_path = child_path;
      return result;
    }
    if (!child->is_table()) {
      throw ScenarioError(fmt::format("{}: key '{}' has type {}; expected table", document.source_name, child_path,
                                      type_name(*child)));
    }
    if (mark_intermediates) document.read.insert(child_path);
    current = child->as_table();
    path = child_path;
  }
  return result;
}

namespace {

[[noreturn]] void throw_missing(const ScenarioTable::Document& document, const std::string& full_path) {
  throw ScenarioError(fmt::format("{}: missing required key '{}'", document.source_name, full_path));
}

[[noreturn]] void throw_type(const ScenarioTable::Document& document, const std::string& full_path,
                             const toml::node& node, std::string_view expected) {
  throw ScenarioError(fmt::format("{}: key '{}' has type {}; expected {}", document.source_name, full_path,
                                  type_name(node), expected));
}

double number_value(const ScenarioTable::Document& document, const std::string& full_path, const toml::node& node,
                    const RealRange& allowed) {
  double value = 0.0;
  if (const auto* f = node.as_floating_point()) {
    value = f->get();
  } else if (const auto* i = node.as_integer()) {
    value = static_cast<double>(i->get());
  } else {
    throw_type(document, full_path, node, "number");
  }
  if (!std::isfinite(value)) {
    throw ScenarioError(
        fmt::format("{}: key '{}' = {} is not a finite number", document.source_name, full_path, value));
  }
  if (!allowed.contains(value)) {
    throw ScenarioError(fmt::format("{}: key '{}' = {} is out of range; allowed {}", document.source_name, full_path,
                                    value, allowed.describe()));
  }
  return value;
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------
// Getters

double ScenarioTable::real(std::string_view key, const RealRange& allowed) const {
  const Lookup found = resolve(*document_, document_->tables[table_id_], path_, key, true);
  if (found.node == nullptr) throw_missing(*document_, found.full_path);
  document_->read.insert(found.full_path);
  return number_value(*document_, found.full_path, *found.node, allowed);
}

double ScenarioTable::real(std::string_view key, double default_value, const RealRange& allowed) const {
  if (!std::isfinite(default_value) || !allowed.contains(default_value)) {
    throw std::invalid_argument(
        fmt::format("default {} for scenario key '{}' is not allowed ({})", default_value, key, allowed.describe()));
  }
  const Lookup found = resolve(*document_, document_->tables[table_id_], path_, key, true);
  if (found.node == nullptr) return default_value;
  document_->read.insert(found.full_path);
  return number_value(*document_, found.full_path, *found.node, allowed);
}

namespace {

std::int64_t integer_value(const ScenarioTable::Document& document, const std::string& full_path,
                           const toml::node& node, const IntegerRange& allowed) {
  std::int64_t value = 0;
  if (const auto* i = node.as_integer()) {
    value = i->get();
  } else if (const auto* f = node.as_floating_point()) {
    // Accept integral floats such as 1e6 (TOML has no integer exponent form); 2^63 is the first value too large.
    const double x = f->get();
    if (!std::isfinite(x) || std::trunc(x) != x || !(std::fabs(x) < 9223372036854775808.0)) {
      throw ScenarioError(
          fmt::format("{}: key '{}' = {} is not an integer", document.source_name, full_path, x));
    }
    value = static_cast<std::int64_t>(x);
  } else {
    throw_type(document, full_path, node, "integer");
  }
  if (!allowed.contains(value)) {
    throw ScenarioError(fmt::format("{}: key '{}' = {} is out of range; allowed {}", document.source_name, full_path,
                                    value, allowed.describe()));
  }
  return value;
}

}  // namespace

std::int64_t ScenarioTable::integer(std::string_view key, const IntegerRange& allowed) const {
  const Lookup found = resolve(*document_, document_->tables[table_id_], path_, key, true);
  if (found.node == nullptr) throw_missing(*document_, found.full_path);
  document_->read.insert(found.full_path);
  return integer_value(*document_, found.full_path, *found.node, allowed);
}

std::int64_t ScenarioTable::integer(std::string_view key, std::int64_t default_value,
                                    const IntegerRange& allowed) const {
  if (!allowed.contains(default_value)) {
    throw std::invalid_argument(
        fmt::format("default {} for scenario key '{}' is not allowed ({})", default_value, key, allowed.describe()));
  }
  const Lookup found = resolve(*document_, document_->tables[table_id_], path_, key, true);
  if (found.node == nullptr) return default_value;
  document_->read.insert(found.full_path);
  return integer_value(*document_, found.full_path, *found.node, allowed);
}

bool ScenarioTable::boolean(std::string_view key) const {
  const Lookup found = resolve(*document_, document_->tables[table_id_], path_, key, true);
  if (found.node == nullptr) throw_missing(*document_, found.full_path);
  document_->read.insert(found.full_path);
  const auto* b = found.node->as_boolean();
  if (b == nullptr) throw_type(*document_, found.full_path, *found.node, "boolean");
  return b->get();
}

bool ScenarioTable::boolean(std::string_view key, bool default_value) const {
  const Lookup found = resolve(*document_, document_->tables[table_id_], path_, key, true);
  if (found.node == nullptr) return default_value;
  document_->read.insert(found.full_path);
  const auto* b = found.node->as_boolean();
  if (b == nullptr) throw_type(*document_, found.full_path, *found.node, "boolean");
  return b->get();
}

namespace {

std::string string_value(const ScenarioTable::Document& document, const std::string& full_path, const toml::node& node,
                         const std::vector<std::string>& allowed) {
  const auto* s = node.as_string();
  if (s == nullptr) throw_type(document, full_path, node, "string");
  const std::string& value = s->get();
  if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), value) == allowed.end()) {
    throw ScenarioError(fmt::format("{}: key '{}' = {} is not allowed; allowed {}", document.source_name, full_path,
                                    quoted(value), allowed_strings_text(allowed)));
  }
  return value;
}

}  // namespace

std::string ScenarioTable::string(std::string_view key, const std::vector<std::string>& allowed) const {
  const Lookup found = resolve(*document_, document_->tables[table_id_], path_, key, true);
  if (found.node == nullptr) throw_missing(*document_, found.full_path);
  document_->read.insert(found.full_path);
  return string_value(*document_, found.full_path, *found.node, allowed);
}

std::string ScenarioTable::string(std::string_view key, std::string_view default_value,
                                  const std::vector<std::string>& allowed) const {
  if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), default_value) == allowed.end()) {
    throw std::invalid_argument(fmt::format("default {} for scenario key '{}' is not allowed ({})",
                                            quoted(default_value), key, allowed_strings_text(allowed)));
  }
  const Lookup found = resolve(*document_, document_->tables[table_id_], path_, key, true);
  if (found.node == nullptr) return std::string(default_value);
  document_->read.insert(found.full_path);
  return string_value(*document_, found.full_path, *found.node, allowed);
}

std::string ScenarioTable::string(std::string_view key, std::initializer_list<std::string_view> allowed) const {
  return string(key, to_strings(allowed));
}

std::string ScenarioTable::string(std::string_view key, std::string_view default_value,
                                  std::initializer_list<std::string_view> allowed) const {
  return string(key, default_value, to_strings(allowed));
}

namespace {

std::vector<double> real_array_value(const ScenarioTable::Document& document, const std::string& full_path,
                                     const toml::node& node, const ArraySize& size, const RealRange& allowed) {
  const auto* array = node.as_array();
  if (array == nullptr) throw_type(document, full_path, node, "array of numbers");
  if (!size.contains(array->size())) {
    throw ScenarioError(fmt::format("{}: key '{}' has {} element{}; allowed {}", document.source_name, full_path,
                                    array->size(), array->size() == 1 ? "" : "s", size.describe()));
  }
  std::vector<double> values;
  values.reserve(array->size());
  for (std::size_t i = 0; i < array->size(); ++i) {
    values.push_back(number_value(document, fmt::format("{}[{}]", full_path, i), *array->get(i), allowed));
  }
  return values;
}

}  // namespace

std::vector<double> ScenarioTable::real_array(std::string_view key, const ArraySize& size,
                                              const RealRange& allowed) const {
  const Lookup found = resolve(*document_, document_->tables[table_id_], path_, key, true);
  if (found.node == nullptr) throw_missing(*document_, found.full_path);
  document_->read.insert(found.full_path);
  return real_array_value(*document_, found.full_path, *found.node, size, allowed);
}

std::vector<double> ScenarioTable::real_array(std::string_view key, const std::vector<double>& default_value,
                                              const ArraySize& size, const RealRange& allowed) const {
  if (!size.contains(default_value.size()) ||
      !std::all_of(default_value.begin(), default_value.end(),
                   [&](double v) { return std::isfinite(v) && allowed.contains(v); })) {
    throw std::invalid_argument(fmt::format("default for scenario key '{}' is not allowed ({}; {})", key,
                                            size.describe(), allowed.describe()));
  }
  const Lookup found = resolve(*document_, document_->tables[table_id_], path_, key, true);
  if (found.node == nullptr) return default_value;
  document_->read.insert(found.full_path);
  return real_array_value(*document_, found.full_path, *found.node, size, allowed);
}

namespace {

std::vector<std::string> string_array_value(const ScenarioTable::Document& document, const std::string& full_path,
                                            const toml::node& node, const ArraySize& size,
                                            const std::vector<std::string>& allowed) {
  const auto* array = node.as_array();
  if (array == nullptr) throw_type(document, full_path, node, "array of strings");
  if (!size.contains(array->size())) {
    throw ScenarioError(fmt::format("{}: key '{}' has {} element{}; allowed {}", document.source_name, full_path,
                                    array->size(), array->size() == 1 ? "" : "s", size.describe()));
  }
  std::vector<std::string> values;
  values.reserve(array->size());
  for (std::size_t i = 0; i < array->size(); ++i) {
    values.push_back(string_value(document, fmt::format("{}[{}]", full_path, i), *array->get(i), allowed));
  }
  return values;
}

}  // namespace

std::vector<std::string> ScenarioTable::string_array(std::string_view key, const ArraySize& size,
                                                     const std::vector<std::string>& allowed) const {
  const Lookup found = resolve(*document_, document_->tables[table_id_], path_, key, true);
  if (found.node == nullptr) throw_missing(*document_, found.full_path);
  document_->read.insert(found.full_path);
  return string_array_value(*document_, found.full_path, *found.node, size, allowed);
}

std::vector<std::string> ScenarioTable::string_array(std::string_view key,
                                                     const std::vector<std::string>& default_value,
                                                     const ArraySize& size,
                                                     const std::vector<std::string>& allowed) const {
  const bool default_allowed =
      size.contains(default_value.size()) &&
      std::all_of(default_value.begin(), default_value.end(), [&](const std::string& v) {
        return allowed.empty() || std::find(allowed.begin(), allowed.end(), v) != allowed.end();
      });
  if (!default_allowed) {
    throw std::invalid_argument(fmt::format("default for scenario key '{}' is not allowed ({}; {})", key,
                                            size.describe(), allowed_strings_text(allowed)));
  }
  const Lookup found = resolve(*document_, document_->tables[table_id_], path_, key, true);
  if (found.node == nullptr) return default_value;
  document_->read.insert(found.full_path);
  return string_array_value(*document_, found.full_path, *found.node, size, allowed);
}

ScenarioTable ScenarioTable::table(std::string_view key) const {
  auto sub = optional_table(key);
  if (!sub) throw_missing(*document_, join_path(path_, key));
  return std::move(*sub);
}

std::optional<ScenarioTable> ScenarioTable::optional_table(std::string_view key) const {
  const Lookup found = resolve(*document_, document_->tables[table_id_], path_, key, true);
  if (found.node == nullptr) return std::nullopt;
  const auto* sub = found.node->as_table();
  if (sub == nullptr) throw_type(*document_, found.full_path, *found.node, "table");
  document_->read.insert(found.full_path);
  return ScenarioTable(document_, document_->add_table(sub), found.full_path);
}

std::vector<ScenarioTable> ScenarioTable::table_array(std::string_view key, const ArraySize& size) const {
  const Lookup found = resolve(*document_, document_->tables[table_id_], path_, key, true);
  std::vector<ScenarioTable> tables;
  if (found.node == nullptr) {
    if (!size.contains(0)) throw_missing(*document_, found.full_path);
    return tables;
  }
  const auto* array = found.node->as_array();
  if (array == nullptr) throw_type(*document_, found.full_path, *found.node, "array of tables");
  if (!size.contains(array->size())) {
    throw ScenarioError(fmt::format("{}: key '{}' has {} element{}; allowed {}", document_->source_name,
                                    found.full_path, array->size(), array->size() == 1 ? "" : "s", size.describe()));
  }
  document_->read.insert(found.full_path);
  for (std::size_t i = 0; i < array->size(); ++i) {
    const std::string element_path = fmt::format("{}[{}]", found.full_path, i);
    const auto* element = array->get(i)->as_table();
    if (element == nullptr) throw_type(*document_, element_path, *array->get(i), "table");
    document_->read.insert(element_path);
    tables.push_back(ScenarioTable(document_, document_->add_table(element), element_path));
  }
  return tables;
}

bool ScenarioTable::contains(std::string_view key) const {
  const auto parts = split_key(key);
  std::string path = path_;
  const toml::table* current = document_->tables[table_id_];
  for (std::size_t i = 0; i < parts.size(); ++i) {
    document_->asked[without_indices(path)].insert(std::string(parts[i]));
    const toml::node* child = current->get(parts[i]);
    if (child == nullptr) return false;
    if (i + 1 == parts.size()) return true;
    if (!child->is_table()) return false;
    current = child->as_table();
    path = join_path(path, parts[i]);
  }
  return false;
}

void ScenarioTable::ignore(std::string_view key) const {
  const Lookup found = resolve(*document_, document_->tables[table_id_], path_, key, true);
  document_->ignored.insert(found.full_path);
}

ScenarioError ScenarioTable::error(std::string_view key, std::string_view problem) const {
  return ScenarioError(fmt::format("{}: key '{}' {}", document_->source_name, join_path(path_, key), problem));
}

// ---------------------------------------------------------------------------------------------------------
// Unknown keys

namespace {

struct UnknownKey {
  std::string path;
  std::string parent;
  std::string key;
  toml::source_position position;
};

void collect_unknown(const ScenarioTable::Document& document, const toml::table& table, const std::string& path,
                     std::vector<UnknownKey>& unknown) {
  for (const auto& [key, node] : table) {
    const std::string full = join_path(path, key.str());
    if (document.ignored.count(full) != 0) continue;
    if (document.read.count(full) == 0) {
      unknown.push_back({full, path, std::string(key.str()), key.source().begin});
      continue;
    }
    if (const auto* sub = node.as_table()) {
      collect_unknown(document, *sub, full, unknown);
    } else if (const auto* array = node.as_array()) {
      for (std::size_t i = 0; i < array->size(); ++i) {
        const std::string element_path = fmt::format("{}[{}]", full, i);
        const auto* element = array->get(i)->as_table();
        if (element != nullptr && document.read.count(element_path) != 0) {
          collect_unknown(document, *element, element_path, unknown);
        }
      }
    }
  }
}

std::string suggestion(const ScenarioTable::Document& document, const UnknownKey& unknown) {
  const auto candidates = document.asked.find(without_indices(unknown.parent));
  if (candidates == document.asked.end()) return "";
  std::string best;
  std::size_t best_distance = 0;
  for (const auto& candidate : candidates->second) {
    if (candidate == unknown.key) continue;
    const std::size_t distance = edit_distance(unknown.key, candidate);
    if (best.empty() || distance < best_distance) {
      best = candidate;
      best_distance = distance;
    }
  }
  // Suggest only plausible typos: up to a third of the key's length, at least 1 and at most 3 edits.
  const std::size_t limit = std::clamp<std::size_t>(unknown.key.size() / 3, 1, 3);
  if (best.empty() || best_distance > limit) return "";
  return fmt::format(" (did you mean '{}'?)", join_path(unknown.parent, best));
}

}  // namespace

void ScenarioTable::finish() const {
  std::vector<UnknownKey> unknown;
  collect_unknown(*document_, *document_->tables[table_id_], path_, unknown);
  if (unknown.empty()) return;
  std::stable_sort(unknown.begin(), unknown.end(), [](const UnknownKey& a, const UnknownKey& b) {
    if (a.position.line != b.position.line) return a.position.line < b.position.line;
    return a.position.column < b.position.column;
  });
  std::string message =
      fmt::format("{}: unknown key '{}'{}", document_->source_name, unknown[0].path, suggestion(*document_, unknown[0]));
  if (unknown.size() > 1) {
    message += "; also unknown:";
    for (std::size_t i = 1; i < unknown.size(); ++i) {
      message += fmt::format("{} '{}'{}", i == 1 ? "" : ",", unknown[i].path, suggestion(*document_, unknown[i]));
    }
  }
  throw ScenarioError(message);
}

}  // namespace demfdm
