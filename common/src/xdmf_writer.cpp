#include "demfdm/common/xdmf_writer.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include <unistd.h>

#include <fmt/format.h>

namespace demfdm {

namespace {

std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string dims_text(const H5Dims& dims) {
  std::string text;
  for (std::size_t i = 0; i < dims.size(); ++i) text += fmt::format("{}{}", i == 0 ? "" : " ", dims[i]);
  return text;
}

std::string data_item(std::string_view h5_file, const XdmfDataRef& data, std::string_view indent) {
  const char* number = "Float";
  int precision = 8;
  switch (data.number_type) {
    case XdmfNumberType::kFloat64: number = "Float"; precision = 8; break;
    case XdmfNumberType::kInt64: number = "Int"; precision = 8; break;
    case XdmfNumberType::kInt32: number = "Int"; precision = 4; break;
    case XdmfNumberType::kUInt8: number = "UChar"; precision = 1; break;
  }
  return fmt::format("{}<DataItem Dimensions=\"{}\" NumberType=\"{}\" Precision=\"{}\" Format=\"HDF\">{}:{}</DataItem>\n",
                     indent, dims_text(data.dims), number, precision, xml_escape(h5_file),
                     xml_escape(data.dataset_path));
}

void check_ref(const XdmfDataRef& data, std::string_view what) {
  if (data.dataset_path.empty() || data.dataset_path.front() != '/') {
    throw std::invalid_argument(fmt::format("XDMF {}: dataset path '{}' must be absolute", what, data.dataset_path));
  }
  if (data.dims.empty() || data.dims.size() > 2) {
    throw std::invalid_argument(fmt::format("XDMF {}: dataset '{}' must be 1D or 2D", what, data.dataset_path));
  }
}

const char* attribute_type_name(XdmfAttributeType type) {
  switch (type) {
    case XdmfAttributeType::kScalar: return "Scalar";
    case XdmfAttributeType::kVector: return "Vector";
    case XdmfAttributeType::kTensor6: return "Tensor6";
    case XdmfAttributeType::kMatrix: return "Matrix";
  }
  return "Scalar";
}

std::string attribute_xml(std::string_view h5_file, const XdmfAttribute& attribute, std::uint64_t node_count,
                          std::uint64_t cell_count, bool cells_allowed) {
  const std::string what = fmt::format("attribute '{}'", attribute.name);
  if (attribute.name.empty()) throw std::invalid_argument("XDMF attribute without a name");
  check_ref(attribute.data, what);
  const H5Dims& dims = attribute.data.dims;
  const std::uint64_t components = dims.size() == 2 ? dims[1] : 1;
  bool shape_ok = true;
  switch (attribute.type) {
    case XdmfAttributeType::kScalar: shape_ok = components == 1; break;
    case XdmfAttributeType::kVector: shape_ok = dims.size() == 2 && (components == 2 || components == 3); break;
    case XdmfAttributeType::kTensor6: shape_ok = dims.size() == 2 && components == 6; break;
    case XdmfAttributeType::kMatrix: shape_ok = dims.size() == 2 && components >= 1; break;
  }
  if (!shape_ok) {
    throw std::invalid_argument(fmt::format("XDMF {}: dims {{{}}} do not fit attribute type {}", what,
                                            dims_text(dims), attribute_type_name(attribute.type)));
  }
  const bool on_cells = attribute.center == XdmfCenter::kCell;
  if (on_cells && !cells_allowed) {
    throw std::invalid_argument(fmt::format("XDMF {}: particle attributes must be node-centred", what));
  }
  const std::uint64_t expected = on_cells ? cell_count : node_count;
  if (dims[0] != expected) {
    throw std::invalid_argument(fmt::format("XDMF {}: {} rows but the grid has {} {}", what, dims[0], expected,
                                            on_cells ? "cells" : "nodes"));
  }
  std::string xml = fmt::format("        <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"{}\">\n",
                                xml_escape(attribute.name), attribute_type_name(attribute.type),
                                on_cells ? "Cell" : "Node");
  xml += data_item(h5_file, attribute.data, "          ");
  xml += "        </Attribute>\n";
  return xml;
}

constexpr const char* kDocumentOpen =
    "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
    "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
    "<Xdmf xmlns:xi=\"http://www.w3.org/2001/XInclude\" Version=\"3.0\">\n"
    "  <Domain>\n";
constexpr const char* kDocumentClose =
    "  </Domain>\n"
    "</Xdmf>\n";

std::string collection_open(std::string_view series_name) {
  return fmt::format("    <Grid Name=\"{}\" GridType=\"Collection\" CollectionType=\"Temporal\">\n",
                     xml_escape(series_name));
}

constexpr const char* kCollectionClose = "    </Grid>\n";

std::string document_head(std::string_view series_name) { return kDocumentOpen + collection_open(series_name); }

std::string document_tail() { return std::string(kCollectionClose) + kDocumentClose; }

// One uniform grid of cells given by their node indices (`topology_tag`: the opening Topology element), its
// node positions and its node and cell attributes.
std::string connected_grid_xml(std::string_view h5_file, std::string_view series_name, std::size_t index, double time,
                               const std::string& topology_tag, const XdmfDataRef& cells_ref,
                               const XdmfDataRef& positions, const std::vector<XdmfAttribute>& attributes) {
  const std::uint64_t nodes = positions.dims[0];
  const std::uint64_t cells = cells_ref.dims[0];
  std::string xml = fmt::format("      <Grid Name=\"{}_{:06d}\" GridType=\"Uniform\">\n", xml_escape(series_name), index);
  xml += fmt::format("        <Time Value=\"{:.17g}\"/>\n", time);
  xml += topology_tag;
  xml += data_item(h5_file, cells_ref, "          ");
  xml += "        </Topology>\n";
  xml += fmt::format("        <Geometry GeometryType=\"{}\">\n", positions.dims[1] == 2 ? "XY" : "XYZ");
  xml += data_item(h5_file, positions, "          ");
  xml += "        </Geometry>\n";
  for (const auto& attribute : attributes) xml += attribute_xml(h5_file, attribute, nodes, cells, true);
  xml += "      </Grid>\n";
  return xml;
}

}  // namespace

XdmfDataRef xdmf_data_ref(const H5File& file, std::string_view dataset_path) {
  XdmfDataRef ref;
  ref.dataset_path = std::string(dataset_path);
  ref.dims = file.dataset_dims(dataset_path);
  const std::string what = fmt::format("cannot inspect dataset '{}' in file '{}'", dataset_path, file.path());
  const hid_t dataset = H5Dopen2(file.id(), ref.dataset_path.c_str(), H5P_DEFAULT);
  if (dataset < 0) throw H5Error("HDF5 error: " + what);
  const hid_t type = H5Dget_type(dataset);
  const H5T_class_t type_class = type >= 0 ? H5Tget_class(type) : H5T_NO_CLASS;
  const std::size_t size = type >= 0 ? H5Tget_size(type) : 0;
  const H5T_sign_t sign = type >= 0 && type_class == H5T_INTEGER ? H5Tget_sign(type) : H5T_SGN_ERROR;
  if (type >= 0) H5Tclose(type);
  H5Dclose(dataset);
  if (type_class == H5T_FLOAT && size == 8) {
    ref.number_type = XdmfNumberType::kFloat64;
  } else if (type_class == H5T_INTEGER && size == 8 && sign == H5T_SGN_2) {
    ref.number_type = XdmfNumberType::kInt64;
  } else if (type_class == H5T_INTEGER && size == 4 && sign == H5T_SGN_2) {
    ref.number_type = XdmfNumberType::kInt32;
  } else if (type_class == H5T_INTEGER && size == 1 && sign == H5T_SGN_NONE) {
    ref.number_type = XdmfNumberType::kUInt8;
  } else {
    throw H5Error(fmt::format("HDF5 error: dataset '{}' in file '{}' has an element type XDMF output does not use",
                              dataset_path, file.path()));
  }
  return ref;
}

std::string particle_series_collection(std::string_view h5_file, std::string_view series_name,
                                       const std::vector<XdmfParticleStep>& steps) {
  std::string xml = collection_open(series_name);
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const XdmfParticleStep& step = steps[i];
    check_ref(step.positions, "particle positions");
    if (step.positions.dims.size() != 2 || (step.positions.dims[1] != 2 && step.positions.dims[1] != 3)) {
      throw std::invalid_argument(fmt::format("XDMF particle positions '{}' must have dims {{N, 2}} or {{N, 3}}",
                                              step.positions.dataset_path));
    }
    const std::uint64_t count = step.positions.dims[0];
    xml += fmt::format("      <Grid Name=\"{}_{:06d}\" GridType=\"Uniform\">\n", xml_escape(series_name), i);
    xml += fmt::format("        <Time Value=\"{:.17g}\"/>\n", step.time);
    xml += fmt::format("        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\" NodesPerElement=\"1\"/>\n",
                       count);
    xml += fmt::format("        <Geometry GeometryType=\"{}\">\n", step.positions.dims[1] == 2 ? "XY" : "XYZ");
    xml += data_item(h5_file, step.positions, "          ");
    xml += "        </Geometry>\n";
    for (const auto& attribute : step.attributes) xml += attribute_xml(h5_file, attribute, count, count, false);
    xml += "      </Grid>\n";
  }
  xml += kCollectionClose;
  return xml;
}

std::string particle_series_xdmf(std::string_view h5_file, std::string_view series_name,
                                 const std::vector<XdmfParticleStep>& steps) {
  return xdmf_document({particle_series_collection(h5_file, series_name, steps)});
}

std::string line_series_collection(std::string_view h5_file, std::string_view series_name,
                                   const std::vector<XdmfLineStep>& steps) {
  std::string xml = collection_open(series_name);
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const XdmfLineStep& step = steps[i];
    check_ref(step.node_positions, "line node positions");
    check_ref(step.lines, "lines");
    if (step.node_positions.dims.size() != 2 || (step.node_positions.dims[1] != 2 && step.node_positions.dims[1] != 3) ||
        step.node_positions.number_type != XdmfNumberType::kFloat64) {
      throw std::invalid_argument(fmt::format("XDMF line node positions '{}' must be Float64 with dims {{N, 2}} or "
                                              "{{N, 3}}", step.node_positions.dataset_path));
    }
    if (step.lines.dims.size() != 2 || step.lines.dims[1] != 2 ||
        (step.lines.number_type != XdmfNumberType::kInt64 && step.lines.number_type != XdmfNumberType::kInt32)) {
      throw std::invalid_argument(fmt::format("XDMF lines '{}' must be integers with dims {{lines, 2}}",
                                              step.lines.dataset_path));
    }
    xml += connected_grid_xml(h5_file, series_name, i, step.time,
                              fmt::format("        <Topology TopologyType=\"Polyline\" NumberOfElements=\"{}\" "
                                          "NodesPerElement=\"2\">\n", step.lines.dims[0]),
                              step.lines, step.node_positions, step.attributes);
  }
  xml += kCollectionClose;
  return xml;
}

std::string xdmf_document(const std::vector<std::string>& collections) {
  std::string xml = kDocumentOpen;
  for (const auto& c : collections) xml += c;
  xml += kDocumentClose;
  return xml;
}

std::string quad_grid_series_xdmf(std::string_view h5_file, std::string_view series_name,
                                  const std::vector<XdmfQuadGridStep>& steps) {
  std::string xml = document_head(series_name);
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const XdmfQuadGridStep& step = steps[i];
    check_ref(step.node_positions, "grid node positions");
    check_ref(step.quads, "grid quadrilaterals");
    if (step.node_positions.dims.size() != 2 || step.node_positions.dims[1] != 2 ||
        step.node_positions.number_type != XdmfNumberType::kFloat64) {
      throw std::invalid_argument(fmt::format("XDMF grid node positions '{}' must be Float64 with dims {{nodes, 2}}",
                                              step.node_positions.dataset_path));
    }
    if (step.quads.dims.size() != 2 || step.quads.dims[1] != 4 ||
        (step.quads.number_type != XdmfNumberType::kInt64 && step.quads.number_type != XdmfNumberType::kInt32)) {
      throw std::invalid_argument(fmt::format("XDMF grid quadrilaterals '{}' must be integers with dims {{cells, 4}}",
                                              step.quads.dataset_path));
    }
    xml += connected_grid_xml(h5_file, series_name, i, step.time,
                              fmt::format("        <Topology TopologyType=\"Quadrilateral\" NumberOfElements=\"{}\">\n",
                                          step.quads.dims[0]),
                              step.quads, step.node_positions, step.attributes);
  }
  xml += document_tail();
  return xml;
}

void write_text_file_atomically(const std::string& path, std::string_view text) {
  const std::string temporary = fmt::format("{}.tmp{}", path, static_cast<long>(::getpid()));
  std::FILE* out = std::fopen(temporary.c_str(), "wb");
  if (out == nullptr) {
    throw std::runtime_error(fmt::format("cannot write '{}': {}", temporary, std::strerror(errno)));
  }
  const bool written = std::fwrite(text.data(), 1, text.size(), out) == text.size();
  const int saved_errno = errno;
  const bool closed = std::fclose(out) == 0;
  if (!written || !closed) {
    std::remove(temporary.c_str());
    throw std::runtime_error(fmt::format("cannot write '{}': {}", temporary, std::strerror(written ? errno : saved_errno)));
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const int rename_errno = errno;
    std::remove(temporary.c_str());
    throw std::runtime_error(fmt::format("cannot rename '{}' to '{}': {}", temporary, path, std::strerror(rename_errno)));
  }
}

}  // namespace demfdm
