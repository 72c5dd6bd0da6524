#pragma once

#include <Eigen/Core>
#include <vector>

namespace react::trajectory {

// A square n x n band matrix with `lower` sub-diagonals and `upper` super-diagonals, and its LU
// factorisation WITHOUT pivoting (Doolittle: unit lower L, upper U, both kept in the band, so
// factorising costs O(n * lower * upper) and solving O(n * (lower + upper)) per right-hand
// side). Without pivoting the factorisation is only safe for matrices whose leading principal
// minors are all non-zero and whose Schur complements stay well scaled; MincoS3's boundary-value
// system is such a matrix for positive durations (see minco.hpp). factorize() refuses a zero or
// non-finite pivot instead of dividing by it.
//
// Storage is row-major inside the band: entry (i, j) with -lower <= j - i <= upper lives at
// data[i * (lower + upper + 1) + (j - i + lower)]. reset() is the only call that allocates.
class BandedLu {
 public:
  // Sizes the matrix and zeroes it. Requires n >= 0, lower >= 0, upper >= 0.
  void reset(int n, int lower, int upper);
  // Zeroes every stored entry (keeps the size; no allocation).
  void set_zero();

  int size() const { return n_; }
  int lower() const { return lower_; }
  int upper() const { return upper_; }

  // Entry (i, j); requires 0 <= i, j < n and -lower <= j - i <= upper. Before factorize() it is
  // A(i, j); after it, L(i, j) below the diagonal and U(i, j) on and above it.
  double& operator()(int i, int j) { return data_[index(i, j)]; }
  double operator()(int i, int j) const { return data_[index(i, j)]; }

  // In-place LU factorisation. Returns false (the matrix is then partly overwritten) if a pivot is
  // zero or not finite.
  bool factorize();
  // After a successful factorize(): solves A X = B in place (B is n x k, column by column).
  void solve(Eigen::Ref<Eigen::MatrixXd> rhs) const;
  // After a successful factorize(): solves A^T X = B in place (the adjoint system).
  void solve_transpose(Eigen::Ref<Eigen::MatrixXd> rhs) const;

 private:
  int index(int i, int j) const { return i * width_ + (j - i + lower_); }

  int n_ = 0;
  int lower_ = 0;
  int upper_ = 0;
  int width_ = 1;
  std::vector<double> data_;
};

}  // namespace react::trajectory
