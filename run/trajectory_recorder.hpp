#pragma once
/// @file
/// Records a simulation for trajectory.csv and summary.json: the output
/// rows (only at output samples) and statistics over every integrator step — per vehicle
/// and channel the peak commanded |τ_c| and applied |τ_s|, the time spent saturated, and
/// for formation runs the late formation error and the settle time of ‖e‖.

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "model/fleet.hpp"
#include "model/simulator.hpp"

namespace auvform {

/// Statistics of one vehicle over every observed step.
struct VehicleRunStats {
  Eigen::Vector3d peak_tau_commanded{Eigen::Vector3d::Zero()};  ///< max |τ_c,k| [N, N·m, N·m]
  Eigen::Vector3d peak_tau_applied{Eigen::Vector3d::Zero()};    ///< max |τ_s,k|
  /// Σ of step durations whose left end had |τ_c,k| > τ̄_k [s].
  Eigen::Vector3d saturated_time{Eigen::Vector3d::Zero()};
  /// max ‖e‖ over samples with t ≥ t_final/2 [m]; empty if the run ended before that.
  std::optional<double> late_error_max;
  /// First sample time after which ‖e‖ < threshold up to the last sample [s]; empty if
  /// ‖e‖ ≥ threshold at the last sample.
  std::optional<double> settle_time;
  double peak_error{0.0};  ///< max ‖e‖ over the run [m]
  PlantState<double> final_state{PlantState<double>::Zero()};
};

class TrajectoryRecorder {
 public:
  /// `formation`: add the controller columns and the ‖e‖ statistics. `t_final` [s] sets
  /// the late window t ≥ t_final/2; `settle_threshold` [m] is the settle band of ‖e‖.
  TrajectoryRecorder(const Fleet& fleet, bool formation, double t_final,
                     double settle_threshold = 0.5);

  /// The StepObserver of model/simulator.hpp; feeds Observe.
  StepObserver AsObserver();
  /// Records the step at t (statistics always, a CSV row when `output`).
  void Observe(double t, const Eigen::VectorXd& y, const FleetProbe& probe, bool output);

  /// Column names with units, e.g. "t[s]", "leader.tau_c_u[N]", "leader.rfilt_x[m/s]".
  const std::vector<std::string>& columns() const { return columns_; }
  /// Row-major output samples, columns().size() values per row.
  const std::vector<double>& data() const { return data_; }
  std::size_t row_count() const { return data_.size() / columns_.size(); }
  /// Header plus rows, numbers in shortest round-trip form (bit-exact re-reading).
  std::string Csv() const;

  const VehicleRunStats& stats(int vehicle) const;
  /// The fleet's late error: the max over vehicles of late_error_max [m]; empty when a
  /// vehicle has none (the run ended before t_final/2, or it is not a formation run).
  std::optional<double> FleetLateErrorMax() const;
  const std::vector<std::string>& vehicle_names() const { return names_; }
  double last_time() const { return last_t_; }
  std::int64_t observed_steps() const { return observed_; }
  /// Per-vehicle objects for summary.json (name, peak_tau, peak_tau_applied,
  /// saturated_time, final_state, and for formation runs late_error_max, settle_time).
  nlohmann::ordered_json VehiclesJson() const;
  /// The units of every field of VehiclesJson.
  nlohmann::ordered_json UnitsJson() const;

 private:
  void AddColumns();
  void UpdateStats(double t, const Eigen::VectorXd& y, const FleetProbe& probe);
  void AppendRow(double t, const Eigen::VectorXd& y, const FleetProbe& probe);

  struct Tracker {
    bool violating{false};
    double settle_candidate{0.0};
    bool saturated[3]{false, false, false};
  };

  std::vector<std::string> names_;
  std::vector<Eigen::Vector3d> limits_;
  bool formation_;
  double t_final_, settle_threshold_;
  std::vector<std::string> columns_;
  std::vector<double> data_;
  std::vector<VehicleRunStats> stats_;
  std::vector<Tracker> trackers_;
  double last_t_{0.0};
  std::int64_t observed_{0};
};

}  // namespace auvform
