// Decodes the messages written by kfloc_encode_samples with the generated Java types and
// prints key=value lines that tests/python/test_types_roundtrip.py compares.
import java.io.DataInputStream;
import java.nio.file.Files;
import java.nio.file.Paths;

public class DecodeSamples {
  static DataInputStream open(String dir, String name) throws Exception {
    byte[] data = Files.readAllBytes(Paths.get(dir, name + ".bin"));
    return new DataInputStream(new java.io.ByteArrayInputStream(data));
  }

  public static void main(String[] args) throws Exception {
    String dir = args[0];
    kfloc.truth_t truth = new kfloc.truth_t(open(dir, "truth_t"));
    System.out.println("truth.utime=" + truth.utime);
    System.out.println("truth.seq=" + truth.seq);
    System.out.println("truth.vehicle=" + truth.vehicle);
    System.out.println("truth.position2=" + truth.position[2]);
    System.out.println("truth.attitude1=" + truth.attitude[1]);
    kfloc.range_t range = new kfloc.range_t(open(dir, "range_t"));
    System.out.println("range.beacon_id=" + range.beacon_id);
    System.out.println("range.range=" + range.range);
    kfloc.estimate_t est = new kfloc.estimate_t(open(dir, "estimate_t"));
    System.out.println("estimate.filter=" + est.filter);
    System.out.println("estimate.n=" + est.n);
    System.out.println("estimate.state_names1=" + est.state_names[1]);
    System.out.println("estimate.covariance01=" + est.covariance[0][1]);
    System.out.println("estimate.position_covariance22=" + est.position_covariance[2][2]);
    kfloc.lrf_scan_t scan = new kfloc.lrf_scan_t(open(dir, "lrf_scan_t"));
    System.out.println("scan.num_observations=" + scan.num_observations);
    System.out.println("scan.obs1.landmark_id=" + scan.observations[1].landmark_id);
    System.out.println("scan.obs0.range=" + scan.observations[0].range);
    kfloc.estimator_status_t status = new kfloc.estimator_status_t(open(dir, "estimator_status_t"));
    System.out.println("status.health=" + status.health);
    System.out.println("status.sensor0=" + status.sensors[0].sensor);
    System.out.println("status.fused_count0=" + status.sensors[0].fused_count);
  }
}
