// Writes a small HDF5 file with particle snapshots and a deforming quadrilateral grid plus the two XDMF files
// that describe it, into the folder given as the only argument. check_xdmf.py then parses the XML and checks
// every data item against the HDF5 file (the test a ParaView user would otherwise do by hand).
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "demfdm/common/h5_file.hpp"
#include "demfdm/common/snapshot_group.hpp"
#include "demfdm/common/xdmf_writer.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUTPUT_DIR\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  using namespace demfdm;
  H5File file = H5File::create(dir + "/example.h5");

  // Grid: 2 x 1 quadrilaterals, nodes numbered row by row, counter-clockwise connectivity.
  const std::vector<std::int32_t> quads = {0, 1, 4, 3, 1, 2, 5, 4};
  file.write_dataset("/mesh/quads", quads, {2, 4});

  std::vector<XdmfParticleStep> particle_steps;
  std::vector<XdmfQuadGridStep> grid_steps;
  for (std::uint64_t s = 0; s < 3; ++s) {
    const double time = 0.1 * static_cast<double>(s);
    const std::string group = create_snapshot_group(file, s, time, 100 * s);
    const std::uint64_t n = 4 + s;  // particle count may change between snapshots
    std::vector<double> position, radius, velocity;
    for (std::uint64_t i = 0; i < n; ++i) {
      position.push_back(0.01 * static_cast<double>(i));
      position.push_back(-time);
      radius.push_back(0.004);
      velocity.insert(velocity.end(), {0.0, -1.0, 0.0});
    }
    file.write_dataset(group + "/position", position, {n, 2});
    file.write_dataset(group + "/radius", radius);
    file.write_dataset(group + "/velocity", velocity, {n, 3});
    XdmfParticleStep p;
    p.time = time;
    p.positions = {group + "/position", {n, 2}};
    p.attributes = {{"radius", XdmfAttributeType::kScalar, XdmfCenter::kNode, {group + "/radius", {n}}},
                    {"velocity", XdmfAttributeType::kVector, XdmfCenter::kNode, {group + "/velocity", {n, 3}}}};
    particle_steps.push_back(p);

    std::vector<double> node_xy, displacement;
    for (int j = 0; j < 2; ++j) {
      for (int i = 0; i < 3; ++i) {
        const double uy = -0.01 * time * j;
        node_xy.insert(node_xy.end(), {0.5 * i, 1.0 * j + uy});
        displacement.insert(displacement.end(), {0.0, uy, 0.0});
      }
    }
    const std::vector<double> sxx = {-1e3 * time, -2e3 * time};
    std::vector<double> stress;
    for (int c = 0; c < 2; ++c) stress.insert(stress.end(), {sxx[c], 2 * sxx[c], 0.5 * sxx[c], 10.0, 0.0, 0.0});
    file.write_dataset(group + "/node_xy", node_xy, {6, 2});
    file.write_dataset(group + "/displacement", displacement, {6, 3});
    file.write_dataset(group + "/sxx", sxx);
    file.write_dataset(group + "/stress", stress, {2, 6});
    XdmfQuadGridStep g;
    g.time = time;
    g.node_positions = {group + "/node_xy", {6, 2}};
    g.quads = {"/mesh/quads", {2, 4}, XdmfNumberType::kInt32};
    g.attributes = {
        {"displacement", XdmfAttributeType::kVector, XdmfCenter::kNode, {group + "/displacement", {6, 3}}},
        {"sxx", XdmfAttributeType::kScalar, XdmfCenter::kCell, {group + "/sxx", {2}}},
        {"stress", XdmfAttributeType::kTensor6, XdmfCenter::kCell, {group + "/stress", {2, 6}}}};
    grid_steps.push_back(g);
    file.flush();
  }
  write_text_file_atomically(dir + "/particles.xmf", particle_series_xdmf("example.h5", "particles", particle_steps));
  write_text_file_atomically(dir + "/grid.xmf", quad_grid_series_xdmf("example.h5", "clay", grid_steps));
  return 0;
}
