// The founding report's loop in C++ with Pinocchio: at each of its 5001 samples, the TCP
// Jacobian at the sample's joints (forward kinematics included), the joint rates of the
// step by an LU solve of J qd = v, gravity, and tau = g - J^T F. The joints, velocities and
// wrenches are scriber's (loop_inputs), so both sides evaluate the same states; the rates
// are summed into a checksum so that nothing is optimised away. Best of 200 passes.
// Pinocchio 4's headers: the model and data, the algorithms, the binary format.
#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/serialization.hpp>

#include <Eigen/LU>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: loop MODEL.bin INPUTS.txt\n");
    return 2;
  }
  pinocchio::Model model;
  model.loadFromBinary(argv[1]);
  pinocchio::Data data(model);
  const auto tip = model.getFrameId("tcp");
  std::ifstream in(argv[2]);
  int samples = 0, n = 0;
  in >> samples >> n;
  std::vector<Eigen::VectorXd> q(samples, Eigen::VectorXd(n));
  std::vector<Eigen::Matrix<double, 6, 1>> v(samples), wrench(samples);
  std::vector<double> dt(samples);
  for (int k = 0; k < samples; ++k) {
    for (int j = 0; j < n; ++j) in >> q[k][j];
    for (int j = 0; j < 6; ++j) in >> v[k][j];
    for (int j = 0; j < 6; ++j) in >> wrench[k][j];
    in >> dt[k];
  }
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, n);
  Eigen::VectorXd tau(n);
  double best = 1e300, checksum = 0.0;
  for (int pass = 0; pass < 200; ++pass) {
    const auto started = std::chrono::steady_clock::now();
    for (int k = 0; k < samples; ++k) {
      J.setZero();
      pinocchio::computeFrameJacobian(model, data, q[k], tip, pinocchio::LOCAL_WORLD_ALIGNED, J);
      Eigen::Matrix<double, 6, 6> square = J.leftCols(6);
      Eigen::Matrix<double, 6, 1> qd = square.partialPivLu().solve(v[k]);
      const Eigen::VectorXd& g = pinocchio::computeGeneralizedGravity(model, data, q[k]);
      tau.noalias() = g - J.transpose() * wrench[k];
      checksum += qd.sum() * dt[k] + tau.sum();
    }
    const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - started;
    best = std::min(best, elapsed.count());
  }
  std::printf("pinocchio %d samples: %.3f ms (best of 200, Jacobian + LU solve + gravity + J^T F) checksum %g\n", samples,
              best * 1e3, checksum);
  return 0;
}
