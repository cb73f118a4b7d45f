#include "packing_file.hpp"

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace demfdm::dem::bench {

std::string bench_data_dir() {
  if (const char* env = std::getenv("DEMFDM_BENCH_DATA"); env != nullptr && *env != '\0') return env;
  return DEMFDM_BENCH_DATA_DIR;
}

Packing read_packing(const std::string& path) {
  for (char c : path) {
    if (c == '\'' ) throw std::runtime_error("packing path must not contain a quote: " + path);
  }
  std::FILE* pipe = popen(("gzip -dc '" + path + "'").c_str(), "r");
  if (pipe == nullptr) throw std::runtime_error("cannot run gzip on " + path);
  std::string text;
  char buffer[1 << 16];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) text.append(buffer, n);
  const int status = pclose(pipe);
  if (status != 0 || text.empty()) throw std::runtime_error("cannot read packing " + path + " (gzip failed)");
  Packing p;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (line[0] == '#') {
      double x0, x1, y0, y1;
      if (std::sscanf(line.c_str(), "# box x %lf %lf y %lf %lf", &x0, &x1, &y0, &y1) == 4) {
        p.width = x1 - x0;
        p.height = y1 - y0;
      }
      continue;
    }
    double id, r, x, y, vx, vy, w, m;
    if (std::sscanf(line.c_str(), "%lf %lf %lf %lf %lf %lf %lf %lf", &id, &r, &x, &y, &vx, &vy, &w, &m) != 8) {
      throw std::runtime_error("bad packing line in " + path + ": " + line);
    }
    p.radius.push_back(r);
    p.x.push_back(x);
    p.y.push_back(y);
    p.vx.push_back(vx);
    p.vy.push_back(vy);
    p.omega.push_back(w);
    p.mass.push_back(m);
  }
  if (p.width <= 0.0 || p.radius.empty()) throw std::runtime_error("packing " + path + " has no box or no disks");
  return p;
}

}  // namespace demfdm::dem::bench
