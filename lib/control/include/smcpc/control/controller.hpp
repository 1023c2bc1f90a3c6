#pragma once
// One agent's sliding-mode cloud predictive controller (eqs 17-20, 36-40).
//
// Per step k the controller is given y(k-s) and its neighbours' latest output
// predictions, and computes U-hat = gamma + M C-hat (eq. 37): gamma is the
// sliding-mode predictive law on the predicted state (eq. 38), C-hat the
// cooperative term minimising eq. 19 (eq. 40). Resolutions, see docs/math.md#cooperative-term:
// - C-hat is added outside the -I_mJ(...) bracket (eqs 36-37; eqs 17-18 put
//   it inside, which is unstable for almost every horizon).
// - Weights are quadratic forms stacked time-major, I (x) W_ij and I (x) W_i;
//   Phi = I_C H_Y M, Gamma = sum_j Phi' (I (x) W_ij) Phi + I (x) W_i (eq. 40
//   prints W_ij in front of M', but it sits between I_C' and I_C).
// - Eqs 39-40's "+ Y_dj" is "+ Y_di": the cost equalises tracking errors
//   (Y_j - Y_dj) - (Y_i - Y_di).
// - sat() in eq. 38 is of the predicted sliding variable at k+a relative to
//   the desired one, spread over the horizon by S_gn (alternating signs, as
//   printed); S_q multiplies S-hat - S_d; v-hat_d in eqs 17-18 is v_dot_d.
// - The last block row of M is [0 ... 0 I]: the applied input is the plain SMC
//   at x-hat(k+a|k-s) plus the last block of C-hat.
// - The observer update (21) for the next step uses u(k-s), the oldest entry of
//   U(k-s) (the newest command itself when tau = 0).
// - Until every neighbour's prediction is present, C-hat is zero. A silent
//   neighbour leaves the term (W_ij = 0, Gamma without it); with every
//   neighbour silent, U-hat is gamma exactly, as with cooperation off.
// - Neighbour predictions are indexed by absolute step: this controller reads
//   the rows for steps k+a+1 ... k+a+N_y (eq. 31's I_Cij becomes a lookup).
//
// M, Gamma^-1 and every stacked matrix are computed once in the constructor,
// and so are the cooperative gains for every set of silent neighbours when
// there are at most kPrecomputedNeighbors neighbours (2^n - 1 sets). step()
// does not throw, and it does not allocate, with one exception: with more
// neighbours than that, the first step in which a given set of them is
// silent builds that set's gains (one Gamma inverse) and keeps them; later
// steps with the same set do not allocate (tests/unit/control/
// allocation_test.cpp tries both).

#include <Eigen/Core>
#include <span>
#include <vector>

#include "smcpc/control/abs_model.hpp"
#include "smcpc/control/observer_history.hpp"
#include "smcpc/control/predictor.hpp"
#include "smcpc/control/reference.hpp"
#include "smcpc/control/sliding_mode.hpp"

namespace smcpc::control {

/// Body-frame force box of the six-valve layout (docs/math.md#thrusters).
struct ForceBox {
  double fx = 0.5;        ///< |f_xb| [N]
  double fy = 0.25;       ///< |f_yb| [N]
  double torque = 0.075;  ///< |f_T| [N m]
};

struct NeighborSpec {
  Vector3 W = Vector3::Zero();  ///< diagonal of W_ij
  AgentReference reference;     ///< the neighbour's reference (Y_dj)
};

struct ControllerSpec {
  AbsModel model;
  Matrix63 L = Matrix63::Zero();
  SlidingModeGains gains;
  PredictorShape shape;  ///< the delays the controller compensates (0, 0 with prediction off)
  Vector3 W_self = Vector3::Ones();
  AgentReference reference;
  std::vector<NeighborSpec> neighbors;
  bool cooperation = true;
  bool saturation = false;
  ForceBox box;
  /// Steps of observer memory for late measurements (observer_history.hpp).
  std::size_t observer_history = 0;
};

/// A neighbour's latest prediction: rows of y-hat_j, oldest first, row r for
/// absolute step first_step + r, three values (x, y, phi) per row.
struct NeighborPrediction {
  bool present = false;
  long first_step = 0;
  int rows = 0;
  const double* data = nullptr;
  /// Dropped out of the cooperative term (silent for too long, runtime's
  /// call): W_ij = 0 for it, as the paper's remark on single-agent stability
  /// allows; the other neighbours keep cooperating (Gamma without it).
  bool silent = false;
};

enum class StepStatus {
  ok,
  cooperation_waiting,    ///< a neighbour's first prediction has not arrived: C-hat = 0
  neighbor_rows_missing,  ///< a prediction lacks rows this step needs: C-hat = 0
};

/// How sat() is evaluated; the two linear modes exist for the stability
/// analysis (inside the band sat is s / zeta, outside it is constant).
enum class SatMode { nominal, linear_inside_band, constant_outside_band };

class AgentController {
 public:
  /// Up to this many neighbours, step() never allocates (see above).
  static constexpr std::size_t kPrecomputedNeighbors = 8;

  /// Precomputes the stacked predictor, M, Gamma^-1. Throws
  /// std::invalid_argument when the specification is inconsistent.
  explicit AgentController(ControllerSpec spec);

  /// Start-up (docs/math.md#start-up-conventions): the agent rests at y0 before t = 0, so
  /// the observer starts at [y0; 0] and every past input is zero.
  void reset(const Vector3& y0);

  /// One control step at step k with the measurement y(k-s) and one entry per
  /// neighbour (in ControllerSpec::neighbors order).
  [[nodiscard]] StepStatus step(long k, const Vector3& y_measured,
                                std::span<const NeighborPrediction> neighbors);
  /// Step k without y(k-s) (late or lost): the observer's own prediction
  /// C x-hat(k-s|k-s-1) stands in for it, so the estimate runs on the model
  /// and the inputs applied.
  [[nodiscard]] StepStatus step_without_measurement(long k,
                                                    std::span<const NeighborPrediction> neighbors);
  /// The measurement that step k (an earlier step) went without, arrived
  /// late: the observer re-runs from step k (observer_history.hpp). False
  /// when step k is older than the memory or had its measurement.
  bool revise_measurement(long k, const Vector3& y_measured);

  /// The absolute steps of the neighbour rows step k reads: k+a+1 ... k+a+N_y.
  long first_row_needed(long k) const { return k + spec_.shape.a + 1; }
  long last_row_needed(long k) const { return k + spec_.shape.a + spec_.shape.Ny; }

  // Results of the last step.
  long apply_step() const { return last_k_ + spec_.shape.a; }  ///< step of u-hat(k+a)
  /// U-hat, newest first (u(k+a+N_u) ... u(k+a)); after saturation if enabled.
  const VectorX& u_hat() const { return u_hat_; }
  /// The input applied at apply_step(): the last block of U-hat.
  Vector3 applied_input() const { return u_hat_.tail<3>(); }
  /// C-hat of the last step (zero when cooperation was inactive).
  const VectorX& cooperative_term() const { return c_hat_; }
  /// Predicted outputs with the final U-hat, newest first, rows for steps
  /// k+a+N_y+cbar ... k+a+1 (what the neighbours receive).
  const VectorX& predicted_outputs() const { return y_pred_; }
  long first_prediction_step() const { return last_k_ + spec_.shape.a + 1; }

  // State, for the stability analysis and for tests.
  const Vector6& observer_state() const { return observer_.state(); }  ///< x-hat(k-s|k-s-1)
  const VectorX& past_inputs() const { return u_past_; }               ///< U(k-s), newest first
  void set_state(const Vector6& x_hat, const VectorX& u_past);
  void set_sat_mode(SatMode mode) { sat_mode_ = mode; }

  const ControllerSpec& spec() const { return spec_; }
  const StackedPredictor& predictor() const { return pred_; }
  const MatrixX& M() const { return M_; }
  const MatrixX& gamma_inverse() const { return gamma_inv_; }

 private:
  StepStatus run(long k, const Vector3& y, bool measured,
                 std::span<const NeighborPrediction> neighbors);
  void sliding_mode_law(long k, const Vector3& y);
  StepStatus cooperate(long k, std::span<const NeighborPrediction> neighbors);
  double saturate(double s, int axis) const;
  void apply_force_box(long k, const Vector3& y);

  ControllerSpec spec_;
  StackedPredictor pred_;
  MatrixX M_;          // (I + I_mJ S_q H_S + I_mJ S_c H_V)^-1
  MatrixX M_neg_mj_;   // -M I_mJ, so gamma = M_neg_mj w
  MatrixX gamma_inv_;  // Gamma^-1
  MatrixX coop_gain_;  // M Gamma^-1 Phi': U-hat += coop_gain (sum_j W_j r_j)
  MatrixX K_;          // Gamma^-1 Phi': C-hat = K (sum_j W_j r_j)
  MatrixX H_Y_own_;    // the rows of H_Y that I_C keeps
  MatrixX Phi_;        // I_C H_Y M (eq. 40)
  // Gamma^-1 Phi' and M Gamma^-1 Phi' for a set of neighbours that dropped
  // out: by bit mask of the silent ones (made in the constructor, up to
  // kPrecomputedNeighbors neighbours), else keyed by the silent flags and
  // made on first use.
  struct CoopGains {
    MatrixX K;
    MatrixX coop_gain;
  };
  std::vector<CoopGains> silent_gains_;
  std::vector<std::pair<std::vector<bool>, CoopGains>> dropped_gains_;
  const CoopGains& gains_without(const std::vector<bool>& silent);
  CoopGains make_gains(const std::vector<bool>& silent) const;
  std::vector<bool> silent_;
  SatMode sat_mode_ = SatMode::nominal;

  // State: x-hat(k-s|k-s-1) lives in the observer.
  ObserverHistory observer_;
  VectorX u_past_;
  long last_k_ = 0;

  // Workspace and results (sized once).
  VectorX b_s_, b_v_, b_y_, w_, gamma_, u_hat_, c_hat_, y_pred_, y_own_, e_own_, acc_;
  VectorX s_d_, v_d_, a_d_;
};

}  // namespace smcpc::control
