// One EKF step of the installed underwater model, nothing else of kfloc.
#include <cstdio>

#include <kfloc/filter/ekf.hpp>
#include <kfloc/models/underwater_measurements.hpp>
#include <kfloc/models/underwater_process.hpp>

int main() {
  kfloc::filter::Ekf<kfloc::models::UnderwaterProcess> ekf;
  kfloc::filter::State<6> x0;
  x0 << 0.0, 0.0, 10.0, 1.0, 0.0, 0.0;
  if (!ekf.initialize(x0, kfloc::filter::Covariance<6>::Identity())) return 1;
  const kfloc::models::UnderwaterProcess process;
  if (ekf.predict(process, kfloc::models::Attitude{}, 1.0) != kfloc::filter::PredictStatus::Ok) return 1;
  const auto status = ekf.update(kfloc::models::Depth{}, kfloc::filter::Vector<1>(10.2),
                                 kfloc::filter::Covariance<1>::Constant(0.04));
  std::printf("n=%.3f d=%.3f\n", ekf.state()[0], ekf.state()[2]);
  return status == kfloc::filter::UpdateStatus::Fused && ekf.state()[0] > 0.99 ? 0 : 1;
}
