#include "tests/plan/test_models.h"

#include <cstring>
#include <stdexcept>

namespace hbmpc::plan::testing {
namespace {

constexpr char kArmXml[] = R"(
<mujoco model="arm">
  <worldbody>
    <body name="upper">
      <joint name="shoulder" type="hinge" axis="0 1 0"/>
      <geom type="capsule" fromto="0 0 0 0.5 0 0" size="0.05"/>
      <body name="lower" pos="0.5 0 0">
        <joint name="elbow" type="hinge" axis="0 1 0"/>
        <geom type="capsule" fromto="0 0 0 0.5 0 0" size="0.04"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <position name="shoulder_servo" joint="shoulder" kp="50" ctrllimited="false"/>
    <position name="elbow_servo" joint="elbow" kp="30" ctrllimited="true" ctrlrange="-2 2"/>
    <general name="shoulder_integrator" joint="shoulder" dyntype="integrator" gainprm="1"
             ctrllimited="false"/>
  </actuator>
</mujoco>
)";

constexpr char kFloatingXml[] = R"(
<mujoco model="floating">
  <worldbody>
    <body name="torso" pos="0 0 1">
      <freejoint name="root"/>
      <geom type="box" size="0.1 0.1 0.1"/>
      <body name="arm" pos="0.1 0 0">
        <joint name="hinge" type="hinge" axis="0 0 1"/>
        <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.03"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="hinge_motor" joint="hinge"/>
  </actuator>
</mujoco>
)";

}  // namespace

ModelPtr LoadXmlString(const std::string& xml) {
  // mjVFS holds fixed-size tables of file names: too large for the stack.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "model.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0) {
    throw std::runtime_error("could not make a VFS file for the test model");
  }
  const int index = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  char error[1000] = "";
  ModelPtr model(mj_loadXML(name, vfs.get(), error, sizeof(error)));
  mj_deleteVFS(vfs.get());
  if (!model) throw std::runtime_error(std::string("test model does not compile: ") + error);
  return model;
}

ModelPtr ArmModel() { return LoadXmlString(kArmXml); }
ModelPtr FloatingModel() { return LoadXmlString(kFloatingXml); }

}  // namespace hbmpc::plan::testing
