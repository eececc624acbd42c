#pragma once
// A sensor kind's row of the estimator's table of kinds: everything the estimator knows about
// the kind apart from its update. Each row is defined with its decoder, and an underwater
// kind's update (underwater_fuser.hpp), in estimator/src/kinds/<name>.cpp; the list of kinds
// is sensor_kind.hpp.

#include <string>
#include <vector>

#include "kfloc/common/config.hpp"
#include "kfloc/estimator/message_decoder.hpp"
#include "kfloc/estimator/sensor_spec.hpp"

namespace kfloc::estimator {

struct UnderwaterSensorSettings;  // underwater_fuser.hpp

// Takes the message's header fields into `m` (sensor, kind, dim and arrival are set) and
// adds its measurements to out.parts.
using DecodeFn = Decoded (*)(const SensorSpec& spec, const void* data, int size, Measurement& m,
                             DecodedMessage& out);
// Reads the kind's own keys of the sensor entry `sensor` (index `index` in the estimator's
// sensors; the beacons and the like from `scenario`) into the spec and its entry
// settings.sensors[index], whose kind is set.
using UnderwaterKeysFn = void (*)(const Config& sensor, const Config& scenario, int index,
                                  SensorSpec& spec, UnderwaterSensorSettings& settings);

// A kind's limit on gate refusals in a row (UnderwaterParamsT::max_consecutive_rejections):
// the estimator section's key that sets it, and its default; no key: not limited.
struct RejectionLimit {
  const char* key = nullptr;
  int default_limit = 0;
};

struct SensorKindInfo {
  SensorKind kind;
  const char* name;   // the sensor's `type` in the estimator section
  const char* model;  // the vehicle model whose fuser takes the kind ("underwater", "indoor")
  int dimension;      // components of Measurement::z
  Limits limits;      // values no working sensor of the kind reports (`limits:` overrides)
  DecodeFn decode;
  // The kind's keys for the underwater model; nullptr: none, or read by the model's own
  // builder (the indoor model's two kinds, which it does not share).
  UnderwaterKeysFn read_underwater_keys;
  RejectionLimit rejection_limit;
};

const SensorKindInfo& kind_info(SensorKind kind);

// The names of the kinds the fuser of `model` takes, in the order of the list.
std::vector<std::string> kind_names(const std::string& model);
// The kind of a name kind_names() gave; throws std::invalid_argument for any other.
SensorKind kind_named(const std::string& name);

// For the decoders: `data` decodes as a T using every byte (a trailing byte is Malformed).
template <typename T>
bool decode_exact(const void* data, int size, T& msg) {
  return msg.decode(data, 0, size) == size;
}
// The same, and `m` takes the message's utime and seq.
template <typename T>
bool decode_stamped(const void* data, int size, T& msg, Measurement& m) {
  if (!decode_exact(data, size, msg)) return false;
  m.utime = msg.utime;
  m.seq = msg.seq;
  return true;
}

}  // namespace kfloc::estimator
