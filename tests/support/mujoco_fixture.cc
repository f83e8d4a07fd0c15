#include "support/mujoco_fixture.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include "server/common/build_paths.h"

namespace safefall::testing {
namespace {

constexpr int kErrorSize = 1024;

void FailOnWarning(const char* message) { ADD_FAILURE() << "MuJoCo warning: " << message; }

MjModelPtr CheckLoaded(mjModel* model, const char* error, const std::string& what) {
  if (model == nullptr) {
    ADD_FAILURE() << "mj_loadXML(" << what << ") failed: " << error;
    throw std::runtime_error("mj_loadXML failed: " + std::string(error));
  }
  if (error[0] != '\0') {
    ADD_FAILURE() << "mj_loadXML(" << what << ") warned: " << error;
  }
  return MjModelPtr(model);
}

}  // namespace

std::string NaoScenePath() { return std::string(DefaultModelDir()) + "/scene.xml"; }

MjModelPtr LoadModelOrDie(const std::string& path) {
  std::array<char, kErrorSize> error{};
  mjModel* model = mj_loadXML(path.c_str(), nullptr, error.data(), kErrorSize);
  return CheckLoaded(model, error.data(), path);
}

MjModelPtr LoadModelFromStringOrDie(std::string_view xml) {
  constexpr const char* kFileName = "inline_model.xml";
  auto vfs_owner = std::make_unique<mjVFS>();  // ~2 MB: keep it off the stack
  mjVFS& vfs = *vfs_owner;
  mj_defaultVFS(&vfs);
  if (mj_makeEmptyFileVFS(&vfs, kFileName, static_cast<int>(xml.size())) != 0) {
    ADD_FAILURE() << "mj_makeEmptyFileVFS failed";
    throw std::runtime_error("mj_makeEmptyFileVFS failed");
  }
  const int index = mj_findFileVFS(&vfs, kFileName);
  std::copy(xml.begin(), xml.end(), static_cast<char*>(vfs.filedata[index]));
  std::array<char, kErrorSize> error{};
  mjModel* model = mj_loadXML(kFileName, &vfs, error.data(), kErrorSize);
  mj_deleteVFS(&vfs);
  return CheckLoaded(model, error.data(), "<inline string>");
}

MjDataPtr MakeDataOrDie(const mjModel* model) {
  mjData* data = mj_makeData(model);
  if (data == nullptr) {
    ADD_FAILURE() << "mj_makeData failed";
    throw std::runtime_error("mj_makeData failed");
  }
  return MjDataPtr(data);
}

void ExpectNoWarnings(const mjData* data) {
  static constexpr std::array<const char*, mjNWARNING> kNames = {
      "mjWARN_INERTIA", "mjWARN_CONTACTFULL", "mjWARN_CNSTRFULL", "mjWARN_VGEOMFULL",
      "mjWARN_BADQPOS", "mjWARN_BADQVEL",     "mjWARN_BADQACC",   "mjWARN_BADCTRL"};
  for (int i = 0; i < mjNWARNING; ++i) {
    EXPECT_EQ(data->warning[i].number, 0) << kNames[static_cast<std::size_t>(i)] << " (first info "
                                          << data->warning[i].lastinfo << ")";
  }
}

MujocoTest::MujocoTest() : previous_handler_(mju_user_warning) { mju_user_warning = FailOnWarning; }

MujocoTest::~MujocoTest() { mju_user_warning = previous_handler_; }

}  // namespace safefall::testing
