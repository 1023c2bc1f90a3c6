// The per-step call of the controller does not allocate: every global
// operator new in this binary is counted.

#include <gtest/gtest.h>

#include "counting_new.hpp"

#include "smcpc/control/controller.hpp"
#include "smcpc/control/observer_gain.hpp"

namespace smcpc::control {
namespace {

TEST(Allocation, ControllerStepDoesNotAllocate) {
  for (const PredictorShape sh : {PredictorShape{1, 1, 2, 3, 3}, PredictorShape{3, 2, 10, 20, 4}}) {
    ControllerSpec s;
    s.model = make_abs_model(19.5, 0.198, 0.2);
    s.L = kalman_gain(s.model, {0.02, 0.02, 0.002}, {0.001, 0.001, 0.002});
    s.gains.q = {0.02, 0.02, 0.3};
    s.gains.c = {0.15, 0.15, 0.2};
    s.gains.eps = {0.005, 0.005, 0.01};
    s.gains.zeta = {0.001, 0.001, 0.002};
    s.shape = sh;
    s.saturation = true;
    s.reference = {SineRef{0, 1, 20, 0}, RampRef{0, 0.01, 100}, ConstantRef{0.1}};
    for (int j = 0; j < 8; ++j) s.neighbors.push_back({Vector3(30, 20, 0.2), s.reference});
    AgentController ctrl(s);
    ctrl.reset(Vector3(0.1, 0.2, 0.3));
    std::vector<double> rows(3 * 64, 0.5);
    std::vector<NeighborPrediction> nbr(8, NeighborPrediction{true, 0, 64, rows.data()});
    ctrl.step(0, Vector3(0.1, 0.2, 0.3), nbr);  // warm up
    const long before = smcpc::test::allocations();
    for (long k = 1; k < 40; ++k) {
      ASSERT_EQ(ctrl.step(k, Vector3(0.1, 0.2, 0.3), nbr), StepStatus::ok);
    }
    EXPECT_EQ(smcpc::test::allocations() - before, 0) << "Nu=" << sh.Nu << " Ny=" << sh.Ny;
  }
}

}  // namespace
}  // namespace smcpc::control
