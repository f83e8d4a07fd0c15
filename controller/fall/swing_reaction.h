// SwingReaction: what a step's swing, or a lift's motion, does to the rest of the robot
// (docs/controller.md, SupportPlanner *Swing reaction*, *Lift reaction*).
//
// Any internal motion enters as D = Σ m_i Δp_i and H = Σ m_i (p_i − a) × Δp_i about a point a
// (InternalMotion): a step's swing leg by the leg model below (SwingLegMotion), a lift by its
// IK's whole-body motion (SwingLegTask::LiftMotion).
//
// While the swing leg moves, the internal forces leave the angular momentum about the stance
// pivot P unchanged (gravity acts on the whole robot and is integrated by the FallPredictor):
// the rest of the robot turns the other way. Integrated over the swing, the leg's angular
// "displacement" h = Σ_i m_i (p_i − P) × Δp_i turns the robot by Δθ = −I_P⁻¹ h (small angles,
// I_P the whole robot's inertia about P). The leg's bodies move with the foot in proportion to
// their depth below the hip (a leg swinging from the hip: f_i = (z_hip − z_i) / (z_hip − z_ankle)
// in the torso frame, Δp_i = f_i Δp_foot), so h = (S + m_f (a₀ − P)) × Δp with m_f = Σ m_i f_i,
// S = Σ m_i f_i (p_i − a₀) and a₀ the swing ankle at the trigger. The whole CoM moves by
// m_f Δp / M with the leg.
//
// Which parts of Δθ act: about a corner (a free pivot) all three; about an edge e (a hinge)
// the tilt about e and the spin about the vertical (an edge carries little torsional friction:
// the measured spin of the stance foot, docs/controller.md), not the tilt across the edge, which
// the floor stops. The spin turns the stance sole about P.
//
// Reads:   RobotModel, SolverData (UpdateKinematics at the measured q), RobotState.
// Writes:  only its outputs. No heap allocation.
#pragma once

#include <Eigen/Core>
#include <array>

#include "controller/estimation/robot_state.h"
#include "controller/fall/fall_predictor.h"
#include "controller/solver/robot_model.h"
#include "controller/solver/solver_data.h"

namespace safefall {

// The swing leg's mass distribution at the trigger, world axes.
struct SwingLegMass {
  bool valid = false;
  double moving_mass_kg = 0.0;                           // m_f = Σ m_i f_i
  Eigen::Vector3d S_W = Eigen::Vector3d::Zero();         // Σ m_i f_i (p_i − a₀) [kg·m]
  Eigen::Vector3d p_W_ankle0 = Eigen::Vector3d::Zero();  // a₀
};

SwingLegMass SwingLegMassOf(const RobotModel& model, const SolverData& data,
                            const RobotState& state, Side swing);

// The stance pivot the reaction turns the robot about.
struct SwingPivot {
  bool valid = false;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  bool hinge = false;                              // an edge …
  Eigen::Vector3d e_W = Eigen::Vector3d::UnitX();  // … along this unit axis
};

// The pivot of a prediction on `stance` (the edge nearest the pivot when it is not a vertex).
SwingPivot SwingPivotOf(const SupportPolygon& stance, const FallPrediction& prediction,
                        double ground_z_m);

struct SwingReaction {
  Eigen::Vector3d dtheta_W = Eigen::Vector3d::Zero();  // rotation vector [rad]
  Eigen::Matrix3d R_W = Eigen::Matrix3d::Identity();
  Eigen::Vector3d dp_W_com = Eigen::Vector3d::Zero();  // CoM shift with the leg [m]
};

// A motion of the robot's bodies relative to the stance foot (world axes), as the reaction needs
// it: D = Σ m_i Δp_i (M times the CoM's displacement) and H = Σ m_i (p_i − a) × Δp_i about the
// point a, so that about any pivot P, h = H + (a − P) × D.
struct InternalMotion {
  bool valid = false;
  Eigen::Vector3d D_W = Eigen::Vector3d::Zero();      // [kg·m]
  Eigen::Vector3d H_W = Eigen::Vector3d::Zero();      // about p_W_ref [kg·m²]
  Eigen::Vector3d p_W_ref = Eigen::Vector3d::Zero();  // a
};

// The swing leg of `leg` moving with its foot by dp_W_foot (x, y): H = S × Δp, D = m_f Δp about
// a₀.
InternalMotion SwingLegMotion(const SwingLegMass& leg, const Eigen::Vector2d& dp_W_foot);

// The reaction of `motion` about `pivot` on the robot in state `in` (the CoM state when it
// acts). `spin_fraction` scales the spin about the vertical (1: no torsional friction).
SwingReaction ComputeReaction(const InternalMotion& motion, const SwingPivot& pivot,
                              const FallPredictorInput& in, double spin_fraction);

// The reaction of a swing of the foot by dp_W_foot (x, y), about `pivot`, on the robot in state
// `in` (the CoM state at landing): ComputeReaction of SwingLegMotion.
SwingReaction ComputeSwingReaction(const SwingLegMass& leg, const SwingPivot& pivot,
                                   const FallPredictorInput& in, const Eigen::Vector2d& dp_W_foot,
                                   double spin_fraction);

// `in` with the reaction applied: CoM turned about the pivot and shifted, velocity and inertia
// turned.
FallPredictorInput ApplySwingReaction(const FallPredictorInput& in, const SwingPivot& pivot,
                                      const SwingReaction& reaction);

// A ground point turned by the reaction's spin about the pivot (the stance sole's corners).
Eigen::Vector2d SpinAboutPivot(const Eigen::Vector2d& p_W, const SwingPivot& pivot,
                               const SwingReaction& reaction);

}  // namespace safefall
