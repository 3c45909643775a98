<!--
  Unitree H1 (no hands) as HumanoidBench's h1 tasks use it, written for MuJoCo 2.2.2 from the facts
  in shared/reference/h1.md and h1_facts.json. Meant to be <include>d by a scene under assets/scenes/,
  which supplies <option>, the floor, lights, cameras and the keyframe.

  Mass comes only from the explicit <inertial>s; every geom has mass 0. Collision uses primitives
  sized to the original meshes' link-frame bounds (h1.md section 2.3); the foot boxes are the sole
  plates, so a flat foot gives 4 floor contacts. The empty hand bodies of the original are left out
  (they carry nothing); the hand sites sit on the elbow links where the original puts them.
-->
<mujoco model="h1">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="h1">
      <joint damping="1" armature="0.1"/>
      <site size="0.001" group="4" rgba="0.5 0.5 0.5 0.3"/>
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" mass="0" density="0" rgba="0.15 0.15 0.15 1"/>
      </default>
      <default class="collision">
        <!-- contype/conaffinity stay 1/1: self-collision is on, as in the original. -->
        <geom group="3" mass="0" density="0" rgba="0.6 0.3 0.3 0.5"/>
      </default>
      <default class="hip">
        <general gaintype="fixed" gainprm="200" biastype="affine" biasprm="0 -200 -5"
                 forcerange="-200 200"/>
      </default>
      <default class="knee">
        <general gaintype="fixed" gainprm="300" biastype="affine" biasprm="0 -300 -6"
                 forcerange="-300 300"/>
      </default>
      <default class="ankle">
        <general gaintype="fixed" gainprm="40" biastype="affine" biasprm="0 -40 -2"
                 forcerange="-40 40"/>
      </default>
      <default class="torso">
        <general gaintype="fixed" gainprm="300" biastype="affine" biasprm="0 -300 -6"
                 forcerange="-200 200"/>
      </default>
      <default class="shoulder1">
        <general gaintype="fixed" gainprm="100" biastype="affine" biasprm="0 -100 -2"
                 forcerange="-40 40"/>
      </default>
      <default class="shoulder2">
        <general gaintype="fixed" gainprm="100" biastype="affine" biasprm="0 -100 -2"
                 forcerange="-18 18"/>
      </default>
      <default class="elbow">
        <general gaintype="fixed" gainprm="100" biastype="affine" biasprm="0 -100 -2"
                 forcerange="-18 18"/>
      </default>
    </default>
  </default>

  <worldbody>
    <!-- Straight legs touch down at pelvis z 1.0442; 1.05 keeps mj_resetData's pose off the floor. -->
    <body name="pelvis" pos="0 0 1.05" childclass="h1">
      <inertial pos="-0.0002 4e-05 -0.04522" quat="0.498303 0.499454 -0.500496 0.501741" mass="5.39"
                diaginertia="0.0490211 0.0445821 0.00824619"/>
      <freejoint name="free_base"/>
      <site name="com" size="0.01"/>
      <geom class="visual" type="box" size="0.065 0.15 0.045" pos="0 0 -0.0385"/>
      <geom class="collision" type="box" size="0.069 0.153 0.046" pos="0 0 -0.0385"/>

      <body name="left_hip_yaw_link" pos="0 0.0875 -0.1742">
        <inertial pos="-0.04923 0.0001 0.0072" quat="0.69699 0.219193 0.233287 0.641667" mass="2.244"
                  diaginertia="0.00304494 0.00296885 0.00189201"/>
        <joint name="left_hip_yaw" axis="0 0 1" range="-0.43 0.43"/>
        <geom class="visual" type="cylinder" size="0.058 0.033" pos="-0.067 0 0"
              quat="0.707123 0 0.70709 0"/>
        <geom class="collision" type="cylinder" size="0.06 0.035" pos="-0.067 0 0"
              quat="0.707123 0 0.70709 0"/>
        <body name="left_hip_roll_link" pos="0.039468 0 0">
          <inertial pos="-0.0058 -0.00319 -9e-05" quat="0.0438242 0.70721 -0.0729075 0.701867"
                    mass="2.232" diaginertia="0.00243264 0.00225325 0.00205492"/>
          <joint name="left_hip_roll" axis="1 0 0" range="-0.43 0.43"/>
          <geom class="visual" type="sphere" size="0.058" pos="-0.003 0 0"/>
          <geom class="collision" type="sphere" size="0.06" pos="-0.003 0 0"/>
          <body name="left_hip_pitch_link" pos="0 0.11536 0">
            <inertial pos="0.00746 -0.02346 -0.08193" quat="0.979828 0.0513522 -0.0169854 -0.192382"
                      mass="4.152" diaginertia="0.0829503 0.0821457 0.00510909"/>
            <joint name="left_hip_pitch" axis="0 1 0" range="-3.14 2.53"/>
            <geom class="visual" type="capsule" size="0.058" fromto="0 -0.032 0 0 -0.032 -0.386"/>
            <geom class="collision" type="capsule" size="0.06" fromto="0 -0.032 0 0 -0.032 -0.386"/>
            <body name="left_knee_link" pos="0 0 -0.4">
              <inertial pos="-0.00136 -0.00512 -0.1384" quat="0.626132 -0.034227 -0.0416277 0.777852"
                        mass="1.721" diaginertia="0.0125237 0.0123104 0.0019428"/>
              <joint name="left_knee" axis="0 1 0" range="-0.26 2.05"/>
              <geom class="visual" type="capsule" size="0.043" fromto="0 -0.006 0 0 -0.006 -0.37"/>
              <geom class="collision" type="capsule" size="0.045" fromto="0 -0.006 0 0 -0.006 -0.37"/>
              <body name="left_ankle_link" pos="0 0 -0.4">
                <inertial pos="0.048568 0 -0.045609" quat="0.489385 0.510394 0.510394 0.489385"
                          mass="0.552448" diaginertia="0.00362 0.00355701 0.000149987"/>
                <joint name="left_ankle" axis="0 1 0" range="-0.87 0.52"/>
                <site name="left_foot" pos="0 0 -0.05"/>
                <geom class="visual" type="box" size="0.15 0.015 0.0055" pos="0.05 0 -0.0645"/>
                <geom class="visual" type="capsule" size="0.02" fromto="0 0 0 0.05 0 -0.059"/>
                <geom name="left_foot_sole" class="collision" type="box" size="0.15 0.015 0.0055"
                      pos="0.05 0 -0.0645"/>
              </body>
            </body>
          </body>
        </body>
      </body>

      <body name="right_hip_yaw_link" pos="0 -0.0875 -0.1742">
        <inertial pos="-0.04923 -0.0001 0.0072" quat="0.641667 0.233287 0.219193 0.69699"
                  mass="2.244" diaginertia="0.00304494 0.00296885 0.00189201"/>
        <joint name="right_hip_yaw" axis="0 0 1" range="-0.43 0.43"/>
        <geom class="visual" type="cylinder" size="0.058 0.033" pos="-0.067 0 0"
              quat="0.707123 0 0.70709 0"/>
        <geom class="collision" type="cylinder" size="0.06 0.035" pos="-0.067 0 0"
              quat="0.707123 0 0.70709 0"/>
        <body name="right_hip_roll_link" pos="0.039468 0 0">
          <inertial pos="-0.0058 0.00319 -9e-05" quat="-0.0438242 0.70721 0.0729075 0.701867"
                    mass="2.232" diaginertia="0.00243264 0.00225325 0.00205492"/>
          <joint name="right_hip_roll" axis="1 0 0" range="-0.43 0.43"/>
          <geom class="visual" type="sphere" size="0.058" pos="-0.003 0 0"/>
          <geom class="collision" type="sphere" size="0.06" pos="-0.003 0 0"/>
          <body name="right_hip_pitch_link" pos="0 -0.11536 0">
            <inertial pos="0.00746 0.02346 -0.08193" quat="0.979828 -0.0513522 -0.0169854 0.192382"
                      mass="4.152" diaginertia="0.0829503 0.0821457 0.00510909"/>
            <joint name="right_hip_pitch" axis="0 1 0" range="-3.14 2.53"/>
            <geom class="visual" type="capsule" size="0.058" fromto="0 0.032 0 0 0.032 -0.386"/>
            <geom class="collision" type="capsule" size="0.06" fromto="0 0.032 0 0 0.032 -0.386"/>
            <body name="right_knee_link" pos="0 0 -0.4">
              <inertial pos="-0.00136 0.00512 -0.1384" quat="0.777852 -0.0416277 -0.034227 0.626132"
                        mass="1.721" diaginertia="0.0125237 0.0123104 0.0019428"/>
              <joint name="right_knee" axis="0 1 0" range="-0.26 2.05"/>
              <geom class="visual" type="capsule" size="0.043" fromto="0 0.006 0 0 0.006 -0.37"/>
              <geom class="collision" type="capsule" size="0.045" fromto="0 0.006 0 0 0.006 -0.37"/>
              <body name="right_ankle_link" pos="0 0 -0.4">
                <inertial pos="0.048568 0 -0.045609" quat="0.489385 0.510394 0.510394 0.489385"
                          mass="0.552448" diaginertia="0.00362 0.00355701 0.000149987"/>
                <joint name="right_ankle" axis="0 1 0" range="-0.87 0.52"/>
                <site name="right_foot" pos="0 0 -0.05"/>
                <geom class="visual" type="box" size="0.15 0.015 0.0055" pos="0.05 0 -0.0645"/>
                <geom class="visual" type="capsule" size="0.02" fromto="0 0 0 0.05 0 -0.059"/>
                <geom name="right_foot_sole" class="collision" type="box" size="0.15 0.015 0.0055"
                      pos="0.05 0 -0.0645"/>
              </body>
            </body>
          </body>
        </body>
      </body>

      <body name="torso_link">
        <inertial pos="0.000489 0.002797 0.20484" quat="0.999989 -0.00130808 -0.00282289 -0.00349105"
                  mass="17.789" diaginertia="0.487315 0.409628 0.127837"/>
        <joint name="torso" axis="0 0 1" range="-2.35 2.35"/>
        <site name="left_eye" pos="0.1 0.03 0.65" size="0.01"/>
        <site name="right_eye" pos="0.1 -0.03 0.65" size="0.01"/>
        <site name="head" pos="0 0 0.7" size="0.01"/>
        <site name="imu" pos="-0.04452 -0.01891 0.27756" size="0.01"/>
        <geom class="visual" type="box" size="0.07 0.1 0.25" pos="0 0 0.25"/>
        <geom class="visual" type="capsule" size="0.058" fromto="0 -0.112 0.42 0 0.112 0.42"/>
        <geom class="visual" type="sphere" size="0.078" pos="0.045 0 0.67"/>
        <geom class="collision" type="box" size="0.073 0.105 0.25" pos="0 0 0.25"/>
        <geom class="collision" type="capsule" size="0.06" fromto="0 -0.112 0.42 0 0.112 0.42"/>
        <geom class="collision" type="sphere" size="0.08" pos="0.045 0 0.67"/>

        <body name="left_shoulder_pitch_link" pos="0.0055 0.15535 0.42999"
              quat="0.976296 0.216438 0 0">
          <inertial pos="0.005045 0.053657 -0.015715" quat="0.814858 0.579236 -0.0201072 -0.00936488"
                    mass="1.033" diaginertia="0.00129936 0.000987113 0.000858198"/>
          <joint name="left_shoulder_pitch" axis="0 1 0" range="-2.87 2.87"/>
          <!-- No collision geom: this link can only touch its parent and its child. -->
          <geom class="visual" type="sphere" size="0.043" pos="0 0.05 0"/>
          <body name="left_shoulder_roll_link" pos="-0.0055 0.0565 -0.0165"
                quat="0.976296 -0.216438 0 0">
            <inertial pos="0.000679 0.00115 -0.094076" quat="0.732491 0.00917179 0.0766656 0.676384"
                      mass="0.793" diaginertia="0.00170388 0.00158256 0.00100336"/>
            <joint name="left_shoulder_roll" axis="1 0 0" range="-0.34 3.11"/>
            <geom class="visual" type="capsule" size="0.043" fromto="0 0 -0.01 0 0 -0.095"/>
            <geom class="collision" type="capsule" size="0.045" fromto="0 0 -0.01 0 0 -0.095"/>
            <body name="left_shoulder_yaw_link" pos="0 0 -0.1343">
              <inertial pos="0.01365 0.002767 -0.16266" quat="0.703042 -0.0331229 -0.0473362 0.708798"
                        mass="0.839" diaginertia="0.00408038 0.00370367 0.000622687"/>
              <joint name="left_shoulder_yaw" axis="0 0 1" range="-1.3 4.45"/>
              <geom class="visual" type="capsule" size="0.033" fromto="0.015 0 -0.035 0.015 0 -0.21"/>
              <geom class="collision" type="capsule" size="0.035"
                    fromto="0.015 0 -0.035 0.015 0 -0.21"/>
              <body name="left_elbow_link" pos="0.0185 0 -0.198">
                <inertial pos="0.15908 -0.000144 -0.015776" quat="0.0765232 0.720327 0.0853116 0.684102"
                          mass="0.669" diaginertia="0.00601829 0.00600579 0.000408305"/>
                <joint name="left_elbow" axis="0 1 0" range="-1.25 2.61"/>
                <site name="left_hand" pos="0.31 0 -0.01" size="0.01"/>
                <geom class="visual" type="capsule" size="0.036" fromto="0 0 -0.008 0.278 0 -0.008"/>
                <geom class="collision" type="capsule" size="0.038"
                      fromto="0 0 -0.008 0.278 0 -0.008"/>
              </body>
            </body>
          </body>
        </body>

        <body name="right_shoulder_pitch_link" pos="0.0055 -0.15535 0.42999"
              quat="0.976296 -0.216438 0 0">
          <inertial pos="0.005045 -0.053657 -0.015715" quat="0.579236 0.814858 0.00936488 0.0201072"
                    mass="1.033" diaginertia="0.00129936 0.000987113 0.000858198"/>
          <joint name="right_shoulder_pitch" axis="0 1 0" range="-2.87 2.87"/>
          <geom class="visual" type="sphere" size="0.043" pos="0 -0.05 0"/>
          <body name="right_shoulder_roll_link" pos="-0.0055 -0.0565 -0.0165"
                quat="0.976296 0.216438 0 0">
            <inertial pos="0.000679 -0.00115 -0.094076" quat="0.676384 0.0766656 0.00917179 0.732491"
                      mass="0.793" diaginertia="0.00170388 0.00158256 0.00100336"/>
            <joint name="right_shoulder_roll" axis="1 0 0" range="-3.11 0.34"/>
            <geom class="visual" type="capsule" size="0.043" fromto="0 0 -0.01 0 0 -0.095"/>
            <geom class="collision" type="capsule" size="0.045" fromto="0 0 -0.01 0 0 -0.095"/>
            <body name="right_shoulder_yaw_link" pos="0 0 -0.1343">
              <inertial pos="0.01365 -0.002767 -0.16266" quat="0.708798 -0.0473362 -0.0331229 0.703042"
                        mass="0.839" diaginertia="0.00408038 0.00370367 0.000622687"/>
              <joint name="right_shoulder_yaw" axis="0 0 1" range="-4.45 1.3"/>
              <geom class="visual" type="capsule" size="0.033" fromto="0.015 0 -0.035 0.015 0 -0.21"/>
              <geom class="collision" type="capsule" size="0.035"
                    fromto="0.015 0 -0.035 0.015 0 -0.21"/>
              <body name="right_elbow_link" pos="0.0185 0 -0.198">
                <inertial pos="0.15908 0.000144 -0.015776"
                          quat="-0.0765232 0.720327 -0.0853116 0.684102" mass="0.669"
                          diaginertia="0.00601829 0.00600579 0.000408305"/>
                <joint name="right_elbow" axis="0 1 0" range="-1.25 2.61"/>
                <site name="right_hand" pos="0.31 0 -0.01" size="0.01"/>
                <geom class="visual" type="capsule" size="0.036" fromto="0 0 -0.008 0.278 0 -0.008"/>
                <geom class="collision" type="capsule" size="0.038"
                      fromto="0 0 -0.008 0.278 0 -0.008"/>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    <!-- The shoulder_roll capsule sits inside the torso's shoulder yoke. -->
    <exclude body1="torso_link" body2="left_shoulder_roll_link"/>
    <exclude body1="torso_link" body2="right_shoulder_roll_link"/>
  </contact>

  <!-- HumanoidBench order; each ctrlrange equals its joint's range. -->
  <actuator>
    <general name="left_hip_yaw" joint="left_hip_yaw" class="hip" ctrlrange="-0.43 0.43"/>
    <general name="left_hip_roll" joint="left_hip_roll" class="hip" ctrlrange="-0.43 0.43"/>
    <general name="left_hip_pitch" joint="left_hip_pitch" class="hip" ctrlrange="-3.14 2.53"/>
    <general name="left_knee" joint="left_knee" class="knee" ctrlrange="-0.26 2.05"/>
    <general name="left_ankle" joint="left_ankle" class="ankle" ctrlrange="-0.87 0.52"/>
    <general name="right_hip_yaw" joint="right_hip_yaw" class="hip" ctrlrange="-0.43 0.43"/>
    <general name="right_hip_roll" joint="right_hip_roll" class="hip" ctrlrange="-0.43 0.43"/>
    <general name="right_hip_pitch" joint="right_hip_pitch" class="hip" ctrlrange="-3.14 2.53"/>
    <general name="right_knee" joint="right_knee" class="knee" ctrlrange="-0.26 2.05"/>
    <general name="right_ankle" joint="right_ankle" class="ankle" ctrlrange="-0.87 0.52"/>
    <general name="torso" joint="torso" class="torso" ctrlrange="-2.35 2.35"/>
    <general name="left_shoulder_pitch" joint="left_shoulder_pitch" class="shoulder1"
             ctrlrange="-2.87 2.87"/>
    <general name="left_shoulder_roll" joint="left_shoulder_roll" class="shoulder1"
             ctrlrange="-0.34 3.11"/>
    <general name="left_shoulder_yaw" joint="left_shoulder_yaw" class="shoulder2"
             ctrlrange="-1.3 4.45"/>
    <general name="left_elbow" joint="left_elbow" class="elbow" ctrlrange="-1.25 2.61"/>
    <general name="right_shoulder_pitch" joint="right_shoulder_pitch" class="shoulder1"
             ctrlrange="-2.87 2.87"/>
    <general name="right_shoulder_roll" joint="right_shoulder_roll" class="shoulder1"
             ctrlrange="-3.11 0.34"/>
    <general name="right_shoulder_yaw" joint="right_shoulder_yaw" class="shoulder2"
             ctrlrange="-4.45 1.3"/>
    <general name="right_elbow" joint="right_elbow" class="elbow" ctrlrange="-1.25 2.61"/>
  </actuator>

  <!--
    Other code reads these by name; the order is part of the contract. Orientation and body-position
    sensors use objtype="xbody" (the body frame, d->xmat/xpos): objtype="body" would read the
    inertial frame (ximat/xipos), and the reward's torso_upright is R[2,2] of the body frame.
  -->
  <sensor>
    <framepos name="head_pos" objtype="site" objname="head"/>
    <framezaxis name="torso_zaxis" objtype="xbody" objname="torso_link"/>
    <subtreelinvel name="pelvis_subtreelinvel" body="pelvis"/>
    <actuatorfrc name="left_hip_yaw_force" actuator="left_hip_yaw"/>
    <actuatorfrc name="left_hip_roll_force" actuator="left_hip_roll"/>
    <actuatorfrc name="left_hip_pitch_force" actuator="left_hip_pitch"/>
    <actuatorfrc name="left_knee_force" actuator="left_knee"/>
    <actuatorfrc name="left_ankle_force" actuator="left_ankle"/>
    <actuatorfrc name="right_hip_yaw_force" actuator="right_hip_yaw"/>
    <actuatorfrc name="right_hip_roll_force" actuator="right_hip_roll"/>
    <actuatorfrc name="right_hip_pitch_force" actuator="right_hip_pitch"/>
    <actuatorfrc name="right_knee_force" actuator="right_knee"/>
    <actuatorfrc name="right_ankle_force" actuator="right_ankle"/>
    <actuatorfrc name="torso_force" actuator="torso"/>
    <actuatorfrc name="left_shoulder_pitch_force" actuator="left_shoulder_pitch"/>
    <actuatorfrc name="left_shoulder_roll_force" actuator="left_shoulder_roll"/>
    <actuatorfrc name="left_shoulder_yaw_force" actuator="left_shoulder_yaw"/>
    <actuatorfrc name="left_elbow_force" actuator="left_elbow"/>
    <actuatorfrc name="right_shoulder_pitch_force" actuator="right_shoulder_pitch"/>
    <actuatorfrc name="right_shoulder_roll_force" actuator="right_shoulder_roll"/>
    <actuatorfrc name="right_shoulder_yaw_force" actuator="right_shoulder_yaw"/>
    <actuatorfrc name="right_elbow_force" actuator="right_elbow"/>
    <framepos name="left_hand_pos" objtype="site" objname="left_hand"/>
    <framepos name="right_hand_pos" objtype="site" objname="right_hand"/>
    <framepos name="left_foot_pos" objtype="site" objname="left_foot"/>
    <framepos name="right_foot_pos" objtype="site" objname="right_foot"/>
    <framepos name="pelvis_pos" objtype="xbody" objname="pelvis"/>
    <subtreecom name="torso_subtreecom" body="torso_link"/>
    <subtreelinvel name="torso_subtreelinvel" body="torso_link"/>
    <framezaxis name="pelvis_zaxis" objtype="xbody" objname="pelvis"/>
    <framezaxis name="left_foot_zaxis" objtype="site" objname="left_foot"/>
    <framezaxis name="right_foot_zaxis" objtype="site" objname="right_foot"/>
    <framexaxis name="torso_xaxis" objtype="xbody" objname="torso_link"/>
    <framexaxis name="pelvis_xaxis" objtype="xbody" objname="pelvis"/>
    <framexaxis name="left_foot_xaxis" objtype="site" objname="left_foot"/>
    <framexaxis name="right_foot_xaxis" objtype="site" objname="right_foot"/>
    <framelinvel name="left_foot_linvel" objtype="site" objname="left_foot"/>
    <framelinvel name="right_foot_linvel" objtype="site" objname="right_foot"/>
    <force name="left_foot_force" site="left_foot"/>
    <force name="right_foot_force" site="right_foot"/>
  </sensor>
</mujoco>
