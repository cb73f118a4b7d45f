#pragma once
#include <iosfwd>

#include "demfdm/fdm/model.hpp"

namespace demfdm::fdm {

// Serialises the full mechanical state (grid, node and zone arrays, materials, boundary loads, settings,
// cycle, time) so that a model read back continues bitwise identically to one never interrupted. The format is
// a magic string, a format version and length-prefixed raw arrays in the writing machine's byte order (a
// restart file, not an exchange format). read_checkpoint validates every length against the grid size
// before allocating and throws std::runtime_error for a truncated, foreign or inconsistent file.
void write_checkpoint(const FdmModel& model, std::ostream& out);
FdmModel read_checkpoint(std::istream& in);

}  // namespace demfdm::fdm
