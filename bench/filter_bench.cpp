// EKF vs UKF step times on the underwater models (attitude input): 6 states (the vehicle) and
// 11 (with the sensor-error states of the deployed configuration):
//   Predict      one prediction, dt = 0.01 s (the AHRS rate of Table 2.4)
//   RangeUpdate  one range-to-beacon update (M = 1, distance-adaptive R, chi-square gate)
//   DvlUpdate    one DVL update (M = 3, full R)
//   Step         predict + range update: the step of the thesis' range-aided loop
//   CovarianceAssign / CovarianceCopyFixed   one N x N covariance copied by Eigen's `dst = src`
//                and by filter::copy_fixed, N = 6, 11 and 14: why the belief copies with
//                the latter (fixed_copy.hpp), and from which size it takes memcpy
// The measurements are the filter's own predictions plus a fixed small offset, so the belief
// stays in a steady state over millions of iterations. Results: docs/benchmarks.md.
#include <benchmark/benchmark.h>

#include <array>

#include "sensor_errors.hpp"

#include "kfloc/filter/filter.hpp"
#include "kfloc/filter/fixed_copy.hpp"
#include "kfloc/models/underwater.hpp"

namespace {

using namespace kfloc;
using filter::Covariance;
using filter::State;
using filter::Vector;

template <int N>
struct Scenario {
  models::UnderwaterProcessT<N> process{Eigen::Vector3d(0.01, 0.01, 0.0025).asDiagonal(), true,
                                        bench::sensor_errors()};
  std::array<models::RangeToBeaconT<N>, 4> beacons{
      models::RangeToBeaconT<N>({0, 0, 0}), models::RangeToBeaconT<N>({200, 0, 0}),
      models::RangeToBeaconT<N>({0, 200, 0}), models::RangeToBeaconT<N>({200, 200, 0})};
  models::DvlT<N> dvl;
  filter::MeasurementNoise<1> range_noise =
      filter::MeasurementNoise<1>::linear(Covariance<1>(0.01), Vector<1>(0.001));
  filter::ChiSquareGate<1> gate1{0.997};
  filter::ChiSquareGate<3> gate3{0.997};
  Covariance<3> Rv = Covariance<3>::Identity() * 0.01;
  models::Attitude att;

  template <class Filter>
  Filter make_filter() const {
    Filter f;
    State<N> x = State<N>::Zero();
    x.template head<6>() << 80, 120, 20, 1.0, 0.0, 0.0;
    f.initialize(x, Covariance<N>::Identity());
    return f;
  }

  template <class Filter>
  void range_update(Filter& f, std::size_t k) const {
    const auto& b = beacons[k % beacons.size()];
    const Covariance<1> R = range_noise.covariance_for(b, f.state());
    benchmark::DoNotOptimize(f.update(b, b.h(f.state()) + Vector<1>(0.05), R, gate1));
  }
};

template <class Filter>
void Predict(benchmark::State& st) {
  const Scenario<Filter::N> s;
  Filter f = s.template make_filter<Filter>();
  const Filter start = f;
  std::size_t k = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(f.predict(s.process, s.att, 0.01));
    if (++k % 1000 == 0) f = start;  // keep the covariance from growing without bound
  }
}

template <class Filter>
void RangeUpdate(benchmark::State& st) {
  const Scenario<Filter::N> s;
  Filter f = s.template make_filter<Filter>();
  std::size_t k = 0;
  for (auto _ : st) s.range_update(f, k++);
}

template <class Filter>
void DvlUpdate(benchmark::State& st) {
  const Scenario<Filter::N> s;
  Filter f = s.template make_filter<Filter>();
  for (auto _ : st) {
    benchmark::DoNotOptimize(
        f.update(s.dvl, s.dvl.h(f.state()) + Vector<3>(0.01, 0.0, 0.0), s.Rv, s.gate3));
  }
}

template <class Filter>
void Step(benchmark::State& st) {
  const Scenario<Filter::N> s;
  Filter f = s.template make_filter<Filter>();
  std::size_t k = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(f.predict(s.process, s.att, 0.01));
    s.range_update(f, k++);
  }
}

// dst and src go through DoNotOptimize, as a belief and a snapshot are separate objects that
// the compiler cannot see through.
template <int N>
void CovarianceAssign(benchmark::State& st) {
  Covariance<N> src = Covariance<N>::Random(), dst;
  for (auto _ : st) {
    benchmark::DoNotOptimize(src.data());
    dst = src;
    benchmark::DoNotOptimize(dst.data());
    benchmark::ClobberMemory();
  }
}

template <int N>
void CovarianceCopyFixed(benchmark::State& st) {
  Covariance<N> src = Covariance<N>::Random(), dst;
  for (auto _ : st) {
    benchmark::DoNotOptimize(src.data());
    filter::copy_fixed(dst, src);
    benchmark::DoNotOptimize(dst.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK_TEMPLATE(CovarianceAssign, 6);
BENCHMARK_TEMPLATE(CovarianceCopyFixed, 6);
BENCHMARK_TEMPLATE(CovarianceAssign, 11);
BENCHMARK_TEMPLATE(CovarianceCopyFixed, 11);
BENCHMARK_TEMPLATE(CovarianceAssign, 14);
BENCHMARK_TEMPLATE(CovarianceCopyFixed, 14);

using Ekf = filter::Ekf<models::UnderwaterProcess>;
using Ukf = filter::Ukf<models::UnderwaterProcess>;
using Ekf11 = filter::Ekf<models::UnderwaterSensorErrorProcess>;
using Ukf11 = filter::Ukf<models::UnderwaterSensorErrorProcess>;

#define KFLOC_BENCH_ALL(F)   \
  BENCHMARK_TEMPLATE(F, Ekf);   \
  BENCHMARK_TEMPLATE(F, Ukf);   \
  BENCHMARK_TEMPLATE(F, Ekf11); \
  BENCHMARK_TEMPLATE(F, Ukf11)
KFLOC_BENCH_ALL(Predict);
KFLOC_BENCH_ALL(RangeUpdate);
KFLOC_BENCH_ALL(DvlUpdate);
KFLOC_BENCH_ALL(Step);

}  // namespace

BENCHMARK_MAIN();
