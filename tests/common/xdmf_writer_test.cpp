#include "demfdm/common/xdmf_writer.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace demfdm {
namespace {

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t count = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++count;
  return count;
}

XdmfParticleStep particle_step(double time, std::uint64_t index, std::uint64_t n) {
  const std::string group = "/snapshots/" + std::to_string(index);
  XdmfParticleStep step;
  step.time = time;
  step.positions = {group + "/position", {n, 2}};
  step.attributes.push_back({"radius", XdmfAttributeType::kScalar, XdmfCenter::kNode, {group + "/radius", {n}}});
  step.attributes.push_back({"velocity", XdmfAttributeType::kVector, XdmfCenter::kNode, {group + "/velocity", {n, 3}}});
  step.attributes.push_back(
      {"id", XdmfAttributeType::kScalar, XdmfCenter::kNode, {group + "/id", {n}, XdmfNumberType::kInt64}});
  return step;
}

TEST(XdmfWriter, ParticleSeriesStructure) {
  const std::string xml =
      particle_series_xdmf("run.h5", "particles", {particle_step(0.0, 0, 5), particle_step(0.5, 1, 5)});
  EXPECT_EQ(xml.rfind("<?xml version=\"1.0\"", 0), 0u);
  EXPECT_NE(xml.find("<Xdmf xmlns:xi=\"http://www.w3.org/2001/XInclude\" Version=\"3.0\">"), std::string::npos);
  EXPECT_NE(xml.find("<Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">"),
            std::string::npos);
  EXPECT_EQ(count_of(xml, "GridType=\"Uniform\""), 2u);
  EXPECT_NE(xml.find("<Time Value=\"0\"/>"), std::string::npos);
  EXPECT_NE(xml.find("<Time Value=\"0.5\"/>"), std::string::npos);
  EXPECT_EQ(count_of(xml, "<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"5\" NodesPerElement=\"1\"/>"), 2u);
  EXPECT_EQ(count_of(xml, "<Geometry GeometryType=\"XY\">"), 2u);
  EXPECT_NE(xml.find("<DataItem Dimensions=\"5 2\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">"
                     "run.h5:/snapshots/1/position</DataItem>"),
            std::string::npos);
  EXPECT_NE(xml.find("<Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">"), std::string::npos);
  EXPECT_NE(xml.find("Dimensions=\"5\" NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">run.h5:/snapshots/0/id<"),
            std::string::npos);
  // Every opened element is closed.
  EXPECT_EQ(count_of(xml, "<Grid "), count_of(xml, "</Grid>"));
  EXPECT_EQ(count_of(xml, "<Attribute "), count_of(xml, "</Attribute>"));
  EXPECT_EQ(count_of(xml, "<DataItem "), count_of(xml, "</DataItem>"));
  EXPECT_EQ(count_of(xml, "<Geometry "), count_of(xml, "</Geometry>"));
  EXPECT_EQ(xml.substr(xml.size() - 8), "</Xdmf>\n");
}

TEST(XdmfWriter, QuadGridSeriesStructure) {
  XdmfQuadGridStep step;
  step.time = 1.25;
  step.node_positions = {"/snapshots/000000/node_xy", {6, 2}};
  step.quads = {"/mesh/quads", {2, 4}, XdmfNumberType::kInt32};
  step.attributes.push_back(
      {"displacement", XdmfAttributeType::kVector, XdmfCenter::kNode, {"/snapshots/000000/u", {6, 3}}});
  step.attributes.push_back(
      {"sxx", XdmfAttributeType::kScalar, XdmfCenter::kCell, {"/snapshots/000000/sxx", {2}}});
  step.attributes.push_back(
      {"stress", XdmfAttributeType::kTensor6, XdmfCenter::kCell, {"/snapshots/000000/stress", {2, 6}}});
  const std::string xml = quad_grid_series_xdmf("clay.h5", "clay", {step});
  EXPECT_NE(xml.find("<Topology TopologyType=\"Quadrilateral\" NumberOfElements=\"2\">"), std::string::npos);
  EXPECT_NE(xml.find("<DataItem Dimensions=\"2 4\" NumberType=\"Int\" Precision=\"4\" Format=\"HDF\">"
                     "clay.h5:/mesh/quads</DataItem>"),
            std::string::npos);
  EXPECT_NE(xml.find("<Geometry GeometryType=\"XY\">"), std::string::npos);
  EXPECT_NE(xml.find("<Attribute Name=\"sxx\" AttributeType=\"Scalar\" Center=\"Cell\">"), std::string::npos);
  EXPECT_NE(xml.find("<Attribute Name=\"stress\" AttributeType=\"Tensor6\" Center=\"Cell\">"), std::string::npos);
  EXPECT_NE(xml.find("<Time Value=\"1.25\"/>"), std::string::npos);
}

TEST(XdmfWriter, NamesAreEscaped) {
  auto step = particle_step(0.0, 0, 1);
  step.attributes[0].name = "a<b & \"c\"";
  const std::string xml = particle_series_xdmf("a&b.h5", "p", {step});
  EXPECT_NE(xml.find("Name=\"a&lt;b &amp; &quot;c&quot;\""), std::string::npos);
  EXPECT_NE(xml.find(">a&amp;b.h5:/snapshots/0/position<"), std::string::npos);
}

TEST(XdmfWriter, InconsistentShapesAreRejected) {
  auto wrong_length = particle_step(0.0, 0, 5);
  wrong_length.attributes[0].data.dims = {4};
  EXPECT_THROW(particle_series_xdmf("run.h5", "p", {wrong_length}), std::invalid_argument);

  auto wrong_vector = particle_step(0.0, 0, 5);
  wrong_vector.attributes[1].data.dims = {5};
  EXPECT_THROW(particle_series_xdmf("run.h5", "p", {wrong_vector}), std::invalid_argument);

  auto cell_on_particles = particle_step(0.0, 0, 5);
  cell_on_particles.attributes[0].center = XdmfCenter::kCell;
  EXPECT_THROW(particle_series_xdmf("run.h5", "p", {cell_on_particles}), std::invalid_argument);

  auto bad_positions = particle_step(0.0, 0, 5);
  bad_positions.positions.dims = {5, 4};
  EXPECT_THROW(particle_series_xdmf("run.h5", "p", {bad_positions}), std::invalid_argument);

  XdmfQuadGridStep grid;
  grid.node_positions = {"/xy", {6, 2}};
  grid.quads = {"/quads", {2, 3}, XdmfNumberType::kInt32};
  EXPECT_THROW(quad_grid_series_xdmf("g.h5", "g", {grid}), std::invalid_argument);
  grid.quads = {"/quads", {2, 4}, XdmfNumberType::kInt32};
  grid.attributes.push_back({"s", XdmfAttributeType::kScalar, XdmfCenter::kCell, {"/s", {6}}});
  EXPECT_THROW(quad_grid_series_xdmf("g.h5", "g", {grid}), std::invalid_argument);
  grid.attributes.back().data.dataset_path = "s";  // relative
  grid.attributes.back().data.dims = {2};
  EXPECT_THROW(quad_grid_series_xdmf("g.h5", "g", {grid}), std::invalid_argument);
}

TEST(XdmfWriter, DataRefFromTheFile) {
  const std::string path = "xdmf_data_ref.h5";
  {
    H5File file = H5File::create(path);
    file.write_dataset("/xy", std::vector<double>(6, 0.0), {3, 2});
    file.write_dataset("/quads", std::vector<std::int32_t>(8, 0), {2, 4});
    file.write_dataset("/ids", std::vector<std::int64_t>(3, 0));
    file.write_dataset("/flags", std::vector<std::uint8_t>(3, 0));
    file.write_string_dataset("/text", "x");
  }
  const H5File file = H5File::open_read_only(path);
  const XdmfDataRef xy = xdmf_data_ref(file, "/xy");
  EXPECT_EQ(xy.dataset_path, "/xy");
  EXPECT_EQ(xy.dims, (H5Dims{3, 2}));
  EXPECT_EQ(xy.number_type, XdmfNumberType::kFloat64);
  EXPECT_EQ(xdmf_data_ref(file, "/quads").number_type, XdmfNumberType::kInt32);
  EXPECT_EQ(xdmf_data_ref(file, "/ids").number_type, XdmfNumberType::kInt64);
  EXPECT_EQ(xdmf_data_ref(file, "/flags").number_type, XdmfNumberType::kUInt8);
  EXPECT_THROW(xdmf_data_ref(file, "/text"), H5Error);
  EXPECT_THROW(xdmf_data_ref(file, "/missing"), H5Error);
  std::remove(path.c_str());
}

TEST(XdmfWriter, AtomicWriteReplacesTheFileWhole) {
  const std::string path = "xdmf_atomic.xmf";
  write_text_file_atomically(path, "first version, longer than the second\n");
  write_text_file_atomically(path, "second\n");
  std::ifstream in(path);
  std::stringstream content;
  content << in.rdbuf();
  EXPECT_EQ(content.str(), "second\n");
  EXPECT_THROW(write_text_file_atomically("no_such_dir/x.xmf", "x"), std::runtime_error);
  std::remove(path.c_str());
}

// The contact network and the walls: lines of two nodes with per-line attributes, in a document of several
// collections beside the particles.
TEST(XdmfWriter, LineSeriesBesideParticles) {
  XdmfLineStep lines;
  lines.time = 0.5;
  lines.node_positions = {"/s/ends", {6, 2}};
  lines.lines = {"/s/lines", {3, 2}, XdmfNumberType::kInt32};
  lines.attributes.push_back({"normal_force", XdmfAttributeType::kScalar, XdmfCenter::kCell, {"/s/fn", {3}}});
  const std::string xml = xdmf_document({particle_series_collection("run.h5", "balls", {particle_step(0.5, 0, 5)}),
                                         line_series_collection("run.h5", "contacts", {lines})});
  EXPECT_NE(xml.find("<Grid Name=\"balls\" GridType=\"Collection\" CollectionType=\"Temporal\">"), std::string::npos);
  EXPECT_NE(xml.find("<Grid Name=\"contacts\" GridType=\"Collection\" CollectionType=\"Temporal\">"), std::string::npos);
  EXPECT_NE(xml.find("<Topology TopologyType=\"Polyline\" NumberOfElements=\"3\" NodesPerElement=\"2\">"),
            std::string::npos);
  EXPECT_NE(xml.find("<Attribute Name=\"normal_force\" AttributeType=\"Scalar\" Center=\"Cell\">"), std::string::npos);
  // One document: one Xdmf root and one Domain around both collections.
  EXPECT_EQ(xml.find("<Domain>"), xml.rfind("<Domain>"));
  // A single collection's document is what particle_series_xdmf has always written.
  EXPECT_EQ(xdmf_document({particle_series_collection("run.h5", "p", {particle_step(0.0, 0, 5)})}),
            particle_series_xdmf("run.h5", "p", {particle_step(0.0, 0, 5)}));

  auto wrong_count = lines;
  wrong_count.attributes[0].data.dims = {6};  // per node, not per line
  EXPECT_THROW(line_series_collection("run.h5", "c", {wrong_count}), std::invalid_argument);
  auto three_nodes = lines;
  three_nodes.lines.dims = {3, 3};
  EXPECT_THROW(line_series_collection("run.h5", "c", {three_nodes}), std::invalid_argument);
  auto float_lines = lines;
  float_lines.lines.number_type = XdmfNumberType::kFloat64;
  EXPECT_THROW(line_series_collection("run.h5", "c", {float_lines}), std::invalid_argument);
}

}  // namespace
}  // namespace demfdm
