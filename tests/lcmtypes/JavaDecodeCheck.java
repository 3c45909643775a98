// Proves the types jar reads what the C++ side writes: for every type, the fingerprint in the C++
// encoding equals the Java class's LCM_FINGERPRINT, the Java decode yields the known field values
// (compared field by field), and Java encodes the same message to the very same bytes.
//   java -cp lcm.jar:hbmpc_msgs.jar:<classes> JavaDecodeCheck DIR   (DIR from lcmtypes_java_fixture)
// The known values mirror tests/lcmtypes/known_messages.cc.

import hbmpc_msgs.*;
import java.io.ByteArrayOutputStream;
import java.io.DataOutputStream;
import java.io.IOException;
import java.lang.reflect.Field;
import java.lang.reflect.Modifier;
import java.nio.file.Files;
import java.nio.file.Path;
import java.util.Arrays;
import java.util.HashMap;
import java.util.LinkedHashMap;
import java.util.List;
import java.util.Map;
import java.util.Objects;
import lcm.lcm.LCMEncodable;

public final class JavaDecodeCheck {
  private static final long MODEL_FINGERPRINT = 0x0123456789abcdefL;

  private static double[] ramp(int n, double first, double step) {
    double[] values = new double[n];
    for (int i = 0; i < n; ++i) values[i] = first + step * i;
    return values;
  }

  static robot_state_t knownRobotState() {
    robot_state_t m = new robot_state_t();
    m.utime = 1234567;
    m.seq = 42;
    m.publish_wall_utime = 1700000000123456L;
    m.model_fingerprint = MODEL_FINGERPRINT;
    m.episode_id = 7;
    m.physics_step = 617;
    m.time = 1.234567;
    m.awaiting_plan = true;
    m.control_source = robot_state_t.CONTROL_PLAN;
    m.applied_plan_seq = 41;
    m.diverged = false;
    m.source = robot_state_t.SOURCE_ESTIMATE;
    m.trusted = true;
    m.base_position_std = new double[3];
    m.base_orientation_std = new double[3];
    m.base_linear_velocity_std = new double[3];
    for (int i = 0; i < 3; ++i) {
      m.base_position_std[i] = 0.0078125 * (i + 1);
      m.base_orientation_std[i] = 0.001953125 * (i + 1);
      m.base_linear_velocity_std[i] = 0.03125 * (i + 1);
    }
    m.nq = 26;
    m.qpos = ramp(m.nq, -3.0, 0.5);
    m.nv = 25;
    m.qvel = ramp(m.nv, -1.0, 0.125);
    m.na = 0;
    m.act = new double[0];
    m.nu = 19;
    m.ctrl = ramp(m.nu, -2.0, 0.25);
    m.nmocap = 1;
    m.mocap_pos = new double[][] {{0.5, -0.25, 1.0}};
    m.mocap_quat = new double[][] {{1.0, 0.0, 0.0, 0.0}};
    m.nsensordata = 78;
    m.sensordata = ramp(m.nsensordata, 0.0, 0.0625);
    return m;
  }

  static plan_t knownPlan() {
    plan_t m = new plan_t();
    m.utime = 20000;
    m.seq = 3;
    m.answers_state_seq = 41;
    m.model_fingerprint = MODEL_FINGERPRINT;
    m.episode_id = 7;
    m.planner = "ilqg";
    m.interpolation = plan_t.INTERP_CUBIC;
    m.num_knots = 4;
    m.knot_times = ramp(m.num_knots, 0.0, 0.015625);
    m.nu = 3;
    m.actions = new double[m.num_knots][];
    for (int k = 0; k < m.num_knots; ++k) m.actions[k] = ramp(m.nu, k, 0.5);
    m.num_feedback_knots = 2;
    m.nq = 3;
    m.nv = 2;
    m.na = 1;
    m.ndx = 2 * m.nv + m.na;
    m.num_gain_knots = m.num_feedback_knots;
    m.qpos_ref = new double[m.num_feedback_knots][];
    m.qvel_ref = new double[m.num_feedback_knots][];
    m.act_ref = new double[m.num_feedback_knots][];
    m.gains = new float[m.num_gain_knots][m.nu][m.ndx];
    for (int k = 0; k < m.num_feedback_knots; ++k) {
      m.qpos_ref[k] = ramp(m.nq, 1.0 + k, 0.25);
      m.qvel_ref[k] = ramp(m.nv, -k, -0.125);
      m.act_ref[k] = ramp(m.na, 0.75 * k, 0.0);
      for (int j = 0; j < m.nu; ++j) {
        for (int d = 0; d < m.ndx; ++d) m.gains[k][j][d] = 0.5f * (float) (k * 100 + j * 10 + d);
      }
    }
    return m;
  }

  static episode_command_t knownEpisodeCommand() {
    episode_command_t m = new episode_command_t();
    m.utime = 1700000000000001L;
    m.seq = 5;
    m.episode_id = 8;
    m.command = episode_command_t.SET_TARGET;
    m.task = "push";
    m.cost = "hb";
    m.keyframe = "home";
    m.seed = 12345;
    m.reset_noise = 0.01;
    m.target = new double[] {1.0, -0.5, 0.75};
    m.walk_speed = 1.0;
    m.walk_direction = 0.5;
    m.goal_time = 8.0;
    m.num_params = 2;
    m.param_names = new String[] {"weight.posture", "weight.height"};
    m.param_values = new double[] {0.25, 4.0};
    return m;
  }

  static episode_status_t knownEpisodeStatus() {
    episode_status_t m = new episode_status_t();
    m.utime = 5000000;
    m.seq = 250;
    m.episode_id = 8;
    m.state_seq = 2500;
    m.phase = episode_status_t.PHASE_ENDED;
    m.ended_by = episode_status_t.ENDED_FELL;
    m.reason = "pelvis below 0.2 m";
    m.task = "stand";
    m.protocol = "lockstep";
    m.cost = "shaped";
    m.planner = "ilqg";
    m.reward_variant = "hb";
    m.env_step = 250;
    m.num_env_steps = 1000;
    m.reward = 0.875;
    m.score = 212.5;
    m.num_factors = 3;
    m.factor_names = new String[] {"standing", "upright", "small_control"};
    m.factor_values = new double[] {1.0, 0.5, 0.75};
    m.target = new double[] {0.0, 0.0, 0.0};
    m.targets_reached = 0;
    m.walk_speed = 1.0;
    m.walk_direction = 0.5;
    m.fell = true;
    m.fall_time = 4.98;
    return m;
  }

  static planner_status_t knownPlannerStatus() {
    planner_status_t m = new planner_status_t();
    m.utime = 20000;
    m.seq = 3;
    m.answers_state_seq = 41;
    m.plan_seq = 3;
    m.planner = "sampling";
    m.threads = 8;
    m.iterations = 2;
    m.iteration_ms = 12.5;
    m.derivatives_ms = 6.25;
    m.backward_pass_ms = 1.5;
    m.rollouts_ms = 4.75;
    m.total_return = -3.125;
    m.regularization = 1e-6;
    m.step_size = 0.5;
    m.diverged_rollouts = 1;
    m.state_prediction_ms = 32.0;
    m.states_untrusted = 9;
    m.num_goals = 2;
    m.goal_names = new String[] {"goal.speed", "goal.direction"};
    m.goal_values = new double[] {0.6, 30.0};
    return m;
  }

  static heartbeat_t knownHeartbeat() {
    heartbeat_t m = new heartbeat_t();
    m.utime = 1700000000000002L;
    m.seq = 99;
    m.process = "sim_server";
    m.pid = 4242;
    m.period_s = 0.5;
    m.state = heartbeat_t.DEGRADED;
    m.detail = "holding the last posture";
    m.model_fingerprint = MODEL_FINGERPRINT;
    m.num_counters = 2;
    m.counter_names = new String[] {"plan_received", "plan_undecodable"};
    m.counter_values = new long[] {1000, -1};
    return m;
  }

  static run_metadata_t knownRunMetadata() {
    run_metadata_t m = new run_metadata_t();
    m.utime = 1700000000000003L;
    m.seq = 0;
    m.run_id = "run-2024-01-01-000";
    m.git_commit = "0123456789abcdef0123456789abcdef01234567";
    m.git_dirty = true;
    m.host = "localhost";
    m.hbmpc_version = "0.1.0";
    m.mujoco_version = "2.2.2";
    m.config_yaml = "task: stand\nseeds: [1, 2, 3]\n";
    m.num_seeds = 3;
    m.seeds = new long[] {1, 2, 3};
    return m;
  }

  static disturbance_t knownDisturbance() {
    disturbance_t m = new disturbance_t();
    m.utime = 6000000L;
    m.seq = 4;
    m.episode_id = 7;
    m.physics_step = 3000;
    m.kind = disturbance_t.PUSH;
    m.source = "random_pushes";
    m.source_index = 2;
    m.body = "pelvis";
    m.start_time = 6.0;
    m.duration = 0.1;
    m.force = new double[] {120.0, -160.0, 0.0};
    m.delta_v = new double[] {0.0, 0.0, 0.0};
    m.impulse = 20.0;
    return m;
  }

  static robot_sensors_t knownRobotSensors() {
    robot_sensors_t m = new robot_sensors_t();
    m.utime = 1234000L;
    m.seq = 617;
    m.publish_wall_utime = 1700000000123456L;
    m.model_fingerprint = MODEL_FINGERPRINT;
    m.episode_id = 7;
    m.physics_step = 617;
    m.state_seq = 42;
    m.awaiting_plan = true;
    m.num_joints = 19;
    m.joint_pos = ramp(m.num_joints, -1.0, 0.125);
    m.joint_vel = ramp(m.num_joints, 2.0, -0.25);
    m.gyro = new double[] {0.5, -0.25, 0.125};
    m.accelerometer = new double[] {0.0625, -0.5, 9.75};
    m.has_orientation = true;
    m.orientation = new double[] {0.5, 0.5, -0.5, 0.5};
    m.nu = 19;
    m.ctrl = ramp(m.nu, -2.0, 0.25);
    m.num_object_qpos = 7;
    m.object_qpos = ramp(m.num_object_qpos, 0.5, 0.0625);
    m.num_object_qvel = 6;
    m.object_qvel = ramp(m.num_object_qvel, -0.5, 0.03125);
    m.nmocap = 1;
    m.mocap_pos = new double[][] {{0.5, -0.25, 1.0}};
    m.mocap_quat = new double[][] {{1.0, 0.0, 0.0, 0.0}};
    m.noise = robot_sensors_t.NOISE_MODEL;
    return m;
  }

  private static byte[] encode(LCMEncodable message) throws IOException {
    ByteArrayOutputStream bytes = new ByteArrayOutputStream();
    message.encode(new DataOutputStream(bytes));
    return bytes.toByteArray();
  }

  private static long bigEndianLong(byte[] bytes) {
    long value = 0;
    for (int i = 0; i < 8; ++i) value = (value << 8) | (bytes[i] & 0xff);
    return value;
  }

  // Names of the public instance fields whose values differ.
  private static List<String> differingFields(Object a, Object b) throws IllegalAccessException {
    List<String> names = new java.util.ArrayList<>();
    for (Field field : a.getClass().getFields()) {
      if (Modifier.isStatic(field.getModifiers())) continue;
      Object x = field.get(a);
      Object y = field.get(b);
      if (!Arrays.deepEquals(new Object[] {x}, new Object[] {y})) names.add(field.getName());
    }
    return names;
  }

  private static Map<String, String[]> readManifest(Path dir) throws IOException {
    Map<String, String[]> manifest = new HashMap<>();
    for (String line : Files.readAllLines(dir.resolve("manifest.txt"))) {
      String[] parts = line.trim().split("\\s+");
      if (parts.length == 3) manifest.put(parts[0], parts);
    }
    return manifest;
  }

  public static void main(String[] args) throws Exception {
    if (args.length != 1) {
      System.err.println("usage: JavaDecodeCheck DIR");
      System.exit(2);
    }
    Path dir = Path.of(args[0]);
    Map<String, String[]> manifest = readManifest(dir);
    Map<String, LCMEncodable> known = new LinkedHashMap<>();
    known.put("robot_state_t", knownRobotState());
    known.put("plan_t", knownPlan());
    known.put("episode_command_t", knownEpisodeCommand());
    known.put("episode_status_t", knownEpisodeStatus());
    known.put("planner_status_t", knownPlannerStatus());
    known.put("heartbeat_t", knownHeartbeat());
    known.put("run_metadata_t", knownRunMetadata());
    known.put("disturbance_t", knownDisturbance());
    known.put("robot_sensors_t", knownRobotSensors());

    int failures = 0;
    for (Map.Entry<String, LCMEncodable> entry : known.entrySet()) {
      String name = entry.getKey();
      LCMEncodable expected = entry.getValue();
      List<String> problems = new java.util.ArrayList<>();
      Class<?> type = expected.getClass();
      long javaFingerprint = type.getField("LCM_FINGERPRINT").getLong(null);
      String[] line = manifest.get(name);
      byte[] cpp = Files.readAllBytes(dir.resolve(name + ".bin"));
      if (line == null) {
        problems.add("missing from manifest.txt");
      } else {
        if (Long.parseLong(line[1]) != javaFingerprint) {
          problems.add("C++ getHash() " + line[1] + " != Java LCM_FINGERPRINT " + javaFingerprint);
        }
        if (Integer.parseInt(line[2]) != cpp.length) problems.add("size differs from manifest");
      }
      if (cpp.length < 8 || bigEndianLong(cpp) != javaFingerprint) {
        problems.add("fingerprint on the wire differs from LCM_FINGERPRINT");
      }
      try {
        Object decoded = type.getConstructor(byte[].class).newInstance((Object) cpp);
        List<String> differing = differingFields(decoded, expected);
        if (!differing.isEmpty()) problems.add("decoded fields differ: " + differing);
        if (!Arrays.equals(encode((LCMEncodable) decoded), cpp)) {
          problems.add("re-encoding the decoded message changes the bytes");
        }
      } catch (java.lang.reflect.InvocationTargetException e) {
        problems.add("Java decode failed: " + e.getCause());
      }
      if (!Arrays.equals(encode(expected), cpp)) {
        problems.add("Java encodes the known message differently from C++");
      }
      if (problems.isEmpty()) {
        System.out.printf("ok   %-18s fingerprint 0x%016x, %d bytes, %d fields equal%n", name,
            javaFingerprint, cpp.length, Arrays.stream(type.getFields())
                .filter(f -> !Modifier.isStatic(f.getModifiers())).count());
      } else {
        ++failures;
        System.out.printf("FAIL %-18s %s%n", name, problems);
      }
    }
    if (!Objects.equals(manifest.keySet(), known.keySet())) {
      ++failures;
      System.out.println("FAIL manifest lists " + manifest.keySet() + ", checked " + known.keySet());
    }
    System.exit(failures == 0 ? 0 : 1);
  }
}
