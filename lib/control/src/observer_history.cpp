#include "smcpc/control/observer_history.hpp"

namespace smcpc::control {

ObserverHistory::ObserverHistory(const AbsModel& model, const Matrix63& L, std::size_t capacity)
    : A_minus_LC_(model.A - L * model.C), L_(L), B_(model.B), C_(model.C), records_(capacity) {}

void ObserverHistory::reset(const Vector6& x0) {
  x_ = x0;
  next_ = 0;
  size_ = 0;
}

// Eq. 21. The same expression for every step, first run or re-run, so that a
// re-run reproduces it bit for bit.
Vector6 ObserverHistory::advance(const Vector6& x, const Vector3& y, const Vector3& u) const {
  return A_minus_LC_ * x + L_ * y + B_ * u;
}

void ObserverHistory::record(long k, const Vector3& y, const Vector3& u, bool measured) {
  if (records_.empty()) return;
  Record& r = records_[next_];
  r.step = k;
  r.x = x_;
  r.y = y;
  r.u = u;
  r.measured = measured;
  next_ = (next_ + 1) % records_.size();
  if (size_ < records_.size()) ++size_;
}

const Vector6& ObserverHistory::update(long k, const Vector3& y, const Vector3& u) {
  record(k, y, u, true);
  x_ = advance(x_, y, u);
  return x_;
}

const Vector6& ObserverHistory::predict(long k, const Vector3& u) {
  const Vector3 y = C_ * x_;
  record(k, y, u, false);
  x_ = advance(x_, y, u);
  return x_;
}

bool ObserverHistory::revise(long k, const Vector3& y) {
  const std::size_t n = records_.size();
  // Oldest record first: index (next_ - size_ + i) mod n.
  std::size_t first = n;
  for (std::size_t i = 0; i < size_; ++i) {
    const std::size_t at = (next_ + n - size_ + i) % n;
    if (records_[at].step == k) {
      first = i;
      break;
    }
  }
  if (first == n) return false;
  Record& hit = records_[(next_ + n - size_ + first) % n];
  if (hit.measured) return false;
  hit.y = y;
  hit.measured = true;
  Vector6 x = hit.x;
  for (std::size_t i = first; i < size_; ++i) {
    Record& r = records_[(next_ + n - size_ + i) % n];
    r.x = x;
    if (!r.measured) r.y = C_ * x;
    x = advance(x, r.y, r.u);
  }
  x_ = x;
  return true;
}

}  // namespace smcpc::control
