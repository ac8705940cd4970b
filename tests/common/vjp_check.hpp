#pragma once
/// @file
/// The check every vector–Jacobian product of the law is held to: against forward-mode
/// AutoDiff of its forward function, by the dot-product identity ȳ·(J v) = (Jᵀȳ)·v for
/// kAutoDiffChunk random directions v at once (one AutoDiff evaluation).

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <random>

#include "common/scalar.hpp"

namespace auvform {
namespace test {

/// x as AutoDiff variables with the random directions `dirs` (n × kAutoDiffChunk).
inline Eigen::Matrix<AutoDiff, Eigen::Dynamic, 1> SeedDirections(const Eigen::VectorXd& x,
                                                                 const Eigen::MatrixXd& dirs) {
  Eigen::Matrix<AutoDiff, Eigen::Dynamic, 1> xa(x.size());
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    xa[j].value() = x[j];
    xa[j].derivatives() = dirs.row(j).transpose();
  }
  return xa;
}

/// The worst relative mismatch |ȳ·(J v) − x̄·v| / (|ȳ·(J v)| + |x̄·v| + floor) over the
/// directions, where J is the Jacobian of f at x (f maps an AutoDiff vector to one),
/// ȳ = ybar and x̄ = xbar_vjp the product under test. `floor` keeps a vanishing pair from
/// dividing by zero: it is ‖ȳ‖‖x̄‖·1e-300 plus the smallest normal double.
template <class F>
double WorstVjpMismatch(const Eigen::VectorXd& x, const Eigen::VectorXd& ybar,
                        const Eigen::VectorXd& xbar_vjp, F&& f, std::mt19937_64* rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd dirs(x.size(), kAutoDiffChunk);
  for (Eigen::Index j = 0; j < dirs.size(); ++j) dirs.data()[j] = normal(*rng);
  const Eigen::Matrix<AutoDiff, Eigen::Dynamic, 1> ya = f(SeedDirections(x, dirs));
  double worst = 0.0;
  for (int k = 0; k < kAutoDiffChunk; ++k) {
    double forward = 0.0;
    for (Eigen::Index i = 0; i < ya.size(); ++i) forward += ybar[i] * ya[i].derivatives()[k];
    const double reverse = xbar_vjp.dot(dirs.col(k));
    const double scale = std::fabs(forward) + std::fabs(reverse) + 1e-300;
    worst = std::max(worst, std::fabs(forward - reverse) / scale);
  }
  return worst;
}

/// A vector of n standard normal draws.
inline Eigen::VectorXd NormalVector(Eigen::Index n, std::mt19937_64* rng, double sigma = 1.0) {
  std::normal_distribution<double> normal(0.0, sigma);
  Eigen::VectorXd v(n);
  for (Eigen::Index j = 0; j < n; ++j) v[j] = normal(*rng);
  return v;
}

}  // namespace test
}  // namespace auvform
