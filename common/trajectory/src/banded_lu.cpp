#include "react/trajectory/banded_lu.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace react::trajectory {

void BandedLu::reset(int n, int lower, int upper) {
  n_ = std::max(n, 0);
  lower_ = std::max(lower, 0);
  upper_ = std::max(upper, 0);
  width_ = lower_ + upper_ + 1;
  data_.assign(static_cast<std::size_t>(n_) * static_cast<std::size_t>(width_), 0.0);
}

void BandedLu::set_zero() { std::fill(data_.begin(), data_.end(), 0.0); }

bool BandedLu::factorize() {
  for (int k = 0; k < n_; ++k) {
    const double pivot = (*this)(k, k);
    if (!std::isfinite(pivot) || pivot == 0.0) return false;
    const int row_end = std::min(n_ - 1, k + lower_);
    const int col_end = std::min(n_ - 1, k + upper_);
    for (int i = k + 1; i <= row_end; ++i) {
      double& l = (*this)(i, k);
      if (l == 0.0) continue;
      l /= pivot;
      for (int j = k + 1; j <= col_end; ++j) (*this)(i, j) -= l * (*this)(k, j);
    }
  }
  return true;
}

void BandedLu::solve(Eigen::Ref<Eigen::MatrixXd> rhs) const {
  for (Eigen::Index col = 0; col < rhs.cols(); ++col) {
    // L y = b (unit diagonal), forward.
    for (int i = 0; i < n_; ++i) {
      double sum = rhs(i, col);
      for (int k = std::max(0, i - lower_); k < i; ++k) sum -= (*this)(i, k) * rhs(k, col);
      rhs(i, col) = sum;
    }
    // U x = y, backward.
    for (int i = n_ - 1; i >= 0; --i) {
      double sum = rhs(i, col);
      const int end = std::min(n_ - 1, i + upper_);
      for (int j = i + 1; j <= end; ++j) sum -= (*this)(i, j) * rhs(j, col);
      rhs(i, col) = sum / (*this)(i, i);
    }
  }
}

void BandedLu::solve_transpose(Eigen::Ref<Eigen::MatrixXd> rhs) const {
  for (Eigen::Index col = 0; col < rhs.cols(); ++col) {
    // U^T z = g (U^T is lower triangular), forward.
    for (int i = 0; i < n_; ++i) {
      double sum = rhs(i, col);
      for (int k = std::max(0, i - upper_); k < i; ++k) sum -= (*this)(k, i) * rhs(k, col);
      rhs(i, col) = sum / (*this)(i, i);
    }
    // L^T y = z (unit upper triangular), backward.
    for (int i = n_ - 1; i >= 0; --i) {
      double sum = rhs(i, col);
      const int end = std::min(n_ - 1, i + lower_);
      for (int k = i + 1; k <= end; ++k) sum -= (*this)(k, i) * rhs(k, col);
      rhs(i, col) = sum;
    }
  }
}

}  // namespace react::trajectory
