#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "demfdm/fdm/model.hpp"

namespace demfdm::fdm {

struct StressTensor {
  double xx = 0.0, yy = 0.0, zz = 0.0, xy = 0.0;  // Pa, tension positive
};

// Zone stress: area-weighted mean of the four sub-triangles (each overlay weighted 1/2, as FLAC reports it).
// The effective form omits the pore pressure; the total form is effective - p_w.
StressTensor zone_effective_stress(const FdmModel& model, std::int32_t zone);
StressTensor zone_total_stress(const FdmModel& model, std::int32_t zone);

// Small-strain zone strain (tensor components) from the node displacements: the area-weighted mean of the
// sub-triangle displacement gradients on the initial geometry.
struct StrainTensor {
  double xx = 0.0, yy = 0.0, xy = 0.0;
};
StrainTensor zone_strain(const FdmModel& model, std::int32_t zone);

// Mean effective stress p' = -(sxx + syy + szz) / 3 and q = sqrt(3 J2) of a stress.
double mean_stress(const StressTensor& s);
double deviatoric_stress(const StressTensor& s);

// Force that the supports (fixities, prescribed velocities) exert on the grid at the nodes, summed:
// -(sum of the nodes' unbalanced forces of the last cycle) over their fixed components. For a footing pushing
// down on clay, -support_force_y is the load the clay carries (the clay's reaction on the footing).
void support_force(const FdmModel& model, const std::vector<std::int32_t>& nodes, double& fx, double& fy);

// Named scalar time series sampled every `interval` cycles (histories of the run). A probe is any function
// of the model; sampling costs nothing on the other cycles.
class HistoryRecorder {
 public:
  using Probe = std::function<double(const FdmModel&)>;
  explicit HistoryRecorder(std::int64_t interval);
  void add(std::string name, Probe probe);
  // Records a row (cycle, then each probe) when model.cycle is a multiple of the interval.
  void maybe_record(const FdmModel& model);
  void record(const FdmModel& model);
  const std::vector<std::string>& names() const { return names_; }
  const std::vector<std::int64_t>& cycles() const { return cycles_; }
  // Row-major values: rows() x names().size().
  const std::vector<double>& values() const { return values_; }
  std::size_t rows() const { return cycles_.size(); }
  std::int64_t interval() const { return interval_; }

 private:
  std::int64_t interval_;
  std::vector<std::string> names_;
  std::vector<Probe> probes_;
  std::vector<std::int64_t> cycles_;
  std::vector<double> values_;
};

}  // namespace demfdm::fdm
