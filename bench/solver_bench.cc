// Cost of the Robot Solver per control tick on the full NAO model (issue 3 item 8; aim ≤ 50 µs).
// BM_SolverFullUpdate is one full update: FK + foot Jacobians (Eq. 1–4) + CoM and CoM Jacobian +
// CRB inertia and J_I (Eq. 9) + one foot-to-foot IK iteration (Eq. 7). Run:
//   build-solver/bench/solver_bench
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <iostream>

#include "controller/solver/balance_state.h"
#include "controller/solver/inertia.h"
#include "controller/solver/inverse_kinematics.h"
#include "controller/solver/kinematics.h"
#include "controller/solver/robot_model.h"
#include "server/common/build_paths.h"

namespace safefall {
namespace {

const RobotModel& Model() {
  static const std::shared_ptr<const RobotModel> model = [] {
    RobotModelLoad load = RobotModel::Load(std::string(DefaultModelDir()) + "/nao.xml");
    if (!load) {
      std::cerr << load.error << "\n";
      std::exit(1);
    }
    return load.model;
  }();
  return *model;
}

// A step target 5 cm forward and 3 cm out from stand, body held over the stance foot.
InverseKinematicsTarget StepTarget(const RobotModel& model, SolverData& data) {
  UpdateKinematics(model, data, model.StandJoints_rad());
  InverseKinematicsTarget target;
  target.stance = Side::kLeft;
  target.X_S_swing = SwingInStance(data, Side::kLeft);
  target.X_S_swing.translation() += Eigen::Vector3d(0.05, -0.03, 0.0);
  target.X_S_torso = TorsoInFoot(data, Side::kLeft);
  return target;
}

void BM_SolverFullUpdate(benchmark::State& state) {
  const RobotModel& model = Model();
  SolverData data(model);
  const InverseKinematicsTarget target = StepTarget(model, data);
  const InverseKinematicsConfig config;
  JointVector q = model.StandJoints_rad();
  for (auto _ : state) {
    JointVector q_tick = q;
    UpdateKinematics(model, data, q_tick);
    benchmark::DoNotOptimize(ComputeLegJacobian(model, data, Side::kLeft));
    benchmark::DoNotOptimize(ComputeLegJacobian(model, data, Side::kRight));
    benchmark::DoNotOptimize(ComputeFootToFootJacobian(model, data));
    benchmark::DoNotOptimize(Com_T(data));
    benchmark::DoNotOptimize(ComputeComJacobian(model, data, Root::kLeftFoot));
    benchmark::DoNotOptimize(CentroidalInertia_T(data));
    benchmark::DoNotOptimize(ComputeInertiaJacobian(model, data, Root::kLeftFoot));
    benchmark::DoNotOptimize(InverseKinematicsStep(model, data, target, config, q_tick));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_SolverFullUpdate)->Unit(benchmark::kMicrosecond);

void BM_UpdateKinematics(benchmark::State& state) {
  const RobotModel& model = Model();
  SolverData data(model);
  const JointVector q = model.StandJoints_rad();
  for (auto _ : state) {
    UpdateKinematics(model, data, q);
    benchmark::DoNotOptimize(data.p_T_com);
  }
}
BENCHMARK(BM_UpdateKinematics)->Unit(benchmark::kMicrosecond);

void BM_InertiaJacobian(benchmark::State& state) {
  const RobotModel& model = Model();
  SolverData data(model);
  UpdateKinematics(model, data, model.StandJoints_rad());
  for (auto _ : state)
    benchmark::DoNotOptimize(ComputeInertiaJacobian(model, data, Root::kLeftFoot));
}
BENCHMARK(BM_InertiaJacobian)->Unit(benchmark::kMicrosecond);

void BM_InverseKinematicsSolve(benchmark::State& state) {
  const RobotModel& model = Model();
  SolverData data(model);
  const InverseKinematicsTarget target = StepTarget(model, data);
  int iterations = 0;
  for (auto _ : state) {
    JointVector q = model.StandJoints_rad();
    const InverseKinematicsResult r = SolveInverseKinematics(model, data, target, {}, q);
    iterations = r.iterations;
    benchmark::DoNotOptimize(q);
  }
  state.counters["ik_iterations"] = iterations;
}
BENCHMARK(BM_InverseKinematicsSolve)->Unit(benchmark::kMicrosecond);

void BM_BalanceState(benchmark::State& state) {
  const RobotModel& model = Model();
  SolverData data(model);
  BalanceInput in;
  in.q_rad = model.StandJoints_rad();
  in.base.p_W_torso = model.StandTorsoPosition_W();
  in.has_velocity = true;
  in.has_fsr = true;
  in.fsr_N.fill(3.0);
  BalanceState out;
  for (auto _ : state) {
    ComputeBalanceState(model, data, in, {}, out);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_BalanceState)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace safefall

BENCHMARK_MAIN();
