#include "server/sim/scene_model.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include "controller/solver/robot_model.h"

namespace safefall {
namespace {

namespace fs = std::filesystem;

bool ReadFile(const fs::path& path, std::string* out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream s;
  s << in.rdbuf();
  *out = s.str();
  return true;
}

// Makes the soles of `shape` the feet's collision geoms (the robot's contype 2 / conaffinity 1,
// drawn) and turns the other set off (no contact, alpha 0: the viewer skips it).
bool SelectSoles(mjModel* m, FootShape shape, std::string* error) {
  static constexpr const char* kBoxes[] = {"l_sole", "r_sole"};
  static constexpr const char* kCorners[] = {"fl", "fr", "rl", "rr"};
  const bool curved = shape == FootShape::kCurved;
  auto set = [m](int g, bool on) {
    m->geom_contype[g] = on ? 2 : 0;
    m->geom_conaffinity[g] = on ? 1 : 0;
    m->geom_rgba[4 * g + 3] = on ? 1.0f : 0.0f;
  };
  for (const char* box : kBoxes) {
    const int g = mj_name2id(m, mjOBJ_GEOM, box);
    if (g < 0) {
      *error = std::string("nao.xml has no sole geom '") + box + "'";
      return false;
    }
    set(g, !curved);
    for (const char* corner : kCorners) {
      const std::string name = std::string(box) + "_curved_" + corner;
      const int c = mj_name2id(m, mjOBJ_GEOM, name.c_str());
      if (c < 0) {
        *error = "nao.xml has no curved sole geom '" + name + "'";
        return false;
      }
      set(c, curved);
    }
  }
  return true;
}

// One static cylinder per object, standing on the floor. Names are generated (obj0, obj1, …) so
// that user-supplied names never reach the XML.
std::string ObjectGeomsXml(const std::vector<ObjectSpec>& objects) {
  std::ostringstream xml;
  xml.precision(17);
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const ObjectSpec& o = objects[i];
    xml << "    <geom name=\"safefall_obj" << i << "\" type=\"cylinder\" size=\"" << o.radius_m
        << ' ' << 0.5 * o.height_m << "\" pos=\"" << o.x_m << ' ' << o.y_m << ' '
        << 0.5 * o.height_m << "\" rgba=\"0.2 0.75 0.3 1\" friction=\"0.8 0.005 0.0001\"/>\n";
  }
  return xml.str();
}

int Id(const mjModel* m, int type, const std::string& name, std::string* missing) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0 && missing->empty()) *missing = name;
  return id;
}

std::shared_ptr<const SceneModel> Resolve(std::shared_ptr<const mjModel> model,
                                          const std::vector<ObjectSpec>& objects,
                                          std::string* error) {
  auto scene = std::make_shared<SceneModel>();
  const mjModel* m = model.get();
  std::string missing;
  scene->objects = objects;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    scene->object_geom.push_back(Id(m, mjOBJ_GEOM, "safefall_obj" + std::to_string(i), &missing));
  }
  scene->floor_geom = Id(m, mjOBJ_GEOM, "floor", &missing);
  // The robot's body names are the solver's (RobotModelConfig), stated once.
  const RobotModelConfig names;
  scene->torso_body = Id(m, mjOBJ_BODY, names.torso_body, &missing);
  scene->rod_body = Id(m, mjOBJ_BODY, "push_rod", &missing);
  scene->rod_mocap = scene->rod_body >= 0 ? m->body_mocapid[scene->rod_body] : -1;
  if (scene->rod_body >= 0 && scene->rod_mocap < 0 && missing.empty()) missing = "push_rod (mocap)";
  scene->foot_body = {Id(m, mjOBJ_BODY, names.foot_bodies[Index(Side::kLeft)], &missing),
                      Id(m, mjOBJ_BODY, names.foot_bodies[Index(Side::kRight)], &missing)};
  for (int j = 0; j < kNumJoints; ++j) {
    const std::string name(kJointNames[j]);
    const int jid = Id(m, mjOBJ_JOINT, name, &missing);
    scene->joint_qpos[j] = jid >= 0 ? m->jnt_qposadr[jid] : -1;
    scene->joint_dof[j] = jid >= 0 ? m->jnt_dofadr[jid] : -1;
    scene->actuator[j] = j == kRHipYawPitch ? -1 : Id(m, mjOBJ_ACTUATOR, name, &missing);
  }
  for (int f = 0; f < kNumFsrs; ++f) {
    const int sid = Id(m, mjOBJ_SENSOR, std::string(kFsrNames[f]), &missing);
    scene->fsr_adr[f] = sid >= 0 ? m->sensor_adr[sid] : -1;
  }
  const int accel = Id(m, mjOBJ_SENSOR, "imu_accel", &missing);
  const int gyro = Id(m, mjOBJ_SENSOR, "imu_gyro", &missing);
  scene->accel_adr = accel >= 0 ? m->sensor_adr[accel] : -1;
  scene->gyro_adr = gyro >= 0 ? m->sensor_adr[gyro] : -1;
  scene->key_stand = Id(m, mjOBJ_KEY, std::string(kPoseNames[0]), &missing);
  scene->key_single_left = Id(m, mjOBJ_KEY, std::string(kPoseNames[1]), &missing);
  scene->key_single_right = Id(m, mjOBJ_KEY, std::string(kPoseNames[2]), &missing);
  if (!missing.empty()) {
    *error = "model is missing the element named '" + missing + "'";
    return nullptr;
  }
  scene->robot_first_body = scene->torso_body;
  scene->model = std::move(model);
  return scene;
}

}  // namespace

int SceneModel::KeyframeOf(const std::string& pose) const {
  if (pose == kPoseNames[0]) return key_stand;
  if (pose == kPoseNames[1]) return key_single_left;
  if (pose == kPoseNames[2]) return key_single_right;
  return -1;
}

int SceneModel::ObjectOfGeom(int geom) const {
  for (std::size_t i = 0; i < object_geom.size(); ++i) {
    if (object_geom[i] == geom) return static_cast<int>(i);
  }
  return -1;
}

std::shared_ptr<const SceneModel> LoadSceneModel(const std::string& model_dir,
                                                 const std::vector<ObjectSpec>& objects,
                                                 std::string* error, FootShape foot_shape) {
  const fs::path dir(model_dir);
  std::string scene_xml, robot_xml;
  if (!ReadFile(dir / "scene.xml", &scene_xml)) {
    *error = "cannot read " + (dir / "scene.xml").string();
    return nullptr;
  }
  if (!ReadFile(dir / "nao.xml", &robot_xml)) {
    *error = "cannot read " + (dir / "nao.xml").string();
    return nullptr;
  }
  const std::size_t end = scene_xml.rfind("</worldbody>");
  if (end == std::string::npos) {
    *error = "scene.xml has no <worldbody>";
    return nullptr;
  }
  scene_xml.insert(end, ObjectGeomsXml(objects));

  // The same object set yields the same model: cache by the generated text.
  // The lock is held through the load: concurrent workers asking for the same scene wait for
  // the first one's model instead of compiling (and racing on the temporary files) themselves.
  static std::mutex cache_mutex;
  static std::map<std::string, std::weak_ptr<const mjModel>> cache;
  const std::string key = model_dir + '\n' +
                          std::string(kFootShapeNames[static_cast<int>(foot_shape)]) + '\n' +
                          scene_xml;
  std::lock_guard<std::mutex> lock(cache_mutex);
  if (auto it = cache.find(key); it != cache.end()) {
    if (auto model = it->second.lock()) return Resolve(std::move(model), objects, error);
  }

  // MuJoCo resolves <include> relative to the file it loads, so the generated scene goes to a
  // private temporary directory next to a copy of the robot.
  std::error_code ec;
  const fs::path tmp =
      fs::temp_directory_path(ec) / ("safefall-" + std::to_string(::getpid()) + "-" +
                                     std::to_string(std::hash<std::string>{}(key)));
  fs::create_directories(tmp, ec);
  {
    std::ofstream(tmp / "scene.xml", std::ios::binary) << scene_xml;
    std::ofstream(tmp / "nao.xml", std::ios::binary) << robot_xml;
  }
  char err[1024] = "";
  mjModel* raw = mj_loadXML((tmp / "scene.xml").c_str(), nullptr, err, sizeof(err));
  fs::remove_all(tmp, ec);
  if (!raw) {
    *error = std::string("MuJoCo could not load the model: ") + err;
    return nullptr;
  }
  std::string sole_error;
  if (!SelectSoles(raw, foot_shape, &sole_error)) {
    mj_deleteModel(raw);
    *error = sole_error;
    return nullptr;
  }
  std::shared_ptr<const mjModel> model(
      raw, [](const mjModel* p) { mj_deleteModel(const_cast<mjModel*>(p)); });
  for (auto it = cache.begin(); it != cache.end();) {
    it = it->second.expired() ? cache.erase(it) : std::next(it);
  }
  cache[key] = model;
  return Resolve(std::move(model), objects, error);
}

ModelDescription DescribeScene(const SceneModel& scene) {
  const mjModel* m = scene.model.get();
  ModelDescription info;
  auto name_of = [m](int type, int id) {
    const char* n = mj_id2name(m, type, id);
    return std::string(n ? n : "");
  };
  for (int b = 0; b < m->nbody; ++b) {
    info.bodies.push_back(
        {b == 0 ? "world" : name_of(mjOBJ_BODY, b),
         b == 0 ? ""
                : (m->body_parentid[b] == 0 ? "world" : name_of(mjOBJ_BODY, m->body_parentid[b]))});
  }
  static constexpr const char* kTypes[] = {"plane",     "hfield",   "sphere", "capsule",
                                           "ellipsoid", "cylinder", "box",    "mesh"};
  for (int g = 0; g < m->ngeom; ++g) {
    const int type = m->geom_type[g];
    if (type < 0 || type > 7 || type == mjGEOM_HFIELD || type == mjGEOM_MESH) continue;
    GeomInfo gi;
    const int obj = scene.ObjectOfGeom(g);
    gi.name = obj >= 0 ? "object:" + scene.objects[obj].name : name_of(mjOBJ_GEOM, g);
    gi.body = m->geom_bodyid[g] == 0 ? "world" : name_of(mjOBJ_BODY, m->geom_bodyid[g]);
    gi.type = kTypes[type];
    gi.size.assign(m->geom_size + 3 * g, m->geom_size + 3 * g + 3);
    gi.pos = Eigen::Vector3d(m->geom_pos + 3 * g);
    gi.quat_wxyz = Eigen::Vector4d(m->geom_quat + 4 * g);
    gi.rgba = Eigen::Vector4f(m->geom_rgba + 4 * g).cast<double>();
    info.geoms.push_back(std::move(gi));
  }
  for (int j = 0; j < kNumJoints; ++j) {
    const int jid = mj_name2id(m, mjOBJ_JOINT, std::string(kJointNames[j]).c_str());
    info.joints.push_back(
        {std::string(kJointNames[j]), m->jnt_range[2 * jid], m->jnt_range[2 * jid + 1]});
  }
  return info;
}

}  // namespace safefall
