#include "demfdm/sweep/variant_outcome.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "demfdm/core/exit_codes.hpp"

namespace demfdm::sweep {
namespace {

// Completion of a summary as a number for the record: the strings UnitCellResults writes.
constexpr std::array<const char*, 3> kCompletions = {"complete", "interrupted", "failed"};

double completion_code(const std::string& c) {
  for (std::size_t i = 0; i < kCompletions.size(); ++i) {
    if (c == kCompletions[i]) return static_cast<double>(i);
  }
  return -1.0;
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + "\"";
}

std::string number(double v) { return std::isfinite(v) ? fmt::format("{}", v) : std::string(); }

}  // namespace

int VariantOutcome::exit_code() const {
  const int fdm = ran_fdm ? fdm_exit : kExitRuntimeFailure;
  const int dem = ran_dem ? dem_exit : kExitRuntimeFailure;
  return std::max(fdm, dem);
}

std::array<double, VariantOutcome::kFields> VariantOutcome::pack() const {
  std::array<double, kFields> r{};
  r.fill(std::nan(""));
  r[0] = ran_fdm ? 1.0 : 0.0;
  r[1] = ran_dem ? 1.0 : 0.0;
  r[2] = fdm_exit;
  r[3] = dem_exit;
  r[4] = wall_time;
  if (summary) {
    r[5] = completion_code(summary->completion);
    r[6] = summary->final_settlement;
    r[7] = summary->stress_total;
    r[8] = summary->stress_column;
    r[9] = summary->stress_clay;
    r[10] = summary->stress_concentration_ratio;
    r[11] = static_cast<double>(summary->cycles);
  }
  return r;
}

void VariantOutcome::merge(const std::array<double, kFields>& r) {
  if (r[0] == 1.0) {
    ran_fdm = true;
    fdm_exit = static_cast<int>(r[2]);
    wall_time = r[4];
    if (r[5] == r[5]) {  // a summary was written (not NaN)
      fdm_coupled::UnitCellSummary s;
      const int c = static_cast<int>(r[5]);
      s.completion = c >= 0 && c < static_cast<int>(kCompletions.size()) ? kCompletions[c] : "unknown";
      s.final_settlement = r[6];
      s.stress_total = r[7];
      s.stress_column = r[8];
      s.stress_clay = r[9];
      s.stress_concentration_ratio = r[10];
      s.cycles = static_cast<std::uint64_t>(r[11]);
      summary = s;
    }
  }
  if (r[1] == 1.0) {
    ran_dem = true;
    dem_exit = static_cast<int>(r[3]);
  }
}

void write_sweep_table(const SweepPlan& plan, const std::vector<VariantOutcome>& outcomes, const std::string& path) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f) throw std::runtime_error(fmt::format("cannot write '{}'", tmp));
    f << "variant";
    for (const auto& k : plan.keys) f << ',' << csv_field(k);
    f << ",final_settlement_m,stress_total_Pa,stress_column_Pa,stress_clay_Pa,stress_concentration_ratio,cycles,"
         "wall_time_s,exit_code,fdm_exit,dem_exit,completion\n";
    for (std::size_t i = 0; i < plan.variants.size(); ++i) {
      const auto& v = plan.variants[i];
      const auto& o = outcomes.at(i);
      f << csv_field(v.name);
      for (const auto& value : v.values) f << ',' << csv_field(value);
      if (o.summary) {
        const auto& s = *o.summary;
        f << ',' << number(s.final_settlement) << ',' << number(s.stress_total) << ',' << number(s.stress_column)
          << ',' << number(s.stress_clay) << ',' << number(s.stress_concentration_ratio) << ',' << s.cycles;
      } else {
        f << ",,,,,,";
      }
      f << ',' << fmt::format("{:.3f}", o.wall_time) << ',' << o.exit_code() << ','
        << (o.ran_fdm ? std::to_string(o.fdm_exit) : std::string()) << ','
        << (o.ran_dem ? std::to_string(o.dem_exit) : std::string()) << ','
        << (o.summary ? o.summary->completion : std::string(o.ran_fdm ? "no_summary" : "not_run")) << '\n';
    }
    if (!f) throw std::runtime_error(fmt::format("cannot write '{}'", tmp));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::runtime_error(fmt::format("cannot rename '{}' to '{}': {}", tmp, path, ec.message()));
}

}  // namespace demfdm::sweep
