// RobotModel: the immutable description of the robot that every solver algorithm reads (the
// Model half of the Model / Data split, docs/solver.md). Built once from the MJCF
// (models/nao/nao.xml); const afterwards.
//
// Reads:   the MJCF file (or string) once, at Load(): the 24 hinges named as kJointNames, the
//          torso body, the two foot (ankle-roll) bodies, the sole box geoms, the 8 FSR sites,
//          joint ranges, actuator force ranges, keyframes.
// Writes:  nothing after construction.
// Params:  RobotModelConfig (body/geom names, which leg owns the shared HipYawPitch, joint speed
//          limits, the HipYawPitch coupling).
//
// Frames: T = torso body frame (the paper's "body frame"), A = ankle frame of a foot (the
// l_ankle / r_ankle body frame, origin on the ankle-roll axis, torso-aligned at zero pose).
//
// Independent joint coordinates ("coords"). The NAO has 24 hinges but 23 independent
// coordinates: RHipYawPitch is driven by the LHipYawPitch motor (one motor for both hips,
// models/nao/SOURCES.md *Kinematics*). The coupling is described here, once, and used by the
// Jacobians, the IK and J_I alike. Coordinate order:
//   [0, 6)    the 6-dof leg: shared HipYawPitch, HipRoll, HipPitch, KneePitch, AnklePitch,
//             AnkleRoll
//   [6, 11)   the 5-dof leg: HipRoll, HipPitch, KneePitch, AnklePitch, AnkleRoll
//   [11, 16)  left arm: LShoulderPitch, LShoulderRoll, LElbowYaw, LElbowRoll, LWristYaw
//   [16, 21)  right arm: RShoulderPitch, RShoulderRoll, RElbowYaw, RElbowRoll, RWristYaw
//   [21, 23)  head: HeadYaw, HeadPitch
// so the first kNumLegCoords = 11 coordinates are the paper's θ = [θ_R; θ_L] (Eq. 3) when the
// right leg is the 6-dof one (the default, as in the paper); either leg may be chosen.
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "controller/robot_interface.h"

struct mjModel_;

namespace safefall {

enum class Side : int { kLeft = 0, kRight = 1 };
inline constexpr Side OtherSide(Side s) { return s == Side::kLeft ? Side::kRight : Side::kLeft; }
inline constexpr int Index(Side s) { return static_cast<int>(s); }

inline constexpr int kNumLegCoords = 11;  // paper Eq. 3–9: 6 + 5 leg joints
inline constexpr int kNumArmCoords = 5;   // per arm
inline constexpr int kNumHeadCoords = 2;
inline constexpr int kNumCoords = kNumLegCoords + 2 * kNumArmCoords + kNumHeadCoords;  // 23
inline constexpr int kLeftArmCoord0 = kNumLegCoords;
inline constexpr int kRightArmCoord0 = kLeftArmCoord0 + kNumArmCoords;
inline constexpr int kHeadCoord0 = kRightArmCoord0 + kNumArmCoords;
static_assert(kNumCoords == kNumJoints - 1, "one coupled joint");

using LegVector = Eigen::Matrix<double, kNumLegCoords, 1>;  // (11 x 1) leg coordinates
using CoordVector = Eigen::Matrix<double, kNumCoords, 1>;   // (23 x 1) all coordinates

// q[slave] = multiplier · q[master]. The NAO's one hardware coupling (models/nao/SOURCES.md
// *Kinematics*).
struct JointCoupling {
  JointId master = kLHipYawPitch;
  JointId slave = kRHipYawPitch;
  double multiplier = 1.0;
};

struct JointLimit {
  double lower_rad = 0.0;  // MJCF joint range
  double upper_rad = 0.0;
  double speed_rad_s = 0.0;  // no-load joint speed (RobotModelConfig::speed_limit_rad_s)
  double torque_Nm = 0.0;    // actuator forcerange (the master's for the coupled slave)
};

// The sole's bottom rectangle of one foot, ankle frame A, from the sole box geom.
struct SoleRectangle {
  Eigen::Vector2d center_A = Eigen::Vector2d::Zero();   // (x, y) of the bottom face centre [m]
  Eigen::Vector2d half_size = Eigen::Vector2d::Zero();  // half length (x), half width (y) [m]
  double bottom_z_A = 0.0;                              // z of the bottom face [m]
  // Bottom-face corners, counter-clockwise seen from above: front-left, rear-left, rear-right,
  // front-right. [m], ankle frame.
  std::array<Eigen::Vector3d, 4> corners_A{};
};

// One body of the kinematic tree rooted at the torso, extracted from the MJCF at Load (MuJoCo's
// body order: parents before children). Everything UpdateKinematics needs to place the body for
// given hinge angles: its frame B relative to the parent frame P at the hinge's reference angle,
// its hinge (axis and anchor in B), and its mass properties (inertial frame I in B).
struct KinematicBody {
  int mj_body = -1;  // MuJoCo body id (SolverData's subtree_* arrays are indexed by it)
  int parent = -1;   // index of the parent in RobotModel::KinematicTree(); -1 for the torso
  Eigen::Matrix3d R_P_B = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_P_B = Eigen::Vector3d::Zero();
  int joint = -1;  // JointId of the body's hinge; -1 = welded to the parent
  Eigen::Vector3d axis_B = Eigen::Vector3d::UnitZ();   // unit hinge axis
  Eigen::Vector3d anchor_B = Eigen::Vector3d::Zero();  // a point on the axis [m]
  double q_ref_rad = 0.0;                              // hinge angle at which B = (R_P_B, p_P_B)
  double mass_kg = 0.0;
  Eigen::Vector3d p_B_com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d I_B_com = Eigen::Matrix3d::Zero();  // rotational inertia about the CoM, B axes

  // Constants of the hinge rotation, derived from the above at Load (Rodrigues' formula):
  // R_P_B Rot(a, θ) = cos θ · R_P_B + sin θ · R_P_B [a]× + (1 − cos θ) · (R_P_B a) aᵀ.
  Eigen::Matrix3d R_P_B_cross = Eigen::Matrix3d::Zero();  // R_P_B [a]×
  Eigen::Matrix3d R_P_B_outer = Eigen::Matrix3d::Zero();  // (R_P_B a) aᵀ
  Eigen::Vector3d axis_P = Eigen::Vector3d::UnitZ();      // R_P_B a (the axis does not turn)
  Eigen::Vector3d anchor_P = Eigen::Vector3d::Zero();     // p_P_B + R_P_B o_B (nor the anchor)
};

// NAO V5 no-load joint speeds [rad/s]: the table of controller/joint_speed_limits.h
// (models/nao/SOURCES.md *Actuators*), which the backends use to clamp commands too.
JointVector NaoV5NoLoadSpeeds_rad_s();

struct RobotModelConfig {
  std::string torso_body = "torso";
  std::string root_joint = "root";  // free joint of the torso ("" = none)
  std::array<std::string, 2> foot_bodies = {"l_ankle", "r_ankle"};  // indexed by Side
  std::array<std::string, 2> sole_geoms = {"l_sole", "r_sole"};     // box geoms
  std::string stand_keyframe = "stand";
  Side six_dof_leg = Side::kRight;  // owner of the shared HipYawPitch
  JointCoupling coupling;
  JointVector speed_limit_rad_s = NaoV5NoLoadSpeeds_rad_s();
};

class RobotModel;

// Result of RobotModel::Load: `model` is null iff `error` is non-empty.
struct RobotModelLoad {
  std::shared_ptr<const RobotModel> model;
  std::string error;
  explicit operator bool() const { return model != nullptr; }
};

class RobotModel {
 public:
  // Compiles the MJCF at `mjcf_path` and extracts everything below. Fails (null model, error
  // message naming the missing or malformed element) on any MuJoCo compile error or on a model
  // that lacks a named element or has it in the wrong place.
  [[nodiscard]] static RobotModelLoad Load(const std::string& mjcf_path,
                                           const RobotModelConfig& config = {});
  // Same from an MJCF string (tests use small inline models).
  [[nodiscard]] static RobotModelLoad LoadFromString(std::string_view mjcf_xml,
                                                     const RobotModelConfig& config = {});

  ~RobotModel();
  RobotModel(const RobotModel&) = delete;
  RobotModel& operator=(const RobotModel&) = delete;

  const RobotModelConfig& Config() const { return config_; }
  const JointCoupling& Coupling() const { return config_.coupling; }
  Side SixDofLeg() const { return config_.six_dof_leg; }

  // Coordinate k → the joint whose angle it is (the coupling master for the shared coordinate).
  const std::array<JointId, kNumCoords>& CoordJoints() const { return coord_joint_; }
  // Joint → its coordinate (the slave maps to its master's coordinate).
  int CoordOfJoint(JointId j) const { return joint_coord_[j]; }
  // Chain torso → foot: [HipYawPitch hinge of that side, HipRoll, HipPitch, KneePitch,
  // AnklePitch, AnkleRoll]. Element 0 is the slave hinge for the slave's side.
  const std::array<JointId, 6>& LegJoints(Side s) const { return leg_joints_[Index(s)]; }
  // Coordinates of LegJoints(s), element-wise (element 0 is the shared coordinate, 0).
  const std::array<int, 6>& LegCoords(Side s) const { return leg_coords_[Index(s)]; }
  const std::array<JointId, kNumArmCoords>& ArmJoints(Side s) const {
    return arm_joints_[Index(s)];
  }
  const std::array<JointId, kNumHeadCoords>& HeadJoints() const { return head_joints_; }

  const JointLimit& Limit(JointId j) const { return limits_[j]; }
  // Lower/upper bounds of coordinate k (intersection of master and slave ranges for the shared).
  double CoordLower_rad(int k) const { return coord_lower_[k]; }
  double CoordUpper_rad(int k) const { return coord_upper_[k]; }

  const SoleRectangle& Sole(Side s) const { return soles_[Index(s)]; }
  Side FsrSide(FsrId f) const { return f < kRFsrFL ? Side::kLeft : Side::kRight; }
  // FSR site position in its foot's ankle frame [m].
  const Eigen::Vector3d& FsrPosition_A(FsrId f) const { return fsr_p_A_[f]; }

  double TotalMass_kg() const { return total_mass_kg_; }
  // The stand keyframe's joint angles and torso pose (world), if the MJCF has one.
  bool HasStandPose() const { return has_stand_; }
  const JointVector& StandJoints_rad() const { return stand_q_; }
  const Eigen::Vector3d& StandTorsoPosition_W() const { return stand_p_W_torso_; }
  const Eigen::Matrix3d& StandTorsoRotation_W() const { return stand_R_W_torso_; }

  // Solver-internal (SolverData and the algorithms in controller/solver/ only): the kinematic
  // tree and MuJoCo index maps. Nothing outside controller/solver/ may use these. The compiled
  // MuJoCo model itself is not kept: the solver computes its own forward kinematics from the
  // tree (kinematics.cc, docs/performance.md).
  const std::vector<KinematicBody>& KinematicTree() const { return tree_; }
  int NumMjBodies() const { return num_mj_bodies_; }  // size of SolverData's per-body arrays
  int FootTreeIndex(Side s) const { return foot_tree_index_[Index(s)]; }
  // Tree indices of the bodies between the torso and either foot (torso excluded), parents first;
  // and the joints not on those chains (arms, head).
  const std::vector<int>& LegChainTreeIndices() const { return leg_chain_; }
  const std::vector<JointId>& NonLegJoints() const { return non_leg_joints_; }
  int TorsoBody() const { return torso_body_; }
  int FootBody(Side s) const { return foot_body_[Index(s)]; }
  int JointQposAdr(JointId j) const { return qpos_adr_[j]; }
  int JointMjId(JointId j) const { return mj_joint_[j]; }
  int RootQposAdr() const { return root_qpos_adr_; }  // -1 without a free root joint
  // Body whose frame moves with joint j (the child body of the hinge).
  int JointBody(JointId j) const { return joint_body_[j]; }
  // Joint j lies on the chain torso → foot of side s.
  bool JointMovesFoot(JointId j, Side s) const { return moves_foot_[Index(s)][j]; }

 private:
  RobotModel() = default;
  static RobotModelLoad Build(mjModel_* mj, const RobotModelConfig& config);

  RobotModelConfig config_;
  std::vector<KinematicBody> tree_;
  int num_mj_bodies_ = 0;
  std::array<int, 2> foot_tree_index_{-1, -1};
  std::vector<int> leg_chain_;
  std::vector<JointId> non_leg_joints_;
  std::array<JointId, kNumCoords> coord_joint_{};
  std::array<int, kNumJoints> joint_coord_{};
  std::array<std::array<JointId, 6>, 2> leg_joints_{};
  std::array<std::array<int, 6>, 2> leg_coords_{};
  std::array<std::array<JointId, kNumArmCoords>, 2> arm_joints_{};
  std::array<JointId, kNumHeadCoords> head_joints_{};
  std::array<JointLimit, kNumJoints> limits_{};
  std::array<double, kNumCoords> coord_lower_{};
  std::array<double, kNumCoords> coord_upper_{};
  std::array<SoleRectangle, 2> soles_{};
  std::array<Eigen::Vector3d, kNumFsrs> fsr_p_A_{};
  double total_mass_kg_ = 0.0;
  bool has_stand_ = false;
  JointVector stand_q_{};
  Eigen::Vector3d stand_p_W_torso_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d stand_R_W_torso_ = Eigen::Matrix3d::Identity();
  int torso_body_ = -1;
  std::array<int, 2> foot_body_{-1, -1};
  std::array<int, kNumJoints> qpos_adr_{};
  std::array<int, kNumJoints> mj_joint_{};
  std::array<int, kNumJoints> joint_body_{};
  std::array<std::array<bool, kNumJoints>, 2> moves_foot_{};
  int root_qpos_adr_ = -1;
};

// Coordinates ↔ joint vectors. CoordsFromJoints reads the master for the shared coordinate;
// JointsFromCoords writes every joint of the coordinates, the slave = multiplier · master.
CoordVector CoordsFromJoints(const RobotModel& model, const JointVector& q);
void JointsFromCoords(const RobotModel& model, const CoordVector& coords, JointVector& q);
// Sets q[slave] = multiplier · q[master].
void ApplyCoupling(const RobotModel& model, JointVector& q);
// Clamps every joint to its MJCF range (then re-applies the coupling).
void ClampToLimits(const RobotModel& model, JointVector& q);

}  // namespace safefall
