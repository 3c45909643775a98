// Proves a classpath is one lcm-spy can work with: lcm-spy's own type database (which scans the
// classpath for LCM_FINGERPRINT) maps every fingerprint the C++ side uses to the right class, and
// lcm-spy's main class and its chart library load. Needs no display.
//   java -cp "$(lcm-spy --print-classpath):<classes>" SpyTypeCheck MANIFEST

import java.nio.file.Files;
import java.nio.file.Path;
import lcm.spy.LCMTypeDatabase;

public final class SpyTypeCheck {
  public static void main(String[] args) throws Exception {
    if (args.length != 1) {
      System.err.println("usage: SpyTypeCheck MANIFEST");
      System.exit(2);
    }
    ClassLoader loader = SpyTypeCheck.class.getClassLoader();
    int failures = 0;
    for (String name : new String[] {"lcm.spy.Spy", "info.monitorenter.gui.chart.Chart2D"}) {
      try {
        Class.forName(name, false, loader);
      } catch (ClassNotFoundException e) {
        ++failures;
        System.out.println("FAIL cannot load " + name);
      }
    }
    LCMTypeDatabase database = new LCMTypeDatabase();
    int types = 0;
    for (String line : Files.readAllLines(Path.of(args[0]))) {
      String[] parts = line.trim().split("\\s+");
      if (parts.length != 3) continue;
      ++types;
      long fingerprint = Long.parseLong(parts[1]);
      Class<?> found = database.getClassByFingerprint(fingerprint);
      String wanted = "hbmpc_msgs." + parts[0];
      if (found == null || !found.getName().equals(wanted)) {
        ++failures;
        System.out.printf("FAIL fingerprint 0x%016x: found %s, wanted %s%n", fingerprint,
            found == null ? "nothing" : found.getName(), wanted);
      } else {
        System.out.printf("ok   0x%016x -> %s%n", fingerprint, wanted);
      }
    }
    if (types != 9) {
      ++failures;
      System.out.println("FAIL the manifest lists " + types + " types, expected 9");
    }
    System.exit(failures == 0 ? 0 : 1);
  }
}
