#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "demfdm/fdm/model.hpp"

namespace demfdm::fdm {

// Node ids (ascending) whose initial coordinates satisfy the predicate.
std::vector<std::int32_t> nodes_where(const Grid& grid, const std::function<bool(double x, double y)>& predicate);
// Nodes within `tolerance` of the line x = value (or y = value).
std::vector<std::int32_t> nodes_at_x(const Grid& grid, double value, double tolerance = 1e-9);
std::vector<std::int32_t> nodes_at_y(const Grid& grid, double value, double tolerance = 1e-9);

// Fixes the given components (fixity bits) of the nodes with zero velocity (rollers: fix one component).
void fix_nodes(FdmModel& model, const std::vector<std::int32_t>& nodes, std::uint8_t components);
// Fixes the components and prescribes their velocity (a rigid footing moving at constant speed).
void prescribe_velocity(FdmModel& model, const std::vector<std::int32_t>& nodes, std::uint8_t components, double vx,
                        double vy);
// Releases the components (they move by the equation of motion again).
void free_nodes(FdmModel& model, const std::vector<std::int32_t>& nodes, std::uint8_t components);

// Boundary edges (edges of exactly one zone) whose two end nodes both satisfy the predicate (initial
// coordinates), oriented counter-clockwise around the body, in zone order.
std::vector<PressureEdge> boundary_edges_where(const Grid& grid,
                                               const std::function<bool(double x, double y)>& predicate,
                                               double pressure);
// Appends pressure edges (traction boundary: pressure on a hole, a confining stress).
void add_pressure(FdmModel& model, const std::vector<PressureEdge>& edges);

// Constant applied nodal load (N/m), added to the node every cycle.
void add_nodal_load(FdmModel& model, std::int32_t node, double fx, double fy);

// Coupling forces (N/m) for the next cycle only: accumulated here, added by the next step() and then cleared.
void add_coupling_force(FdmModel& model, std::int32_t node, double fx, double fy);
// Extra stiffness (N/m per m) at a node for the mass scaling (coupling: the DEM contacts' stiffness). The
// next step() rescales the masses from the stored zone stiffness plus this (O(nodes), no pass over zones).
void set_extra_stiffness(FdmModel& model, std::int32_t node, double stiffness);

}  // namespace demfdm::fdm
