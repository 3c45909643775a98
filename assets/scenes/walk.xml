<!-- HumanoidBench h1-walk: the H1 on a flat floor. -->
<mujoco model="h1_walk">
  <include file="../h1/h1.xml"/>

  <!-- 2.2.2's Euler already integrates joint damping implicitly (no eulerdamp flag needed). -->
  <option timestep="0.002" iterations="100" solver="Newton" integrator="Euler"/>

  <visual>
    <global offwidth="1280" offheight="720"/>
  </visual>

  <asset>
    <texture name="grid" type="2d" builtin="checker" width="512" height="512" rgb1="0.2 0.3 0.4"
             rgb2="0.3 0.4 0.5"/>
    <material name="grid" texture="grid" texrepeat="1 1" texuniform="true" reflectance="0.1"/>
  </asset>

  <worldbody>
    <light name="sun" pos="0 0 4" dir="0 0 -1" directional="true" diffuse="0.7 0.7 0.7"/>
    <geom name="floor" type="plane" size="0 0 0.05" material="grid"/>
    <!-- A world camera in trackcom mode follows the whole model's CoM, here the robot's. -->
    <camera name="track" mode="trackcom" pos="0 -3.5 1.2" xyaxes="1 0 0 0 0.3 1"/>
  </worldbody>

  <keyframe>
    <!-- HumanoidBench qpos0; ctrl holds the same pose. -->
    <key name="home"
         qpos="0 0 0.98 1 0 0 0  0 0 -0.4 0.8 -0.4  0 0 -0.4 0.8 -0.4  0  0 0 0 0  0 0 0 0"
         ctrl="0 0 -0.4 0.8 -0.4  0 0 -0.4 0.8 -0.4  0  0 0 0 0  0 0 0 0"/>
  </keyframe>
</mujoco>
