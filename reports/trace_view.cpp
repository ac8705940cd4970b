#include "reports/trace_view.hpp"

#include <cmath>
#include <stdexcept>

namespace auvform {
namespace report {

TraceView::TraceView(const TrajectoryRecorder& recorder)
    : recorder_(&recorder),
      data_(recorder.data()),
      width_(recorder.columns().size()),
      rows_(recorder.row_count()) {}

const std::string& TraceView::name(int vehicle) const {
  return recorder_->vehicle_names().at(static_cast<std::size_t>(vehicle));
}

int TraceView::Find(const std::string& column) const {
  const auto& cols = recorder_->columns();
  for (std::size_t c = 0; c < cols.size(); ++c) {
    if (cols[c] == column) return static_cast<int>(c);
  }
  return -1;
}

int TraceView::Index(int vehicle, const std::string& field, const std::string& unit) const {
  const std::string column = name(vehicle) + "." + field + "[" + unit + "]";
  const int c = Find(column);
  if (c < 0) throw std::out_of_range("the trajectory has no column '" + column + "'");
  return c;
}

std::vector<double> TraceView::Column(int vehicle, const std::string& field,
                                      const std::string& unit) const {
  const int c = Index(vehicle, field, unit);
  std::vector<double> out(rows_);
  for (std::size_t r = 0; r < rows_; ++r) out[r] = At(r, c);
  return out;
}

std::vector<double> TraceView::ErrorNorm(int vehicle) const {
  const int ex = Index(vehicle, "e_x", "m"), ey = Index(vehicle, "e_y", "m"),
            ez = Index(vehicle, "e_z", "m");
  std::vector<double> out(rows_);
  for (std::size_t r = 0; r < rows_; ++r) {
    out[r] = std::sqrt(At(r, ex) * At(r, ex) + At(r, ey) * At(r, ey) + At(r, ez) * At(r, ez));
  }
  return out;
}

std::vector<std::size_t> SampleRows(std::size_t rows, std::size_t max_points) {
  std::vector<std::size_t> out;
  if (rows == 0) return out;
  const std::size_t stride = max_points == 0 ? 1 : (rows + max_points - 1) / max_points;
  for (std::size_t r = 0; r < rows; r += std::max<std::size_t>(stride, 1)) out.push_back(r);
  if (out.back() != rows - 1) out.push_back(rows - 1);
  return out;
}

}  // namespace report
}  // namespace auvform
