#pragma once
// The step every fuser ends a measurement update with: report the innovation in the
// record, then correct the filter with it only when it is valid and passes its gate.

#include "kfloc/estimator/fusion_records.hpp"
#include "kfloc/filter/innovation.hpp"

namespace kfloc::estimator {

template <class Filter, int N, int M>
void fuse_innovation(Filter& filter, const filter::Innovation<N, M>& inn, UpdateRecord& out) {
  out.nz = M;
  out.measurement.template head<M>() = inn.z;
  if (!inn.valid()) {  // a non-finite z or R is invalid input; a failed inversion numeric
    out.result = inn.status == filter::InnovationStatus::RejectedInvalid
                     ? FuseResult::RejectedInvalid
                     : FuseResult::RejectedNumeric;
    return;
  }
  out.innovation.template head<M>() = inn.nu;
  out.innovation_covariance.template topLeftCorner<M, M>() = inn.S;
  out.nis = inn.nis;
  out.gate = inn.gate;
  if (!inn.passes_gate()) {
    out.result = FuseResult::RejectedGate;
    return;
  }
  out.result = filter.correct(inn) == filter::UpdateStatus::Fused ? FuseResult::Fused
                                                                  : FuseResult::RejectedNumeric;
}

}  // namespace kfloc::estimator
