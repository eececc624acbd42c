// Uses the installed filter core and message types: one EKF step on the underwater model,
// then the estimate encoded as a kfloc::estimate_t.
#include <cstdio>
#include <vector>

#include <kfloc/estimate_t.hpp>
#include <kfloc/filter/ekf.hpp>
#include <kfloc/models/underwater_measurements.hpp>
#include <kfloc/models/underwater_process.hpp>

int main() {
  using kfloc::models::UnderwaterProcess;
  kfloc::filter::Ekf<UnderwaterProcess> ekf;
  kfloc::filter::State<6> x0;
  x0 << 0.0, 0.0, 10.0, 1.0, 0.0, 0.0;
  if (!ekf.initialize(x0, kfloc::filter::Covariance<6>::Identity())) return 1;
  const UnderwaterProcess process;
  kfloc::models::Attitude attitude;  // level, heading north
  if (ekf.predict(process, attitude, 1.0) != kfloc::filter::PredictStatus::Ok) return 1;
  const kfloc::models::Depth depth;
  const auto status = ekf.update(depth, kfloc::filter::Vector<1>(10.2),
                                 kfloc::filter::Covariance<1>::Constant(0.04));
  if (status != kfloc::filter::UpdateStatus::Fused) return 1;

  kfloc::estimate_t est{};
  est.filter = "consumer";
  est.n = 6;
  est.state_names = {"n", "e", "d", "u", "v", "w"};
  for (int i = 0; i < 6; ++i) {
    est.state.push_back(ekf.state()[i]);
    est.covariance.emplace_back();
    for (int j = 0; j < 6; ++j) est.covariance.back().push_back(ekf.covariance()(i, j));
  }
  std::vector<char> buf(static_cast<std::size_t>(est.getEncodedSize()));
  const int n = est.encode(buf.data(), 0, static_cast<int>(buf.size()));
  kfloc::estimate_t back{};
  back.decode(buf.data(), 0, n);
  // North moved by 1 m/s for 1 s; depth pulled towards 10.2.
  std::printf("encoded %d bytes, n=%.3f d=%.3f\n", n, back.state[0], back.state[2]);
  return (n == static_cast<int>(buf.size()) && back.state[0] > 0.99 && back.state[2] > 10.0) ? 0 : 1;
}
