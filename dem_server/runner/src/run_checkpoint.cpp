#include "demfdm/dem_server/run_checkpoint.hpp"

#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace demfdm::dem_server {

namespace {

constexpr char kMagic[8] = {'D', 'E', 'M', 'R', 'U', 'N', '0', '1'};
constexpr std::uint64_t kMaxBytes = std::uint64_t{1} << 36;

void put_u64(std::ostream& out, std::uint64_t v) { out.write(reinterpret_cast<const char*>(&v), sizeof v); }
void put_string(std::ostream& out, const std::string& s) {
  put_u64(out, s.size());
  out.write(s.data(), static_cast<std::streamsize>(s.size()));
}

std::uint64_t get_u64(std::istream& in, const std::string& path) {
  std::uint64_t v = 0;
  in.read(reinterpret_cast<char*>(&v), sizeof v);
  if (!in) throw std::runtime_error("run checkpoint " + path + " is truncated");
  return v;
}

// Bytes from the read position to the end: a corrupt length is refused before anything is allocated.
std::uint64_t bytes_left(std::istream& in) {
  const auto here = in.tellg();
  in.seekg(0, std::ios::end);
  const auto end = in.tellg();
  in.seekg(here);
  return (here >= 0 && end >= here) ? static_cast<std::uint64_t>(end - here) : 0;
}

std::string get_string(std::istream& in, const std::string& path) {
  const std::uint64_t n = get_u64(in, path);
  if (n > kMaxBytes || n > bytes_left(in)) throw std::runtime_error("run checkpoint " + path + " is corrupt (length)");
  std::string s(n, '\0');
  in.read(s.data(), static_cast<std::streamsize>(n));
  if (!in) throw std::runtime_error("run checkpoint " + path + " is truncated");
  return s;
}

}  // namespace

RunCheckpoint make_run_checkpoint(const std::string& scene, std::uint64_t scenario_hash,
                                  std::uint64_t loading_start_cycle, const dem::RandomStream& random,
                                  std::vector<double> scene_state, const dem::Model& model) {
  RunCheckpoint c;
  c.scene = scene;
  c.scenario_hash = scenario_hash;
  c.loading_start_cycle = loading_start_cycle;
  std::ostringstream rng;
  rng << random.engine();
  c.random_state = rng.str();
  c.scene_state = std::move(scene_state);
  std::ostringstream bytes;
  model.save(bytes);
  c.model_bytes = bytes.str();
  return c;
}

void write_run_checkpoint(const std::string& path, const RunCheckpoint& c) {
  // Through a temporary file and a rename: a run killed while writing leaves the previous checkpoint intact.
  const std::string temporary = path + ".partial";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write run checkpoint " + temporary);
    out.write(kMagic, sizeof kMagic);
    put_string(out, c.scene);
    put_u64(out, c.scenario_hash);
    put_u64(out, c.loading_start_cycle);
    put_string(out, c.random_state);
    put_u64(out, c.scene_state.size());
    out.write(reinterpret_cast<const char*>(c.scene_state.data()),
              static_cast<std::streamsize>(c.scene_state.size() * sizeof(double)));
    put_string(out, c.model_bytes);
    if (!out) throw std::runtime_error("cannot write run checkpoint " + temporary);
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) throw std::runtime_error("cannot rename " + temporary);
}

RunCheckpoint read_run_checkpoint(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open run checkpoint " + path);
  char magic[8] = {};
  in.read(magic, sizeof magic);
  if (!in || std::memcmp(magic, kMagic, sizeof kMagic) != 0) {
    throw std::runtime_error(path + " is not a DEM run checkpoint of this format version");
  }
  RunCheckpoint c;
  c.scene = get_string(in, path);
  c.scenario_hash = get_u64(in, path);
  c.loading_start_cycle = get_u64(in, path);
  c.random_state = get_string(in, path);
  const std::uint64_t n = get_u64(in, path);
  if (n > kMaxBytes / sizeof(double) || n * sizeof(double) > bytes_left(in)) {
    throw std::runtime_error("run checkpoint " + path + " is corrupt (length)");
  }
  c.scene_state.resize(n);
  in.read(reinterpret_cast<char*>(c.scene_state.data()), static_cast<std::streamsize>(n * sizeof(double)));
  if (!in) throw std::runtime_error("run checkpoint " + path + " is truncated");
  c.model_bytes = get_string(in, path);
  return c;
}

dem::Model model_of(const RunCheckpoint& checkpoint) {
  std::istringstream in(checkpoint.model_bytes);
  return dem::Model::load(in);
}

void restore_random(const RunCheckpoint& checkpoint, dem::RandomStream& random) {
  std::istringstream in(checkpoint.random_state);
  in >> random.engine();
  if (!in) throw std::runtime_error("run checkpoint has a corrupt random state");
}

}  // namespace demfdm::dem_server
