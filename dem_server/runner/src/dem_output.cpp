#include "demfdm/dem_server/dem_output.hpp"

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "demfdm/common/run_metadata.hpp"
#include "demfdm/common/snapshot_group.hpp"

namespace demfdm::dem_server {

DemOutput::DemOutput(const std::string& out_dir, const ScenarioTable& scenario,
                     std::vector<std::string> history_columns)
    : out_dir_(out_dir), file_([&] {
        std::filesystem::create_directories(out_dir);
        return H5File::create((std::filesystem::path(out_dir) / "dem.h5").string());
      }()) {
  stamp_run_metadata(file_, scenario, "dem");
  history_ = std::make_unique<HistoryWriter>(file_, "/history", std::move(history_columns));
  file_.ensure_group("/results");
  file_.flush();
}

void DemOutput::write_snapshot(const dem::Model& model) {
  const std::string g = create_snapshot_group(file_, snapshot_count_, model.time(), model.cycle_count());
  const dem::BallState& b = model.balls();
  const std::size_t n = b.size();
  std::vector<std::int64_t> ids(n);
  std::vector<double> position(3 * n), velocity(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    ids[i] = b.id[i];
    position[3 * i] = b.x[i];
    position[3 * i + 1] = b.y[i];
    position[3 * i + 2] = 0.0;
    velocity[3 * i] = b.vx[i];
    velocity[3 * i + 1] = b.vy[i];
    velocity[3 * i + 2] = 0.0;
  }
  file_.write_dataset(g + "/balls/id", ids);
  file_.write_dataset(g + "/balls/position", position, {n, 3});
  file_.write_dataset(g + "/balls/radius", b.radius);
  file_.write_dataset(g + "/balls/velocity", velocity, {n, 3});
  file_.write_dataset(g + "/balls/omega", b.omega);

  const dem::ContactReport c = model.contacts();
  const std::size_t nc = c.size();
  std::vector<std::int64_t> first(nc), second(nc);
  std::vector<double> point(2 * nc), normal(2 * nc);
  for (std::size_t k = 0; k < nc; ++k) {
    first[k] = b.id[c.first[k]];
    second[k] = c.with_wall[k] ? c.second[k] : b.id[c.second[k]];
    point[2 * k] = c.point_x[k];
    point[2 * k + 1] = c.point_y[k];
    normal[2 * k] = c.normal_x[k];
    normal[2 * k + 1] = c.normal_y[k];
  }
  file_.write_dataset(g + "/contacts/first", first);
  file_.write_dataset(g + "/contacts/second", second);
  file_.write_dataset(g + "/contacts/with_wall", c.with_wall);
  file_.write_dataset(g + "/contacts/point", point, {nc, 2});
  file_.write_dataset(g + "/contacts/normal", normal, {nc, 2});
  file_.write_dataset(g + "/contacts/normal_force", c.normal_force);
  file_.write_dataset(g + "/contacts/shear_force", c.shear_force);
  file_.set_string_attribute(g + "/contacts", "second_meaning",
                             "ball id, or for with_wall = 1 the wall feature: 2 s = segment s, 2 v + 1 = node v");
  // The contact network as lines for ParaView, as the force-chain plots draw it: from the first ball's centre to
  // the second's, or to the contact point on the wall; line k joins ends 2k and 2k + 1.
  std::vector<double> ends(4 * nc);
  std::vector<std::int32_t> lines(2 * nc);
  for (std::size_t k = 0; k < nc; ++k) {
    const std::uint32_t i = c.first[k];
    ends[4 * k] = b.x[i];
    ends[4 * k + 1] = b.y[i];
    if (c.with_wall[k]) {
      ends[4 * k + 2] = c.point_x[k];
      ends[4 * k + 3] = c.point_y[k];
    } else {
      ends[4 * k + 2] = b.x[c.second[k]];
      ends[4 * k + 3] = b.y[c.second[k]];
    }
    lines[2 * k] = static_cast<std::int32_t>(2 * k);
    lines[2 * k + 1] = static_cast<std::int32_t>(2 * k + 1);
  }
  if (nc > 0) {
    file_.write_dataset(g + "/contacts/line_ends", ends, {2 * nc, 2});
    file_.write_dataset(g + "/contacts/lines", lines, {nc, 2});
  }

  const dem::WallSystem& w = model.walls();
  const std::size_t nn = w.nodes.size(), ns = w.segment_count();
  std::vector<double> nodes(2 * nn), force(2 * ns);
  std::vector<std::int32_t> segments(2 * ns), group(ns);
  for (std::size_t v = 0; v < nn; ++v) {
    nodes[2 * v] = w.nodes.x[v];
    nodes[2 * v + 1] = w.nodes.y[v];
  }
  for (std::size_t s = 0; s < ns; ++s) {
    segments[2 * s] = static_cast<std::int32_t>(w.node_a[s]);
    segments[2 * s + 1] = static_cast<std::int32_t>(w.node_b[s]);
    group[s] = static_cast<std::int32_t>(w.group[s]);
    force[2 * s] = w.force_x[s];
    force[2 * s + 1] = w.force_y[s];
  }
  file_.write_dataset(g + "/walls/node_position", nodes, {nn, 2});
  file_.write_dataset(g + "/walls/segment_nodes", segments, {ns, 2});
  file_.write_dataset(g + "/walls/segment_group", group);
  file_.write_dataset(g + "/walls/force", force, {ns, 2});
  file_.write_dataset(g + "/walls/moment", w.moment);
  file_.flush();

  XdmfParticleStep step;
  step.time = model.time();
  step.positions = xdmf_data_ref(file_, g + "/balls/position");
  step.attributes.push_back({"radius", XdmfAttributeType::kScalar, XdmfCenter::kNode, xdmf_data_ref(file_, g + "/balls/radius")});
  step.attributes.push_back({"velocity", XdmfAttributeType::kVector, XdmfCenter::kNode, xdmf_data_ref(file_, g + "/balls/velocity")});
  step.attributes.push_back({"omega", XdmfAttributeType::kScalar, XdmfCenter::kNode, xdmf_data_ref(file_, g + "/balls/omega")});
  step.attributes.push_back({"id", XdmfAttributeType::kScalar, XdmfCenter::kNode, xdmf_data_ref(file_, g + "/balls/id")});
  steps_.push_back(std::move(step));
  if (nc > 0) {
    XdmfLineStep network;
    network.time = model.time();
    network.node_positions = xdmf_data_ref(file_, g + "/contacts/line_ends");
    network.lines = xdmf_data_ref(file_, g + "/contacts/lines");
    for (const char* name : {"normal_force", "shear_force", "with_wall"}) {
      network.attributes.push_back({name, XdmfAttributeType::kScalar, XdmfCenter::kCell,
                                    xdmf_data_ref(file_, g + "/contacts/" + name)});
    }
    contact_steps_.push_back(std::move(network));
  }
  if (ns > 0) {
    XdmfLineStep walls;
    walls.time = model.time();
    walls.node_positions = xdmf_data_ref(file_, g + "/walls/node_position");
    walls.lines = xdmf_data_ref(file_, g + "/walls/segment_nodes");
    walls.attributes.push_back({"force", XdmfAttributeType::kVector, XdmfCenter::kCell,
                                xdmf_data_ref(file_, g + "/walls/force")});
    walls.attributes.push_back({"moment", XdmfAttributeType::kScalar, XdmfCenter::kCell,
                                xdmf_data_ref(file_, g + "/walls/moment")});
    walls.attributes.push_back({"segment_group", XdmfAttributeType::kScalar, XdmfCenter::kCell,
                                xdmf_data_ref(file_, g + "/walls/segment_group")});
    wall_steps_.push_back(std::move(walls));
  }
  std::vector<std::string> collections{particle_series_collection("dem.h5", "balls", steps_)};
  if (!contact_steps_.empty()) collections.push_back(line_series_collection("dem.h5", "contacts", contact_steps_));
  if (!wall_steps_.empty()) collections.push_back(line_series_collection("dem.h5", "walls", wall_steps_));
  write_text_file_atomically((std::filesystem::path(out_dir_) / "dem.xmf").string(), xdmf_document(collections));
  ++snapshot_count_;
}

void DemOutput::set_result(const std::string& name, double value) {
  file_.set_real_attribute("/results", name, value);
}

void DemOutput::write_checkpoint(const dem::Model& model) {
  const std::string path = (std::filesystem::path(out_dir_) / "checkpoint.bin").string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("cannot write checkpoint " + path);
  model.save(out);
}

void DemOutput::flush() {
  history_->flush();
  file_.flush();
}

}  // namespace demfdm::dem_server
