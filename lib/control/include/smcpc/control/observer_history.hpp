#pragma once
// The observer of eq. 21 with a short memory, so that a measurement that
// arrives late is not wasted.
//
// Per controller step k the observer moves from x-hat(k-s|k-s-1) to
// x-hat(k-s+1|k-s) with the measurement y(k-s) and the input u(k-s) the
// controller knows it applied:
//     x+ = (A - L C) x + L y + B u.
// When y(k-s) is missing, the observer runs on its model: y := C x (so the
// innovation is zero). Each step is recorded (the state before it, the input,
// the measurement if any). When the measurement of a recorded step arrives
// later, revise() puts it in and re-runs every later step from that record,
// with the inputs as recorded and, where a step still has no measurement,
// C x of the re-run state. The state after that is exactly (bit for bit) the
// one the measurement would have given on time with the same inputs.
//
// The memory holds the last `capacity` steps; a measurement older than that
// is dropped (revise() says so). Nothing allocates after construction.

#include <cstddef>
#include <vector>

#include "smcpc/control/abs_model.hpp"

namespace smcpc::control {

class ObserverHistory {
 public:
  ObserverHistory() = default;
  /// `capacity` steps of memory (0: late measurements are never used).
  ObserverHistory(const AbsModel& model, const Matrix63& L, std::size_t capacity);

  /// Starts at x0 with an empty memory.
  void reset(const Vector6& x0);

  /// Step k with the measurement y: returns x-hat after it.
  const Vector6& update(long k, const Vector3& y, const Vector3& u);
  /// Step k without a measurement: the model's own C x stands in for it.
  const Vector6& predict(long k, const Vector3& u);

  /// The measurement step k should have had. False (and nothing changes)
  /// when step k is not in the memory or already had its measurement.
  bool revise(long k, const Vector3& y);

  const Vector6& state() const noexcept { return x_; }
  void set_state(const Vector6& x) noexcept { x_ = x; }
  std::size_t capacity() const noexcept { return records_.size(); }

 private:
  struct Record {
    long step = 0;
    Vector6 x = Vector6::Zero();  // the state before the step
    Vector3 y = Vector3::Zero();  // the measurement (measured) or C x
    Vector3 u = Vector3::Zero();
    bool measured = false;
  };
  Vector6 advance(const Vector6& x, const Vector3& y, const Vector3& u) const;
  void record(long k, const Vector3& y, const Vector3& u, bool measured);

  Matrix6 A_minus_LC_ = Matrix6::Zero();
  Matrix63 L_ = Matrix63::Zero();
  Matrix63 B_ = Matrix63::Zero();
  Matrix36 C_ = Matrix36::Zero();
  Vector6 x_ = Vector6::Zero();
  std::vector<Record> records_;  // ring
  std::size_t next_ = 0;         // where the next record goes
  std::size_t size_ = 0;         // records held
};

}  // namespace smcpc::control
