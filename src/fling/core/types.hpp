// SPDX-License-Identifier: MIT
#pragma once
/// Basic numeric types shared by every layer. `double` only.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

namespace fling {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec9 = Eigen::Matrix<double, 9, 1>;
using Mat9 = Eigen::Matrix<double, 9, 9>;
using Vec12 = Eigen::Matrix<double, 12, 1>;
using Mat12 = Eigen::Matrix<double, 12, 12>;
using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;
using MatX3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using SpMat = Eigen::SparseMatrix<double>;  // column-major, int indices
using Triplet = Eigen::Triplet<double>;
using Triplets = std::vector<Triplet>;

/// (row, col) of one entry of a sparse matrix whose pattern is fixed for a model's lifetime.
struct SparseEntry {
  int row;
  int col;
};

/// The 3-vector of node `i` inside a stacked #nodes*3 vector.
inline auto node(Eigen::Ref<VecX> x, int i) { return x.segment<3>(3 * i); }
inline auto node(const Eigen::Ref<const VecX>& x, int i) { return x.segment<3>(3 * i); }

}  // namespace fling
