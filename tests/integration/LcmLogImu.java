// Reads an LCM log (LCM's own Java reader, lcm.logging.Log) and decodes every
// event of one channel with the generated Java class kestrel_lcm.imu_t (from
// devel/share/java/kestrel_lcm.jar): one line per message, "tick t qw qx qy qz
// fz" (the simulator's truth attitude and the specific force's body z), for
// lcm_spy.sh to compare with the simulator's own CSV log of the same run.
// Run as a source file: java -cp lcm.jar:kestrel_lcm.jar LcmLogImu.java LOG CHANNEL
import java.io.EOFException;
import kestrel_lcm.imu_t;
import lcm.logging.Log;

public class LcmLogImu {
  public static void main(String[] args) throws Exception {
    if (args.length != 2) {
      System.err.println("usage: LcmLogImu LOG CHANNEL");
      System.exit(2);
    }
    Log log = new Log(args[0], "r");
    int decoded = 0, other = 0;
    while (true) {
      Log.Event e;
      try {
        e = log.readNext();
      } catch (EOFException end) {
        break;
      }
      if (!e.channel.equals(args[1])) {
        ++other;
        continue;
      }
      imu_t m = new imu_t(e.data);  // throws on a wrong fingerprint or short bytes
      System.out.printf("%d %.9f %.12f %.12f %.12f %.12f %.9f%n", m.tick, m.t, m.truth_attitude[0], m.truth_attitude[1],
                        m.truth_attitude[2], m.truth_attitude[3], m.specific_force[2]);
      ++decoded;
    }
    System.err.println(decoded + " imu_t decoded on " + args[1] + ", " + other + " events on other channels");
  }
}
