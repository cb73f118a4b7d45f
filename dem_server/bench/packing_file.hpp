#pragma once
#include <string>
#include <vector>

namespace demfdm::dem::bench {

// A settled packing from the benchmark data: one disk per row (id radius x y vx vy omega_z mass), box width
// from the "# box x 0 W ..." header line.
struct Packing {
  double width = 0.0, height = 0.0;
  std::vector<double> radius, x, y, vx, vy, omega, mass;
};

// Reads a gzip-compressed packing through `gzip -dc`; throws std::runtime_error naming the file on failure.
Packing read_packing(const std::string& path);

// Directory of the benchmark packings: $DEMFDM_BENCH_DATA, else the build-time default.
std::string bench_data_dir();

}  // namespace demfdm::dem::bench
