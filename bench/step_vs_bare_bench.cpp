// kfloc's filter step against the bare fixed-size Eigen step of the same model
// (bare_reference.hpp), timed in one binary so that the ratio does not depend on the machine
// or its load. A step is one prediction and one update:
//   indoor  3 states, odometry input (non-additive noise, W = 2), range-bearing update (M = 2)
//   uw6     6 states, attitude input, range-to-beacon update (M = 1, distance-adaptive R)
//   uw11    11 states (the sensor-error states), same measurements
//   uw14    14 states (and the AHRS's attitude errors: the deployed model), same measurements
//   uw14-sigma-points   the same model with the UKF's closed-form prediction hidden, so that
//                       both UKFs take the 2N + 1 sigma points (what the closed form saves)
//   uw15    15 states (and a second depth error: the datasheet section), same measurements
// The models are configured as config/indoor.yaml and config/underwater.yaml deploy them (no
// attitude-covariance term; UKF alpha 0.5). The measurement is the filter's own prediction
// plus a small offset, so the belief stays in a steady state over millions of steps.
// Before timing, both implementations run 500 steps from the same start and the largest
// difference of their states is printed: the bare step is the same arithmetic minus the guards.
// After the Google Benchmark output, a table gives kfloc / bare per model and filter
// (EKF: the default Joseph-form update; EKF-standard: CovarianceUpdate::Standard).
// Results and command: docs/benchmarks.md.
#include <benchmark/benchmark.h>

#include <array>
#include <cstdio>
#include <map>
#include <string>

#include "bare_reference.hpp"
#include "sensor_errors.hpp"
#include "kfloc/filter/filter.hpp"
#include "kfloc/models/indoor.hpp"
#include "kfloc/models/underwater.hpp"

namespace {

using namespace kfloc;
using filter::Covariance;
using filter::State;
using filter::Vector;

constexpr filter::UnscentedParams kUkfParams{0.5, 2.0, 0.0};

// The 14-state model as the UKF saw it before the closed form: sigma points.
struct AttitudeErrorThroughSigmaPoints : models::UnderwaterAttitudeErrorProcess {
  using models::UnderwaterAttitudeErrorProcess::UnderwaterAttitudeErrorProcess;
  static constexpr bool kQuadraticInState = false;  // hides the model's own declaration
};

template <int N_, class Process_ = models::UnderwaterProcessT<N_>>
struct Underwater {
  static constexpr int N = N_;
  using Process = Process_;
  using Meas = models::RangeToBeaconT<N>;
  Process process{Eigen::Vector3d(0.01, 0.01, 0.0025).asDiagonal(), false,
                  bench::sensor_errors()};
  std::array<Meas, 4> beacons{Meas({0, 0, 0}), Meas({200, 0, 0}), Meas({0, 200, 0}),
                              Meas({200, 200, 0})};
  filter::MeasurementNoise<1> noise =
      filter::MeasurementNoise<1>::linear(Covariance<1>(0.01), Vector<1>(0.001));
  filter::ChiSquareGate<1> gate{0.997};
  models::Attitude input;
  double dt = 0.01;

  Underwater() {
    input.roll = 0.02;
    input.pitch = -0.01;
    input.yaw = 0.7;
  }
  State<N> x0() const {
    State<N> x = State<N>::Zero();
    x.template head<6>() << 80, 120, 20, 1.0, 0.1, 0.0;
    return x;
  }
  const Meas& meas(std::size_t k) const { return beacons[k % beacons.size()]; }
  Vector<1> offset() const { return Vector<1>(0.05); }
};

struct Indoor {
  static constexpr int N = 3;
  using Process = models::DiffDriveProcess;
  using Meas = models::RangeBearing;
  Process process{0.5, {}};
  std::array<Meas, 4> landmarks{Meas(0, {10, 5}), Meas(1, {20, -5}), Meas(2, {30, 8}),
                                Meas(3, {5, -10})};
  filter::MeasurementNoise<2> noise = filter::MeasurementNoise<2>::linear(
      Eigen::Vector2d(0.05 * 0.05, 0.01 * 0.01).asDiagonal(), Vector<2>(0.01, 0.0));
  filter::ChiSquareGate<2> gate{0.997};
  models::OdometryIncrement input{0.01, 0.002};
  double dt = 0.02;

  State<N> x0() const { return State<N>(1.0, 2.0, 0.3); }
  const Meas& meas(std::size_t k) const { return landmarks[k % landmarks.size()]; }
  Vector<2> offset() const { return Vector<2>(0.02, 0.005); }
};

// A kfloc filter at the model's start: x0, P = 0.5 I.
template <class Filter, class Model>
Filter initialized(Filter f, const Model& m) {
  f.initialize(m.x0(), Covariance<Model::N>::Identity() * 0.5);
  return f;
}

// One step of kfloc's filter: predict, then a gated update.
template <class Filter, class Model>
void kfloc_step(Filter& f, const Model& m, std::size_t k) {
  benchmark::DoNotOptimize(f.predict(m.process, m.input, m.dt));
  const auto& meas = m.meas(k);
  const auto R = m.noise.covariance_for(meas, f.state());
  benchmark::DoNotOptimize(f.update(meas, meas.h(f.state()) + m.offset(), R, m.gate));
}

template <class Bare, class Model>
void bare_step(Bare& b, const Model& m, std::size_t k) {
  b.predict(m.process, m.input, m.dt);
  const auto& meas = m.meas(k);
  const auto R = m.noise.covariance_for(meas, b.x);
  b.update(meas, meas.h(b.x) + m.offset(), R);
  benchmark::DoNotOptimize(b.x);
  benchmark::DoNotOptimize(b.P);
}

template <class Filter, class Bare, class Model>
double max_state_difference(const Model& m, Filter f, Bare bare) {
  double worst = 0.0;
  for (std::size_t k = 0; k < 500; ++k) {
    kfloc_step(f, m, k);
    bare_step(bare, m, k);
    worst = std::max(worst, (f.state() - bare.x).cwiseAbs().maxCoeff());
  }
  return worst;
}

// Times `step` (subject, step index) on a copy of `prototype`.
template <class Subject, class Step>
void register_timing(const std::string& name, const Subject& prototype, Step step) {
  benchmark::RegisterBenchmark(name.c_str(), [prototype, step](benchmark::State& st) {
    Subject s = prototype;
    std::size_t k = 0;
    for (auto _ : st) step(s, k++);
  });
}

template <class Model>
void register_model(const std::string& name) {
  using Process = typename Model::Process;
  using BareU = bench::BareUkf<Process>;
  static const Model model;
  const auto ekf = initialized(filter::Ekf<Process>(), model);
  const auto ekf_standard =
      initialized(filter::Ekf<Process>(filter::CovarianceUpdate::Standard), model);
  const auto ukf = initialized(filter::Ukf<Process>(kUkfParams), model);
  const bench::BareEkf<Process> bare_ekf{model.x0(), Covariance<Model::N>::Identity() * 0.5};
  const BareU bare_ukf{model.x0(), Covariance<Model::N>::Identity() * 0.5,
                       filter::UnscentedTransform<Model::N>(kUkfParams),
                       filter::UnscentedTransform<BareU::NA>(kUkfParams)};
  std::printf("%-7s EKF vs bare: largest state difference after 500 steps %.1e\n", name.c_str(),
              max_state_difference(model, ekf, bare_ekf));
  std::printf("%-7s UKF vs bare: largest state difference after 500 steps %.1e\n", name.c_str(),
              max_state_difference(model, ukf, bare_ukf));

  const auto kfloc = [](auto& f, std::size_t k) { kfloc_step(f, model, k); };
  const auto bare = [](auto& b, std::size_t k) { bare_step(b, model, k); };
  register_timing(name + "/EKF/kfloc", ekf, kfloc);
  register_timing(name + "/EKF-standard/kfloc", ekf_standard, kfloc);
  register_timing(name + "/EKF/bare", bare_ekf, bare);
  register_timing(name + "/UKF/kfloc", ukf, kfloc);
  register_timing(name + "/UKF/bare", bare_ukf, bare);
}

// Keeps each benchmark's CPU time (the median when repeated) for the ratio table.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& run : runs) {
      const bool plain = run.run_type == Run::RT_Iteration && run.repetitions <= 1;
      const bool median = run.run_type == Run::RT_Aggregate && run.aggregate_name == "median";
      if (plain || median) cpu_ns[run.run_name.function_name] = run.GetAdjustedCPUTime();
    }
    ConsoleReporter::ReportRuns(runs);
  }
  std::map<std::string, double> cpu_ns;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  const std::array<std::string, 6> models{"indoor", "uw6",  "uw11",
                                          "uw14",   "uw15", "uw14-sigma-points"};
  register_model<Indoor>(models[0]);
  register_model<Underwater<6>>(models[1]);
  register_model<Underwater<11>>(models[2]);
  register_model<Underwater<14>>(models[3]);
  register_model<Underwater<15>>(models[4]);
  register_model<Underwater<14, AttitudeErrorThroughSigmaPoints>>(models[5]);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  std::printf("\n| model | filter | kfloc CPU (ns) | bare CPU (ns) | kfloc / bare |\n");
  std::printf("|---|---|---|---|---|\n");
  for (const auto& m : models) {
    for (const std::string f : {"EKF", "EKF-standard", "UKF"}) {
      const auto a = reporter.cpu_ns.find(m + "/" + f + "/kfloc");
      const auto b = reporter.cpu_ns.find(m + "/" + (f == "UKF" ? "UKF" : "EKF") + "/bare");
      if (a == reporter.cpu_ns.end() || b == reporter.cpu_ns.end()) continue;
      std::printf("| %s | %s | %.0f | %.0f | %.2f |\n", m.c_str(), f.c_str(), a->second, b->second,
                  a->second / b->second);
    }
  }
  benchmark::Shutdown();
  return 0;
}
