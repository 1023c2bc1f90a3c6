#include "smcpc/control/abs_model.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace smcpc::control {

AbsModel make_abs_model(double mass, double inertia, double T) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(mass) || !positive(inertia) || !positive(T)) {
    throw std::invalid_argument(
        "ABS model needs finite positive mass, inertia and T; got m=" + std::to_string(mass) +
        " J=" + std::to_string(inertia) + " T=" + std::to_string(T));
  }
  AbsModel m;
  m.mass = mass;
  m.inertia = inertia;
  m.T = T;
  m.A.setIdentity();
  m.A.topRightCorner<3, 3>() = T * Matrix3::Identity();
  m.A_inv.setIdentity();
  m.A_inv.topRightCorner<3, 3>() = -T * Matrix3::Identity();
  const Vector3 inv_mj(1.0 / mass, 1.0 / mass, 1.0 / inertia);
  m.B.setZero();
  m.B.topRows<3>() = (0.5 * T * T * inv_mj).asDiagonal();
  m.B.bottomRows<3>() = (T * inv_mj).asDiagonal();
  m.C.setZero();
  m.C.leftCols<3>().setIdentity();
  return m;
}

Vector3 inertia_diagonal(const AbsModel& model) {
  return {model.mass, model.mass, model.inertia};
}

}  // namespace smcpc::control
