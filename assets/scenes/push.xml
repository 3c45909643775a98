<!-- HumanoidBench h1-push: the H1 in front of a table with a box to push to a mocap goal marker. -->
<mujoco model="h1_push">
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
    <!-- The scene is static apart from the robot and the box, so a fixed side view suffices. -->
    <camera name="track" pos="0.5 -3.2 1.6" xyaxes="1 0 0 0 0.35 1" mode="targetbodycom"
            target="torso_link"/>

    <!-- Top surface at z 0.9, x in [0.4, 1.4], y in [-1, 1]. Static, so the mass its geoms get from
         the default density (about 232 kg) has no effect on the dynamics. -->
    <body name="table" pos="0.9 0 0.45">
      <geom name="table_top" type="box" size="0.5 1 0.05" pos="0 0 0.4" rgba="0.55 0.4 0.3 1"/>
      <geom name="table_leg_fl" type="box" size="0.05 0.05 0.4" pos="0.4 0.85 -0.05"
            rgba="0.55 0.4 0.3 1"/>
      <geom name="table_leg_fr" type="box" size="0.05 0.05 0.4" pos="0.4 -0.85 -0.05"
            rgba="0.55 0.4 0.3 1"/>
      <geom name="table_leg_bl" type="box" size="0.05 0.05 0.4" pos="-0.4 0.85 -0.05"
            rgba="0.55 0.4 0.3 1"/>
      <geom name="table_leg_br" type="box" size="0.05 0.05 0.4" pos="-0.4 -0.85 -0.05"
            rgba="0.55 0.4 0.3 1"/>
    </body>

    <body name="box" pos="0.7 0 1">
      <freejoint name="box_free"/>
      <inertial pos="0 0 0" mass="0.3" diaginertia="0.001 0.001 0.001"/>
      <geom name="box_geom" type="box" size="0.1 0.1 0.1" mass="0" rgba="0.8 0.2 0.2 1"/>
    </body>

    <!-- Goal marker; tasks move it with mocap_pos at each reset. -->
    <body name="target" mocap="true" pos="0.85 0 1">
      <geom name="target_marker" type="sphere" size="0.05" contype="0" conaffinity="0" mass="0"
            rgba="0.2 0.8 0.2 0.5"/>
    </body>
  </worldbody>

  <sensor>
    <framepos name="box_pos" objtype="xbody" objname="box"/>
  </sensor>

  <keyframe>
    <!-- HumanoidBench qpos0 with the box appended; ctrl holds the robot's pose. -->
    <key name="home"
         qpos="0 0 0.98 1 0 0 0  0 0 -0.4 0.8 -0.4  0 0 -0.4 0.8 -0.4  0  0 0 0 0  0 0 0 0
               0.7 0 1 1 0 0 0"
         ctrl="0 0 -0.4 0.8 -0.4  0 0 -0.4 0.8 -0.4  0  0 0 0 0  0 0 0 0"
         mpos="0.85 0 1"/>
  </keyframe>
</mujoco>
