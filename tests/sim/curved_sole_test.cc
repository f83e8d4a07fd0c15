// Table I's curved foot perimeter (profile foot_shape "curved", nao_hardware's default): the scene
// swaps the sole boxes for the rounded outline, the robot stands on it as on the box, its FSRs
// still weigh it, and a diagonal topple pivots on the rounded corner, not on the box's corner.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "server/common/build_paths.h"
#include "server/sim/mujoco_world.h"
#include "server/sim/simulation.h"

namespace safefall {
namespace {

std::shared_ptr<const SceneModel> Scene(FootShape shape) {
  std::string error;
  auto scene = LoadSceneModel(DefaultModelDir(), {}, &error, shape);
  EXPECT_TRUE(scene) << error;
  return scene;
}

int Geom(const mjModel* m, const char* name) { return mj_name2id(m, mjOBJ_GEOM, name); }

TEST(CurvedSole, TheFootShapeChoosesWhichSoleCollidesAndIsDrawn) {
  for (FootShape shape : {FootShape::kRectangular, FootShape::kCurved}) {
    auto scene = Scene(shape);
    ASSERT_TRUE(scene);
    const mjModel* m = scene->model.get();
    const bool curved = shape == FootShape::kCurved;
    for (const char* box : {"l_sole", "r_sole"}) {
      const int g = Geom(m, box);
      ASSERT_GE(g, 0) << box;
      EXPECT_EQ(m->geom_contype[g] != 0, !curved) << box;
      EXPECT_EQ(m->geom_rgba[4 * g + 3] > 0.0f, !curved) << box;
      for (const char* corner : {"fl", "fr", "rl", "rr"}) {
        const std::string name = std::string(box) + "_curved_" + corner;
        const int c = Geom(m, name.c_str());
        ASSERT_GE(c, 0) << name;
        EXPECT_EQ(m->geom_contype[c] != 0, curved) << name;
        EXPECT_EQ(m->geom_conaffinity[c] != 0, curved) << name;
        EXPECT_EQ(m->geom_rgba[4 * c + 3] > 0.0f, curved) << name;
      }
    }
  }
  // One model per shape (the scene cache keys on it).
  EXPECT_NE(Scene(FootShape::kRectangular)->model, Scene(FootShape::kCurved)->model);
}

// Standing 2 s on the curved soles: the torso stays put and the 8 FSRs carry the weight.
TEST(CurvedSole, TheRobotStandsOnItAndTheFsrsWeighIt) {
  auto scene = Scene(FootShape::kCurved);
  ASSERT_TRUE(scene);
  MujocoWorld world(scene);
  world.ResetToKeyframe(scene->KeyframeOf("stand"));
  const mjData* d = world.data();
  const int torso = scene->torso_body;
  const Eigen::Vector3d p0(d->xpos + 3 * torso);
  for (int i = 0; i < 2000; ++i) ASSERT_TRUE(world.Step());
  const Eigen::Vector3d p1(d->xpos + 3 * torso);
  EXPECT_LT((p1 - p0).norm(), 0.005);
  double fsr_sum_N = 0.0;
  for (int f = 0; f < kNumFsrs; ++f) fsr_sum_N += d->sensordata[scene->fsr_adr[f]];
  double mass_kg = 0.0;
  const mjModel* m = scene->model.get();
  for (int b = scene->robot_first_body; b < m->nbody; ++b) mass_kg += m->body_mass[b];
  EXPECT_NEAR(fsr_sum_N, mass_kg * 9.81, 0.02 * mass_kg * 9.81);
}

// The contact of the left sole carrying the most force, in the ankle frame, once a push toward
// the front-left (API heading −45°) has tipped the robot 10° onto that corner.
Eigen::Vector3d PivotOfADiagonalTopple_A(FootShape shape) {
  auto scene = Scene(shape);
  EXPECT_TRUE(scene);
  if (!scene) return Eigen::Vector3d::Zero();
  MujocoWorld world(scene);
  world.ResetToKeyframe(scene->KeyframeOf("stand"));
  const mjModel* m = scene->model.get();
  const mjData* d = world.data();
  const int foot = scene->foot_body[0];
  const int torso = scene->torso_body;
  world.StartPush(torso, Eigen::Vector3d(10.0, 10.0, 0.0), Eigen::Vector3d(d->xipos + 3 * torso),
                  1.0);
  for (int i = 0; i < 3000; ++i) {
    EXPECT_TRUE(world.Step());
    const double tilt_rad = std::acos(std::clamp(d->xmat[9 * foot + 8], -1.0, 1.0));
    if (tilt_rad < 10.0 * M_PI / 180.0) continue;
    double best_N = 0.0;
    Eigen::Vector3d best_W = Eigen::Vector3d::Zero();
    for (int c = 0; c < d->ncon; ++c) {
      const mjContact& con = d->contact[c];
      if (m->geom_bodyid[con.geom1] != foot && m->geom_bodyid[con.geom2] != foot) continue;
      mjtNum wrench[6];
      mj_contactForce(m, d, c, wrench);
      if (wrench[0] > best_N) {
        best_N = wrench[0];
        best_W = Eigen::Vector3d(con.pos[0], con.pos[1], con.pos[2]);
      }
    }
    EXPECT_GT(best_N, 1.0);
    Eigen::Matrix3d R_W_A;
    for (int k = 0; k < 9; ++k) R_W_A(k / 3, k % 3) = d->xmat[9 * foot + k];
    return R_W_A.transpose() * (best_W - Eigen::Vector3d(d->xpos + 3 * foot));
  }
  ADD_FAILURE() << "the left sole never tipped 10°";
  return Eigen::Vector3d::Zero();
}

TEST(CurvedSole, ADiagonalToppleTurnsOnTheRoundedCornerNotTheBoxCorner) {
  // The left sole box's front-left corner in its ankle frame (models/nao/SOURCES.md).
  const Eigen::Vector2d corner_A(0.100, 0.050);
  const Eigen::Vector3d box = PivotOfADiagonalTopple_A(FootShape::kRectangular);
  const Eigen::Vector3d curved = PivotOfADiagonalTopple_A(FootShape::kCurved);
  EXPECT_LT((box.head<2>() - corner_A).norm(), 0.003) << box.transpose();
  // On the 30 mm toe arc about (0.070, 0.020): 30 mm from its centre, ≥ 5 mm inside the corner.
  EXPECT_NEAR((curved.head<2>() - Eigen::Vector2d(0.070, 0.020)).norm(), 0.030, 0.003)
      << curved.transpose();
  EXPECT_GT((curved.head<2>() - corner_A).norm(), 0.005) << curved.transpose();
}

// The profile reaches the simulation: nao_hardware draws (and stands on) the curved sole, and a
// profile change to ideal brings the box back.
TEST(CurvedSole, TheSimulationStandsOnTheProfilesSole) {
  auto alpha_of = [](const ModelDescription& model, const std::string& name) {
    for (const GeomInfo& g : model.geoms) {
      if (g.name == name) return g.rgba[3];
    }
    ADD_FAILURE() << "no geom " << name;
    return -1.0;
  };
  SimulationOptions options;
  options.model_dir = DefaultModelDir();
  options.profile = Profile::NaoHardware();
  std::string error;
  auto sim = Simulation::Create(options, &error);
  ASSERT_TRUE(sim) << error;
  ModelDescription model = sim->DescribeModel();
  EXPECT_EQ(alpha_of(model, "l_sole"), 0.0);
  EXPECT_EQ(alpha_of(model, "r_sole_curved_rr"), 1.0);
  ApiError api_error;
  ASSERT_TRUE(sim->SetProfile(Profile::Ideal(), &api_error)) << api_error.message;
  model = sim->DescribeModel();
  EXPECT_EQ(alpha_of(model, "l_sole"), 1.0);
  EXPECT_EQ(alpha_of(model, "r_sole_curved_rr"), 0.0);
}

}  // namespace
}  // namespace safefall
