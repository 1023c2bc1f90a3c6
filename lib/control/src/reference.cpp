#include "smcpc/control/reference.hpp"

#include <cmath>
#include <numbers>

namespace smcpc::control {
namespace {

struct Evaluator {
  double t;

  RefPoint operator()(const ConstantRef& r) const { return {r.value, 0.0, 0.0}; }

  RefPoint operator()(const RampRef& r) const {
    if (t < r.until) {
      return {r.start + r.rate * t, r.rate, 0.0};
    }
    return {r.start + r.rate * r.until, 0.0, 0.0};
  }

  RefPoint operator()(const StepRef& r) const { return {t < r.at ? r.before : r.after, 0.0, 0.0}; }

  RefPoint operator()(const SineRef& r) const {
    const double w = 2.0 * std::numbers::pi / r.period;
    const double arg = w * t + r.phase;
    return {r.offset + r.amplitude * std::sin(arg), r.amplitude * w * std::cos(arg),
            -r.amplitude * w * w * std::sin(arg)};
  }
};

}  // namespace

RefPoint evaluate(const AxisReference& ref, double t) {
  return std::visit(Evaluator{t}, ref);
}

}  // namespace smcpc::control
