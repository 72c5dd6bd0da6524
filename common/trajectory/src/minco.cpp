#include "react/trajectory/minco.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <string>
#include <system_error>

namespace react::trajectory {
namespace {

constexpr int kCoeffs = 6;  // quintic: c0..c5
constexpr int kLower = 6;   // sub-diagonals of A (see minco.hpp)
constexpr int kUpper = 5;   // super-diagonals of A

std::string number(double value) {
  std::array<char, 32> buffer{};
  const auto [end, ec] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  if (ec != std::errc()) return "?";
  return std::string(buffer.data(), end);
}

react::Error error(const std::string& message) { return react::Error{"MincoS3: " + message}; }

// k! / (k - order)!, the factor of t^(k - order) in d^order/dt^order t^k (order <= k).
double falling_factorial(int k, int order) {
  double value = 1.0;
  for (int m = k - order + 1; m <= k; ++m) value *= m;
  return value;
}

// d^order/dt^order of the quintic whose coefficients are rows row0..row0+5 of c, at t (Horner).
Eigen::Vector2d derivative_at(const Eigen::MatrixX2d& c, int row0, double t, int order) {
  Eigen::Vector2d value = Eigen::Vector2d::Zero();
  for (int k = kCoeffs - 1; k >= order; --k) {
    value = value * t + falling_factorial(k, order) * c.row(row0 + k).transpose();
  }
  return value;
}

Eigen::Vector2d not_a_number() {
  return Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
}

}  // namespace

react::Result<bool> MincoS3::reset(const BoundaryState& head, const BoundaryState& tail,
                                   int pieces) {
  generated_ = false;
  if (pieces < 1 || pieces > kMaxPieces) {
    return error("the number of pieces must be in [1, " + std::to_string(kMaxPieces) + "], got " +
                 std::to_string(pieces));
  }
  if (!head.allFinite()) return error("head state (p, v, a) is not finite");
  if (!tail.allFinite()) return error("tail state (p, v, a) is not finite");
  pieces_ = pieces;
  head_ = head;
  tail_ = tail;
  const int n = kCoeffs * pieces;
  c_.setZero(n, 2);
  adjoint_.setZero(n, 2);
  durations_.setZero(pieces);
  starts_.setZero(pieces + 1);
  total_ = 0.0;
  system_.reset(n, kLower, kUpper);
  return true;
}

react::Result<bool> MincoS3::set_tail(const BoundaryState& tail) {
  if (pieces_ == 0) return error("set_tail() before reset()");
  if (!tail.allFinite()) return error("tail state (p, v, a) is not finite");
  generated_ = false;
  tail_ = tail;
  return true;
}

react::Result<bool> MincoS3::generate(const Eigen::Ref<const Eigen::Matrix2Xd>& q,
                                      const Eigen::Ref<const Eigen::VectorXd>& durations) {
  generated_ = false;
  if (pieces_ == 0) return error("generate() before reset()");
  const int m = pieces_;
  if (q.cols() != m - 1) {
    return error("q must have M - 1 = " + std::to_string(m - 1) + " columns, got " +
                 std::to_string(q.cols()));
  }
  if (durations.size() != m) {
    return error("durations must have M = " + std::to_string(m) + " entries, got " +
                 std::to_string(durations.size()));
  }
  for (int i = 0; i < m; ++i) {
    const double t = durations(i);
    if (!std::isfinite(t) || !(t > 0.0)) {
      return error("durations(" + std::to_string(i) + ") = " + number(t) +
                   " must be finite and positive");
    }
  }
  for (int j = 0; j < m - 1; ++j) {
    if (!q.col(j).allFinite()) return error("q column " + std::to_string(j) + " is not finite");
  }

  durations_ = durations;
  starts_(0) = 0.0;
  for (int i = 0; i < m; ++i) starts_(i + 1) = starts_(i) + durations_(i);
  total_ = starts_(m);
  if (!std::isfinite(total_)) return error("the total duration is not finite");

  // Assemble A (band) and b (into c_, solved in place).
  system_.set_zero();
  BandedLu& a = system_;
  // Row `row` = beta^(order)(t)^T on the coefficients of piece `piece`, times `sign`.
  auto put_state_row = [&a](int row, int piece, double t, int order, double sign) {
    const int col0 = kCoeffs * piece;
    double power = 1.0;  // t^(k - order)
    for (int k = order; k < kCoeffs; ++k) {
      a(row, col0 + k) += sign * falling_factorial(k, order) * power;
      power *= t;
    }
  };
  c_.setZero();
  for (int k = 0; k < 3; ++k) {
    put_state_row(k, 0, 0.0, k, 1.0);
    c_.row(k) = head_.col(k).transpose();
  }
  for (int j = 0; j + 1 < m; ++j) {
    const int row = kCoeffs * j + 3;
    const double t = durations_(j);
    put_state_row(row, j, t, 0, 1.0);  // p_j(T_j) = q_j
    c_.row(row) = q.col(j).transpose();
    put_state_row(row + 1, j, t, 3, 1.0);  // jerk continuity
    put_state_row(row + 1, j + 1, 0.0, 3, -1.0);
    put_state_row(row + 2, j, t, 4, 1.0);  // snap continuity
    put_state_row(row + 2, j + 1, 0.0, 4, -1.0);
    for (int k = 0; k < 3; ++k) {  // position, velocity, acceleration continuity
      put_state_row(row + 3 + k, j, t, k, 1.0);
      put_state_row(row + 3 + k, j + 1, 0.0, k, -1.0);
    }
  }
  const int tail_row = kCoeffs * m - 3;
  for (int k = 0; k < 3; ++k) {
    put_state_row(tail_row + k, m - 1, durations_(m - 1), k, 1.0);
    c_.row(tail_row + k) = tail_.col(k).transpose();
  }

  if (!system_.factorize()) {
    return error("the boundary-value system is singular or not finite (extreme durations)");
  }
  system_.solve(c_);
  if (!c_.allFinite()) return error("the coefficients are not finite (extreme durations)");
  generated_ = true;
  return true;
}

Eigen::Vector2d MincoS3::evaluate(double t, int order) const {
  if (!generated_ || std::isnan(t) || order < 0) return not_a_number();
  const double clamped = std::clamp(t, 0.0, total_);
  // First piece whose end time exceeds `clamped` (the last piece at the very end).
  const double* ends = starts_.data() + 1;
  int piece = static_cast<int>(std::upper_bound(ends, ends + pieces_, clamped) - ends);
  piece = std::min(piece, pieces_ - 1);
  return evaluate_piece(piece, clamped - starts_(piece), order);
}

Eigen::Vector2d MincoS3::evaluate_piece(int piece, double t, int order) const {
  if (!generated_ || std::isnan(t) || order < 0 || piece < 0 || piece >= pieces_) {
    return not_a_number();
  }
  if (order >= kCoeffs) return Eigen::Vector2d::Zero();
  const double local = std::clamp(t, 0.0, durations_(piece));
  return derivative_at(c_, kCoeffs * piece, local, order);
}

double MincoS3::energy() const {
  if (!generated_) return std::numeric_limits<double>::quiet_NaN();
  // p''' = 6 c3 + 24 c4 t + 60 c5 t^2, squared and integrated over [0, T].
  double energy = 0.0;
  for (int i = 0; i < pieces_; ++i) {
    const auto c3 = c_.row(kCoeffs * i + 3);
    const auto c4 = c_.row(kCoeffs * i + 4);
    const auto c5 = c_.row(kCoeffs * i + 5);
    const double t1 = durations_(i);
    const double t2 = t1 * t1;
    const double t3 = t2 * t1;
    const double t4 = t3 * t1;
    const double t5 = t4 * t1;
    energy += 36.0 * t1 * c3.squaredNorm() + 144.0 * t2 * c3.dot(c4) +
              192.0 * t3 * c4.squaredNorm() + 240.0 * t3 * c3.dot(c5) + 720.0 * t4 * c4.dot(c5) +
              720.0 * t5 * c5.squaredNorm();
  }
  return energy;
}

void MincoS3::energy_gradient_c(Eigen::MatrixX2d& grad_c) const {
  grad_c.resize(kCoeffs * pieces_, 2);
  if (!generated_) {
    grad_c.setConstant(std::numeric_limits<double>::quiet_NaN());
    return;
  }
  for (int i = 0; i < pieces_; ++i) {
    const int row = kCoeffs * i;
    const auto c3 = c_.row(row + 3);
    const auto c4 = c_.row(row + 4);
    const auto c5 = c_.row(row + 5);
    const double t1 = durations_(i);
    const double t2 = t1 * t1;
    const double t3 = t2 * t1;
    const double t4 = t3 * t1;
    const double t5 = t4 * t1;
    grad_c.middleRows<3>(row).setZero();
    grad_c.row(row + 3) = 72.0 * t1 * c3 + 144.0 * t2 * c4 + 240.0 * t3 * c5;
    grad_c.row(row + 4) = 144.0 * t2 * c3 + 384.0 * t3 * c4 + 720.0 * t4 * c5;
    grad_c.row(row + 5) = 240.0 * t3 * c3 + 720.0 * t4 * c4 + 1440.0 * t5 * c5;
  }
}

void MincoS3::energy_gradient_T(Eigen::VectorXd& grad_T) const {
  grad_T.resize(pieces_);
  if (!generated_) {
    grad_T.setConstant(std::numeric_limits<double>::quiet_NaN());
    return;
  }
  // dJ_i/dT_i = ||p_i'''(T_i)||^2 (the integrand at the upper limit).
  for (int i = 0; i < pieces_; ++i) {
    grad_T(i) = derivative_at(c_, kCoeffs * i, durations_(i), 3).squaredNorm();
  }
}

react::Result<bool> MincoS3::propagate_gradient(const Eigen::Ref<const Eigen::MatrixX2d>& grad_c,
                                                const Eigen::Ref<const Eigen::VectorXd>& grad_T,
                                                Eigen::Matrix2Xd& grad_q,
                                                Eigen::VectorXd& total_grad_T,
                                                BoundaryState* grad_tail) {
  if (!generated_) return error("propagate_gradient() without a trajectory (call generate())");
  const int m = pieces_;
  if (grad_c.rows() != kCoeffs * m) {
    return error("grad_c must have 6M = " + std::to_string(kCoeffs * m) + " rows, got " +
                 std::to_string(grad_c.rows()));
  }
  if (grad_T.size() != m) {
    return error("grad_T must have M = " + std::to_string(m) + " entries, got " +
                 std::to_string(grad_T.size()));
  }
  // lambda = A^{-T} dK/dc = dK/db.
  adjoint_ = grad_c;
  system_.solve_transpose(adjoint_);

  grad_q.resize(2, m - 1);
  for (int j = 0; j + 1 < m; ++j) grad_q.col(j) = adjoint_.row(kCoeffs * j + 3).transpose();
  if (grad_tail != nullptr) {
    for (int k = 0; k < 3; ++k) grad_tail->col(k) = adjoint_.row(kCoeffs * m - 3 + k).transpose();
  }

  // dK/dT_i = g_T,i - lambda^T (dA/dT_i) c. Each row evaluating beta^(k)(T_i)^T c_i contributes
  // its T_i-derivative p_i^(k+1)(T_i).
  total_grad_T.resize(m);
  for (int i = 0; i < m; ++i) {
    const int row0 = kCoeffs * i;
    const double t = durations_(i);
    const Eigen::Vector2d d1 = derivative_at(c_, row0, t, 1);
    const Eigen::Vector2d d2 = derivative_at(c_, row0, t, 2);
    const Eigen::Vector2d d3 = derivative_at(c_, row0, t, 3);
    const auto lambda = [this](int row) { return adjoint_.row(row).transpose(); };
    double correction = 0.0;
    if (i + 1 < m) {
      const int row = row0 + 3;
      const Eigen::Vector2d d4 = derivative_at(c_, row0, t, 4);
      const Eigen::Vector2d d5 = derivative_at(c_, row0, t, 5);
      correction = lambda(row).dot(d1) + lambda(row + 1).dot(d4) + lambda(row + 2).dot(d5) +
                   lambda(row + 3).dot(d1) + lambda(row + 4).dot(d2) + lambda(row + 5).dot(d3);
    } else {
      const int row = kCoeffs * m - 3;
      correction = lambda(row).dot(d1) + lambda(row + 1).dot(d2) + lambda(row + 2).dot(d3);
    }
    total_grad_T(i) = grad_T(i) - correction;
  }
  return true;
}

void MincoS3::to_pieces(std::vector<QuinticPiece>& pieces) const {
  if (!generated_) {
    pieces.clear();
    return;
  }
  pieces.resize(static_cast<std::size_t>(pieces_));
  for (int i = 0; i < pieces_; ++i) {
    QuinticPiece& piece = pieces[static_cast<std::size_t>(i)];
    piece.duration = durations_(i);
    piece.coefficients = c_.middleRows<kCoeffs>(kCoeffs * i).transpose();
  }
}

std::vector<QuinticPiece> MincoS3::to_pieces() const {
  std::vector<QuinticPiece> pieces;
  to_pieces(pieces);
  return pieces;
}

}  // namespace react::trajectory
