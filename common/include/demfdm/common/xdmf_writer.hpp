#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "demfdm/common/h5_file.hpp"

namespace demfdm {

// XDMF 3 (eXtensible Data Model and Format) light-data files: XML that points into an HDF5 file so that
// ParaView / VisIt open the heavy data directly (ParaView: "XDMF Reader" or "Xdmf3 Reader").
// Each data item is written as `h5_file:/dataset/path`; `h5_file` is resolved relative to the .xmf file, so
// pass the HDF5 file's name relative to where the .xmf is written (normally its bare file name).

enum class XdmfNumberType { kFloat64, kInt64, kInt32, kUInt8 };

// One dataset of the HDF5 file as it appears in the XML.
struct XdmfDataRef {
  std::string dataset_path;  // "/snapshots/000001/position"
  H5Dims dims;               // its shape, as written
  XdmfNumberType number_type = XdmfNumberType::kFloat64;
};

// The reference to a dataset already written, with dims and number type read back from the file
// (Float64, Int64, Int32 or UInt8 storage; anything else throws H5Error).
XdmfDataRef xdmf_data_ref(const H5File& file, std::string_view dataset_path);

enum class XdmfCenter { kNode, kCell };
// kScalar: dims {N} or {N, 1}; kVector: {N, 3} (ParaView draws arrows from 3 components: store 2D vectors
// with a zero z column) or {N, 2}; kTensor6: {N, 6} in XDMF order xx, yy, zz, xy, yz, xz; kMatrix: {N, k}.
// A 2D stress may also be written as separate scalars (sxx, syy, sxy, szz).
enum class XdmfAttributeType { kScalar, kVector, kTensor6, kMatrix };

struct XdmfAttribute {
  std::string name;
  XdmfAttributeType type = XdmfAttributeType::kScalar;
  XdmfCenter center = XdmfCenter::kNode;
  XdmfDataRef data;
};

// One particle snapshot: N points (Polyvertex topology, one vertex cell per particle) with point attributes.
struct XdmfParticleStep {
  double time = 0.0;
  XdmfDataRef positions;  // {N, 2} (XY) or {N, 3} (XYZ), Float64
  std::vector<XdmfAttribute> attributes;  // Node-centred
};

// One snapshot of a 2D grid of quadrilaterals: node coordinates (may move between steps), connectivity
// (0-based node indices, counter-clockwise), node and cell attributes.
struct XdmfQuadGridStep {
  double time = 0.0;
  XdmfDataRef node_positions;  // {nodes, 2}, Float64
  XdmfDataRef quads;           // {cells, 4}, integer
  std::vector<XdmfAttribute> attributes;
};

// One snapshot of a set of straight lines (Polyline topology, two nodes per element): contact force chains drawn
// between the two bodies of each contact, or wall segments. Cell attributes are per line.
struct XdmfLineStep {
  double time = 0.0;
  XdmfDataRef node_positions;  // {nodes, 2} or {nodes, 3}, Float64
  XdmfDataRef lines;           // {lines, 2}, integer node indices (0-based)
  std::vector<XdmfAttribute> attributes;
};

// One temporal collection (`<Grid CollectionType="Temporal">`) named `series_name`, for a document holding
// several side by side (xdmf_document): ParaView opens each as a block of one multiblock dataset.
std::string particle_series_collection(std::string_view h5_file, std::string_view series_name,
                                       const std::vector<XdmfParticleStep>& steps);
std::string line_series_collection(std::string_view h5_file, std::string_view series_name,
                                   const std::vector<XdmfLineStep>& steps);
// The XDMF document around the given collections.
std::string xdmf_document(const std::vector<std::string>& collections);

// A whole XDMF document holding one temporal collection named `series_name` with one uniform grid per step.
// Throws std::invalid_argument for inconsistent dims (e.g. an attribute whose length matches neither the
// point nor the cell count).
std::string particle_series_xdmf(std::string_view h5_file, std::string_view series_name,
                                 const std::vector<XdmfParticleStep>& steps);
std::string quad_grid_series_xdmf(std::string_view h5_file, std::string_view series_name,
                                  const std::vector<XdmfQuadGridStep>& steps);

// Writes `text` to `path` through a temporary file and a rename, so a reader (or a killed run) never sees a
// half-written file. Rewrite the .xmf after each snapshot; each rewrite costs about 1 KB of XML per step so far
// (so the total grows with the square of the snapshot count: past a few hundred snapshots, rewrite every k-th
// time and once at the end). Throws std::runtime_error naming the path.
void write_text_file_atomically(const std::string& path, std::string_view text);

}  // namespace demfdm
