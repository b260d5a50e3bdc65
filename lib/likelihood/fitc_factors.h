#pragma once
// The named factors of one FITC evaluation (fitc_likelihood.h), in the order the stages
// make them. Each field keeps one meaning for its whole life; V = L_uu^-1 K_uf (M x N) and
// lambda_i = diag K_ff - |v_i|^2 + 1/beta are the per-row quantities behind the sums.
//
// Everything FITC needs from the data is a sum over data rows i (FitcStatistics), and so is
// everything the gradient needs back from them (FitcGradientSums): a block of rows gives a
// partial, disjoint blocks combine by operator+=, and the combined sums give the same value
// and gradient as one block of all the rows. This is the seam for distributing the rows
// (over MPI ranks, or over row blocks of a device pass).
#include <Eigen/Dense>

namespace tclvm::likelihood {

// From Z and the kernel only: the Cholesky factor of K_uu (+ jitter) and its inverse.
struct FitcInducing {
  Eigen::MatrixXd Kuu;   // K(Z, Z), white included (GPmat convention)
  Eigen::MatrixXd Lu;    // lower: Lu Lu^T = K_uu + jitter I
  Eigen::MatrixXd Linv;  // Lu^-1
};

// Sums over data rows (statistics stage). Partials of disjoint row blocks add.
struct FitcStatistics {
  Eigen::MatrixXd VLV;          // sum_i v_i v_i^T / lambda_i  = V Lambda^-1 V^T   (M x M)
  Eigen::MatrixXd VLY;          // sum_i v_i y_i^T / lambda_i  = V Lambda^-1 Y     (M x D)
  double yLy = 0;               // sum_i |y_i|^2 / lambda_i
  double log_det_lambda = 0;    // sum_i log lambda_i
  Eigen::Index rows = 0;        // how many rows the sums cover (N once combined)

  FitcStatistics& operator+=(const FitcStatistics& other);
};

// From the combined statistics (value stage): A = I + V Lambda^-1 V^T and what the
// value, the gradient and the posterior need of it.
struct FitcFactors {
  Eigen::MatrixXd A;       // I + VLV                                 (M x M)
  Eigen::MatrixXd La;      // lower: La La^T = A
  Eigen::MatrixXd Ainv;    // A^-1
  Eigen::MatrixXd c;       // A^-1 VLY                                (M x D)
  Eigen::MatrixXd Valpha;  // V alpha = VLY - (A - I) c, alpha = C^-1 Y  (M x D)
  Eigen::MatrixXd VaVa;    // (V alpha)(V alpha)^T, for the K_uu gradient   (M x M)
  double value = 0;        // -log p(Y)
};

// Sums over data rows that the gradient stage returns for the finishing stage
// (partials of disjoint row blocks add, like FitcStatistics).
struct FitcGradientSums {
  Eigen::MatrixXd VwV;  // sum_i w_i v_i v_i^T, w_i = D/2 h_i / lambda_i^2 + |alpha_i|^2 / 2  (M x M)
  double sum_g = 0;     // sum_i g_i, g_i = dL/dlambda_i
  Eigen::VectorXd ddiag;  // sum_i g_i d k(x_i, x_i) / d params: the kernel's diag gradient

  FitcGradientSums& operator+=(const FitcGradientSums& other);
};

}  // namespace tclvm::likelihood
