#include "run/trajectory_recorder.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace auvform {
namespace {

const char* const kAxes[3] = {"x", "y", "z"};

void AppendNumber(double v, std::string* out) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  out->append(buf, res.ptr);
}

}  // namespace

TrajectoryRecorder::TrajectoryRecorder(const Fleet& fleet, bool formation, double t_final,
                                       double settle_threshold)
    : formation_(formation), t_final_(t_final), settle_threshold_(settle_threshold) {
  for (const auto& v : fleet) {
    names_.push_back(v.name);
    limits_.push_back(v.limits.AsVector());
  }
  stats_.resize(fleet.size());
  trackers_.resize(fleet.size());
  AddColumns();
}

void TrajectoryRecorder::AddColumns() {
  columns_.push_back("t[s]");
  for (const auto& n : names_) {
    auto add = [&](const std::string& name, const std::string& unit) {
      columns_.push_back(n + "." + name + "[" + unit + "]");
    };
    for (int k = 0; k < kPlantSize; ++k) add(plant::kNames[k], plant::kUnits[k]);
    for (int k = 0; k < 3; ++k) add(std::string("tau_c_") + kTorqueNames[k], kTorqueUnits[k]);
    for (int k = 0; k < 3; ++k) add(std::string("tau_s_") + kTorqueNames[k], kTorqueUnits[k]);
    for (int k = 0; k < 5; ++k) {
      add(std::string("tau_w_") + kDisturbanceNames[k], kDisturbanceUnits[k]);
    }
    if (!formation_) continue;
    for (const char* prefix : {"zeta_", "zeta_d_", "e_"}) {
      for (const char* a : kAxes) add(prefix + std::string(a), "m");
    }
    for (const char* a : kAxes) add(std::string("rfilt_") + a, "m/s");
    add("W_norm", "-");
    add("V_norm", "-");
    add("rho_hat", "N");
    for (int k = 0; k < 3; ++k) add(std::string("sat_") + kTorqueNames[k], "0/1");
  }
}

StepObserver TrajectoryRecorder::AsObserver() {
  return [this](double t, const Eigen::VectorXd& y, const FleetProbe& probe, bool output) {
    Observe(t, y, probe, output);
  };
}

void TrajectoryRecorder::Observe(double t, const Eigen::VectorXd& y, const FleetProbe& probe,
                                 bool output) {
  if (probe.size() != names_.size()) {
    throw std::invalid_argument("TrajectoryRecorder: probe has the wrong vehicle count");
  }
  UpdateStats(t, y, probe);
  if (output) AppendRow(t, y, probe);
  last_t_ = t;
  observed_++;
}

void TrajectoryRecorder::UpdateStats(double t, const Eigen::VectorXd& y,
                                     const FleetProbe& probe) {
  const double dt = observed_ > 0 ? t - last_t_ : 0.0;
  const bool late = t >= 0.5 * t_final_ * (1.0 - 1e-12);
  for (std::size_t i = 0; i < names_.size(); ++i) {
    VehicleRunStats& s = stats_[i];
    Tracker& tr = trackers_[i];
    const VehicleProbe& p = probe[i];
    for (int k = 0; k < 3; ++k) {
      if (tr.saturated[k]) s.saturated_time[k] += dt;
      tr.saturated[k] = std::fabs(p.tau_c[k]) > limits_[i][k];
      s.peak_tau_commanded[k] = std::max(s.peak_tau_commanded[k], std::fabs(p.tau_c[k]));
      s.peak_tau_applied[k] = std::max(s.peak_tau_applied[k], std::fabs(p.tau_s[k]));
    }
    s.final_state = y.segment<kPlantSize>(static_cast<Eigen::Index>(kPlantSize * i));
    if (!formation_) continue;
    const double e = p.error.norm();
    s.peak_error = std::max(s.peak_error, e);
    if (late) s.late_error_max = std::max(s.late_error_max.value_or(0.0), e);
    if (e >= settle_threshold_) {
      tr.violating = true;
    } else if (tr.violating || observed_ == 0) {
      tr.violating = false;
      tr.settle_candidate = t;
    }
    s.settle_time = tr.violating ? std::nullopt : std::optional<double>(tr.settle_candidate);
  }
}

void TrajectoryRecorder::AppendRow(double t, const Eigen::VectorXd& y, const FleetProbe& probe) {
  data_.push_back(t);
  for (std::size_t i = 0; i < names_.size(); ++i) {
    const VehicleProbe& p = probe[i];
    const Eigen::Index off = static_cast<Eigen::Index>(kPlantSize * i);
    for (int k = 0; k < kPlantSize; ++k) data_.push_back(y[off + k]);
    for (int k = 0; k < 3; ++k) data_.push_back(p.tau_c[k]);
    for (int k = 0; k < 3; ++k) data_.push_back(p.tau_s[k]);
    for (int k = 0; k < 5; ++k) data_.push_back(p.tau_w[k]);
    if (!formation_) continue;
    for (const auto* v : {&p.zeta, &p.zeta_d, &p.error, &p.filtered_error}) {
      for (int k = 0; k < 3; ++k) data_.push_back((*v)[k]);
    }
    data_.push_back(p.w_norm);
    data_.push_back(p.v_norm);
    data_.push_back(p.rho_hat);
    for (int k = 0; k < 3; ++k) data_.push_back(std::fabs(p.tau_c[k]) > limits_[i][k] ? 1 : 0);
  }
}

std::string TrajectoryRecorder::Csv() const {
  std::string out;
  out.reserve(columns_.size() * 24 * (row_count() + 1));
  for (std::size_t c = 0; c < columns_.size(); ++c) out += (c ? "," : "") + columns_[c];
  out += '\n';
  const std::size_t n = columns_.size();
  for (std::size_t r = 0; r < row_count(); ++r) {
    for (std::size_t c = 0; c < n; ++c) {
      if (c) out += ',';
      AppendNumber(data_[r * n + c], &out);
    }
    out += '\n';
  }
  return out;
}

const VehicleRunStats& TrajectoryRecorder::stats(int vehicle) const {
  return stats_.at(static_cast<std::size_t>(vehicle));
}

std::optional<double> TrajectoryRecorder::FleetLateErrorMax() const {
  if (stats_.empty()) return std::nullopt;
  double late = 0.0;
  for (const auto& s : stats_) {
    if (!s.late_error_max) return std::nullopt;
    late = std::max(late, *s.late_error_max);
  }
  return late;
}

nlohmann::ordered_json TrajectoryRecorder::VehiclesJson() const {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  auto channels = [](const Eigen::Vector3d& v) {
    nlohmann::ordered_json j;
    for (int k = 0; k < 3; ++k) j[kTorqueNames[k]] = v[k];
    return j;
  };
  auto optional = [](const std::optional<double>& v) {
    return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr);
  };
  for (std::size_t i = 0; i < names_.size(); ++i) {
    const VehicleRunStats& s = stats_[i];
    nlohmann::ordered_json v;
    v["name"] = names_[i];
    v["peak_tau"] = channels(s.peak_tau_commanded);
    v["peak_tau_applied"] = channels(s.peak_tau_applied);
    v["saturated_time"] = channels(s.saturated_time);
    nlohmann::ordered_json state;
    for (int k = 0; k < kPlantSize; ++k) state[plant::kNames[k]] = s.final_state[k];
    v["final_state"] = state;
    if (formation_) {
      v["late_error_max"] = optional(s.late_error_max);
      v["settle_time"] = optional(s.settle_time);
      v["peak_error"] = s.peak_error;
    }
    list.push_back(v);
  }
  return list;
}

nlohmann::ordered_json TrajectoryRecorder::UnitsJson() const {
  nlohmann::ordered_json torque, state;
  for (int k = 0; k < 3; ++k) torque[kTorqueNames[k]] = kTorqueUnits[k];
  for (int k = 0; k < kPlantSize; ++k) state[plant::kNames[k]] = plant::kUnits[k];
  nlohmann::ordered_json u = {{"peak_tau", torque},
                      {"peak_tau_applied", torque},
                      {"saturated_time", "s"},
                      {"final_state", state}};
  if (formation_) {
    u["late_error_max"] = "m";
    u["settle_time"] = "s";
    u["peak_error"] = "m";
  }
  return u;
}

}  // namespace auvform
