#pragma once
#include <cstdint>
#include <istream>
#include <ostream>
#include <vector>

#include "demfdm/unit_cell/unit_cell_dimensions.hpp"
#include "demfdm/fdm/model.hpp"
#include "demfdm/fdm/unit_cell.hpp"
#include "demfdm/fdm_coupled/nodal_loads.hpp"
#include "demfdm/protocol/messages.hpp"

namespace demfdm::fdm_coupled {

// The coupling interface of the clay cell in the protocol's terms (SPEC.md 5.4): the protocol nodes, which are
// the clay's interface grid nodes plus the virtual nodes this side moves itself (the loading plate over the
// column, the rigid base's corner), the segments between them, and the maps from protocol to grid nodes.
// Nodes are walked so that the column lies on the left of every segment: from the base (or the tip on the
// axis) up the column side, then the plate's two nodes over the column, the symmetry axis and, for an
// end-bearing column, the rigid base's corner.
class InterfaceMap {
 public:
  InterfaceMap() = default;  // a cell without a column: no interface
  InterfaceMap(const fdm::UnitCellMesh& mesh, const UnitCellDimensions& cell);

  bool empty() const { return nodes_.empty(); }
  std::size_t node_count() const { return nodes_.size(); }
  const protocol::InterfaceDefinition& definition() const { return definition_; }
  // The clay grid nodes that receive the DEM's loads, in protocol order (the first protocol nodes).
  const std::vector<std::int32_t>& load_nodes() const { return load_nodes_; }
  // Segments between two grid nodes (their loads act on the clay), and the loading plate's segment.
  const std::vector<std::size_t>& grid_segments() const { return grid_segments_; }
  std::size_t plate_segment() const { return plate_segment_; }

  // Present positions of every protocol node.
  void positions(const fdm::FdmModel& model, std::vector<double>& x, std::vector<double>& y) const;
  // Velocities of every protocol node after the clay's step (grid nodes: the grid's; the plate: down at
  // plate_velocity; the base corner: at rest), and the virtual nodes moved over dt.
  void velocities_and_move(const fdm::FdmModel& model, double plate_velocity, double dt, std::vector<double>& vx,
                           std::vector<double>& vy);
  // Each clay segment's load split to its two nodes on the present geometry (force and moment kept:
  // segment_load.hpp), per metre out of plane, and with the reply's node stiffness times stiffness_factor.
  void split_loads(const fdm::FdmModel& model, const protocol::CycleForces& reply, double stiffness_factor,
                   NodalLoads& loads) const;
  // The DEM's contact stiffness on the loading plate (N/m over the interface's thickness): the sum of the
  // reply's node stiffness over the plate's nodes; 0 when the reply carries none.
  double plate_stiffness(const protocol::CycleForces& reply) const;
  // Column-side grid node positions, bottom to top.
  std::vector<double> side_x(const fdm::FdmModel& model) const;
  std::vector<double> side_y(const fdm::FdmModel& model) const;
  bool has_side() const { return !side_nodes_.empty(); }

  // The virtual nodes' positions (checkpoint state): the count, then x, y of every protocol node.
  void save_positions(std::ostream& out) const;
  void load_positions(std::istream& in);

 private:
  struct ProtocolNode {
    std::int32_t grid_node = -1;  // -1: a virtual node (plate, rigid base) moved by the FDM side itself
    double x = 0.0, y = 0.0;      // position of a virtual node
    bool on_plate = false;
  };
  std::vector<ProtocolNode> nodes_;
  protocol::InterfaceDefinition definition_;
  std::vector<std::size_t> side_nodes_;     // protocol node indices of the column side, bottom to top
  std::vector<std::size_t> grid_segments_;
  std::size_t plate_segment_ = 0;
  std::vector<std::int32_t> load_nodes_;
};

}  // namespace demfdm::fdm_coupled
