#include "kfloc/estimator/message_decoder.hpp"

#include "kfloc/estimator/sensor_kind_info.hpp"

namespace kfloc::estimator {

void decode_message(const SensorSpec& spec, int sensor, const void* data, int size,
                    Utime arrival, DecodedMessage& out) {
  out.parts.clear();
  out.plausible = true;
  const SensorKindInfo& kind = kind_info(spec.kind);
  Measurement m;
  m.sensor = sensor;
  m.kind = spec.kind;
  m.arrival = arrival;
  m.dim = kind.dimension;
  out.outcome = kind.decode(spec, data, size, m, out);
  out.utime = m.utime;
  out.seq = m.seq;
  if (out.outcome != Decoded::Ok) out.parts.clear();
}

}  // namespace kfloc::estimator
