#include "demfdm/sweep/sweep_plan.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "demfdm/common/scenario_error.hpp"

namespace demfdm::sweep {
namespace {

std::vector<std::string> strings(const toml::node* node, const std::string& file, const std::string& key) {
  const auto* array = node ? node->as_array() : nullptr;
  if (!array) throw ScenarioError(fmt::format("{}: '{}' must be an array of strings", file, key));
  std::vector<std::string> out;
  for (const auto& element : *array) {
    const auto value = element.value<std::string>();
    if (!value) throw ScenarioError(fmt::format("{}: '{}' must be an array of strings", file, key));
    out.push_back(*value);
  }
  return out;
}

}  // namespace

std::string SweepPlan::variant_dir(std::size_t i) const {
  return (std::filesystem::path(out_dir) / variants.at(i).name).string();
}

SweepPlan read_sweep_plan(const std::string& path) {
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    std::ostringstream where;
    where << e.source().begin;
    throw ScenarioError(fmt::format("{}: invalid TOML at {}: {}", path, where.str(), e.description()));
  }
  SweepPlan plan;
  plan.source = path;
  const auto out_dir = root["out_dir"].value<std::string>();
  if (!out_dir || out_dir->empty()) throw ScenarioError(fmt::format("{}: 'out_dir' must be a directory name", path));
  plan.out_dir = *out_dir;
  if (const auto* t = root.get("io_timeout")) {
    const auto v = t->value<double>();
    if (!v || !(*v >= 0.05 && *v <= 86400.0)) {
      throw ScenarioError(fmt::format("{}: 'io_timeout' must be a number of seconds in [0.05, 86400]", path));
    }
    plan.io_timeout_seconds = *v;
  }
  plan.keys = strings(root.get("keys"), path, "keys");
  const auto* variants = root["variant"].as_array();
  if (!variants || variants->empty()) throw ScenarioError(fmt::format("{}: no [[variant]] tables", path));
  std::set<std::string> names;
  for (std::size_t i = 0; i < variants->size(); ++i) {
    const auto* table = (*variants)[i].as_table();
    const std::string where = fmt::format("variant[{}]", i);
    if (!table) throw ScenarioError(fmt::format("{}: '{}' must be a table", path, where));
    SweepVariant v;
    const auto name = (*table)["name"].value<std::string>();
    // The name is a folder under out_dir: one path component, nothing hidden.
    if (!name || name->empty() || name->find('/') != std::string::npos || name->front() == '.') {
      throw ScenarioError(fmt::format("{}: '{}.name' must be a folder name (no '/', not starting with '.')", path, where));
    }
    if (!names.insert(*name).second) {
      throw ScenarioError(fmt::format("{}: '{}.name' = \"{}\" is used twice", path, where, *name));
    }
    v.name = *name;
    v.values = strings(table->get("values"), path, where + ".values");
    if (v.values.size() != plan.keys.size()) {
      throw ScenarioError(fmt::format("{}: '{}.values' has {} entries, 'keys' has {}", path, where, v.values.size(),
                                      plan.keys.size()));
    }
    plan.variants.push_back(std::move(v));
  }
  return plan;
}

}  // namespace demfdm::sweep
