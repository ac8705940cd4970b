#pragma once
/// @file
/// Column access to a recorded run (run/trajectory_recorder.hpp) by vehicle and name,
/// for the report's figures: e.g. Column(i, "e_x", "m") reads "NAME.e_x[m]".

#include <string>
#include <vector>

#include "run/trajectory_recorder.hpp"

namespace auvform {
namespace report {

class TraceView {
 public:
  explicit TraceView(const TrajectoryRecorder& recorder);

  std::size_t rows() const { return rows_; }
  int vehicles() const { return static_cast<int>(recorder_->vehicle_names().size()); }
  const std::string& name(int vehicle) const;
  /// Index of "NAME.field[unit]" of `vehicle`; throws std::out_of_range if absent.
  int Index(int vehicle, const std::string& field, const std::string& unit) const;
  /// Index of a full column name; −1 if absent.
  int Find(const std::string& column) const;
  double At(std::size_t row, int column) const { return data_[row * width_ + column]; }
  double Time(std::size_t row) const { return At(row, 0); }
  /// A whole column.
  std::vector<double> Column(int vehicle, const std::string& field, const std::string& unit) const;
  /// ‖e_i‖₂ per row [m].
  std::vector<double> ErrorNorm(int vehicle) const;

 private:
  const TrajectoryRecorder* recorder_;
  const std::vector<double>& data_;
  std::size_t width_, rows_;
};

/// Every `stride`-th row index and the last one, so long runs give figures of bounded size.
std::vector<std::size_t> SampleRows(std::size_t rows, std::size_t max_points);

}  // namespace report
}  // namespace auvform
