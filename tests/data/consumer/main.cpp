// Uses the installed filter core and message types: one EKF step, one encoded estimate.
#include <cstdio>
#include <vector>

#include <kfloc/estimate_t.hpp>
#include <kfloc/filter/consumer_api.hpp>

int main() {
  const double position = kfloc_consumer_demo();  // from the installed filter core
  kfloc::estimate_t est{};
  est.filter = "consumer";
  est.n = 1;
  est.state_names = {"x"};
  est.state = {position};
  est.covariance = {{1.0}};
  std::vector<char> buf(est.getEncodedSize());
  const int n = est.encode(buf.data(), 0, static_cast<int>(buf.size()));
  std::printf("encoded %d bytes, x=%.6f\n", n, position);
  return n == static_cast<int>(buf.size()) ? 0 : 1;
}
