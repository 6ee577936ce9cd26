// The dual start of a cold level (dual_start.hpp).
#include "dual_start.hpp"

#include <algorithm>

namespace mocca::qp::detail {

DualStart::DualStart(int n, int maxRows)
    : dual_(std::max(n, 1), std::max(maxRows, 1)),
      hessian_(Eigen::MatrixXd::Zero(std::max(n, 1), std::max(n, 1))),
      normals_(Eigen::MatrixXd::Zero(std::max(n, 1), std::max(maxRows, 1))),
      gradient_(Eigen::VectorXd::Zero(std::max(n, 1))),
      values_(Eigen::VectorXd::Zero(std::max(maxRows, 1))),
      lower_(Eigen::VectorXd::Zero(std::max(maxRows, 1))),
      upper_(Eigen::VectorXd::Zero(std::max(maxRows, 1))),
      tolerance_(Eigen::VectorXd::Zero(std::max(maxRows, 1))),
      rows_(std::max(maxRows, 1), 0) {}

void DualStart::addRow(int row, const double* normal, double value, double lower, double upper,
                       double tolerance) {
  const int c = numRows_++;
  rows_[c] = row;
  normals_.col(c).head(r_) = Eigen::Map<const Eigen::VectorXd>(normal, r_);
  values_[c] = value;
  lower_[c] = lower;
  upper_[c] = upper;
  tolerance_[c] = tolerance;
}

bool DualStart::solve(const double* Bdata, int ldB, int mB, const double* d, int maxIterations) {
  iterations_ = 0;
  const int r = r_;
  if (numRows_ == 0) return false;
  const Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>> B(Bdata, mB, r,
                                                                     Eigen::OuterStride<>(ldB));
  auto H = hessian_.topLeftCorner(r, r);
  H.noalias() = B.transpose() * B;
  const double hMax = H.diagonal().maxCoeff();
  if (!(hMax > 0.0)) return false;
  H.diagonal().array() += kRegularisation * hMax;
  // −Bᵀd as a product and a sign flip: Eigen evaluates a negated product into a temporary on
  // the heap, noalias() or not (tests/qp/alloc_test.cpp sees it).
  gradient_.head(r).noalias() = B.transpose() * Eigen::Map<const Eigen::VectorXd>(d, mB);
  gradient_.head(r) = -gradient_.head(r);
  const SolveStatus status =
      dual_.solve(r, numRows_, hessian_.data(), static_cast<int>(hessian_.rows()), gradient_.data(),
                  normals_.data(), static_cast<int>(normals_.rows()), values_.data(), lower_.data(),
                  upper_.data(), tolerance_.data(), maxIterations);
  iterations_ = dual_.iterations();
  return status == SolveStatus::kOptimal;
}

}  // namespace mocca::qp::detail
