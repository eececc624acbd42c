#include "kfloc/scenario/scenario.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "kfloc/common/yaml_emit.hpp"

namespace kfloc::scenario {
namespace {

std::string directory_of(const std::string& path) {
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the file");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Applies `section` (a mapping of sensor keys) of `c` on top of `p`, if present.
void apply_section(const Config& c, const std::string& section, SensorParams& p) {
  if (auto s = c.optional_child(section)) p = read_sensor_params(*s, p);
}

std::vector<Beacon> read_beacons(const Config& root) {
  std::vector<Beacon> beacons;
  for (const Config& b : root.sequence("beacons")) {
    Beacon beacon;
    beacon.id = b.get<int>("id");
    if (beacon.id < 1) b.fail("id", "must be >= 1");
    for (const auto& other : beacons) {
      if (other.id == beacon.id) b.fail("id", "is used by two beacons");
    }
    beacon.position = b.get_vector("position", 3);
    beacons.push_back(beacon);
  }
  if (beacons.empty()) root.fail("beacons", "must list at least one beacon");
  return beacons;
}

// Sensors sharing a correlated term must agree on what the term is.
void check_shared_groups(const std::vector<SensorParams>& sensors, const Config& where) {
  std::map<std::string, const SensorParams*> first;
  for (const auto& s : sensors) {
    if (!s.correlated.shared) continue;
    auto [it, inserted] = first.emplace(s.correlated.group, &s);
    if (inserted) continue;
    const SensorParams& f = *it->second;
    if (f.channels() != s.channels() || f.correlated.t_gap != s.correlated.t_gap) {
      where.fail("sensors", "sensors '" + f.name + "' and '" + s.name +
                                "' share the correlated group '" + s.correlated.group +
                                "' but differ in channel count or t_gap");
    }
  }
}

void read_indoor_world(const Config& root, Scenario& s) {
  if (root.has("mission")) {
    root.fail("mission", "belongs to an underwater scenario, but this file has `world:` "
                         "(indoor); give one of them");
  }
  s.vehicle = "indoor";
  s.world = read_floor_plan(root.child("world"));
  s.route = read_route(root.child("route"));
  s.robot = read_robot(root.child("robot"));
  if (const auto k = root.optional_child("kidnap")) s.kidnap = read_kidnap(*k);
  if (s.world.clearance(s.route.start) < s.robot.track) {
    root.child("route").child("start").fail("position", "is closer to a wall than the track");
  }
  for (const auto& w : s.route.expanded) {
    if (w.at.x() < 0.0 || w.at.y() < 0.0 || w.at.x() > s.world.size.x() ||
        w.at.y() > s.world.size.y()) {
      root.child("route").fail("waypoints", "lie outside the floor `world.size`");
    }
  }
  const std::string leg = check_route(s.route, s.world, s.robot.track);
  if (!leg.empty()) root.child("route").fail("waypoints", leg);
}

}  // namespace

const SensorParams& Scenario::sensor(const std::string& sensor_name) const {
  std::string known;
  for (const auto& s : sensors) {
    if (s.name == sensor_name) return s;
    known += (known.empty() ? "" : ", ") + s.name;
  }
  throw std::invalid_argument("scenario '" + name + "' has no sensor '" + sensor_name +
                              "' (it has: " + known + ")");
}

const Beacon& Scenario::beacon(int id) const {
  for (const auto& b : beacons) {
    if (b.id == id) return b;
  }
  throw std::invalid_argument("scenario '" + name + "' has no beacon " + std::to_string(id));
}

Eigen::Vector3d Scenario::anchor_position(const SensorParams& sensor) const {
  if (sensor.kind == SensorKind::range) return beacon(sensor.beacon_id).position;
  const auto& station = stations[static_cast<std::size_t>(sensor.kind)];
  return station ? *station : Eigen::Vector3d::Zero();
}

Scenario load_scenario(const std::string& path) {
  Scenario s = parse_scenario(read_file(path), path, directory_of(path) + "/presets");
  s.file = path;
  return s;
}

Scenario parse_scenario(const std::string& text, const std::string& origin,
                        const std::string& preset_dir) {
  const Config root = Config::parse(text, origin);
  Scenario s;
  s.file = origin;

  const Config run = root.child("scenario");
  s.name = run.get<std::string>("name");
  const auto seed = run.get<long long>("seed");
  if (seed < 0) run.fail("seed", "must be >= 0");
  s.seed = static_cast<std::uint64_t>(seed);
  s.duration = run.get_positive("duration");
  s.truth_step = run.get_positive("truth_step", s.truth_step);
  if (root.has("world")) {
    read_indoor_world(root, s);
  } else {
    s.sound_speed = root.get_positive("sound_speed", s.sound_speed);
    s.mission = read_mission(root.child("mission"));
    s.beacons = read_beacons(root);
  }
  for (const SensorKindRow& row : kSensorKinds) {
    if (row.indoor != s.indoor() || row.station.section.empty()) continue;
    if (const auto station = root.optional_child(std::string(row.station.section))) {
      const std::string key(row.station.position);
      const Eigen::VectorXd position = station->get_vector(key, 3);
      if (!position.allFinite()) station->fail(key, "must be finite");
      s.stations[static_cast<std::size_t>(row.kind)] = Eigen::Vector3d(position);
    }
  }

  const Config sensors = root.child("sensors");
  s.preset = sensors.get<std::string>("preset");
  s.outliers = sensors.get<bool>("outliers", s.outliers);
  s.correlated = sensors.get<bool>("correlated", s.correlated);
  std::optional<Config> preset;
  if (s.preset == "none") {
    s.preset = sensors.get<std::string>("resolved_from", "none");
  } else {
    sensors.ignore("resolved_from");
    const std::string preset_file = preset_dir + "/" + s.preset + ".yaml";
    std::string preset_text;
    try {
      preset_text = read_file(preset_file);
    } catch (const ConfigError&) {
      sensors.fail("preset", "names '" + s.preset + "', but " + preset_file + " cannot be read");
    }
    preset = Config::parse(preset_text, preset_file);
    if (preset->get<std::string>("name") != s.preset) {
      preset->fail("name", "must be '" + s.preset + "' (the file name)");
    }
    preset->ignore("description");
  }

  // The vehicle's sensors in the order of the table of kinds: one of each of its kinds, one
  // of a numbered kind per beacon, and one measured from a station when the scenario places
  // the station (the USBL's transceiver).
  std::vector<std::string> names;
  for (const SensorKindRow& row : kSensorKinds) {
    if (row.indoor != s.indoor()) continue;
    const std::string kind(row.name);
    if (row.numbered) {
      for (const auto& b : s.beacons) names.push_back(kind + std::to_string(b.id));
    } else if (row.station.section.empty() || s.stations[static_cast<std::size_t>(row.kind)]) {
      names.push_back(kind);
    }
  }
  std::optional<Config> preset_sensors;
  if (preset) preset_sensors = preset->child("sensors");
  // A preset describes a sensor with a station (the USBL) for the scenarios that place one.
  for (const SensorKindRow& row : kSensorKinds) {
    if (preset_sensors && !row.station.section.empty() &&
        !s.stations[static_cast<std::size_t>(row.kind)]) {
      preset_sensors->ignore(std::string(row.name));
    }
  }
  for (const auto& sensor_name : names) {
    SensorParams p = default_params(sensor_name);
    p.odometry.wheel_radius = s.robot.wheel_radius;  // the odometry's nominal geometry
    p.odometry.track = s.robot.track;
    // The `range` section applies to every range; `range<k>` to one of them.
    const std::string kind = kind_name(p.kind);
    if (preset_sensors) apply_section(*preset_sensors, kind, p);
    if (kind_row(p.kind).numbered) {
      if (preset_sensors) apply_section(*preset_sensors, sensor_name, p);
      apply_section(sensors, kind, p);
    }
    apply_section(sensors, sensor_name, p);
    validate(p, sensors.where(sensor_name));
    if (!s.outliers) {
      p.outliers.probability = 0.0;
      p.odometry.slip_probability = p.odometry.slip_turn_probability = 0.0;
      p.lrf.false_rate = 0.0;
    }
    if (!s.correlated) p.correlated.sigma.setZero();
    s.sensors.push_back(p);
  }
  check_shared_groups(s.sensors, root);

  // The estimator's own sections, validated by the estimator.
  for (const auto& key : root.keys()) {
    if (key.rfind("estimator", 0) != 0) continue;
    s.estimator_sections.emplace_back(key, YAML::Clone(root.node()[key]));
    root.ignore(key);
  }
  if (root.has("estimator")) s.estimator = YAML::Clone(root.node()["estimator"]);
  root.ignore("estimator");
  if (preset) preset->finish();
  root.finish();
  return s;
}

std::string resolved_yaml(const Scenario& s) {
  YAML::Node doc;
  doc["scenario"]["name"] = s.name;
  doc["scenario"]["seed"] = static_cast<long long>(s.seed);
  doc["scenario"]["duration"] = yaml_number(s.duration);
  doc["scenario"]["truth_step"] = yaml_number(s.truth_step);
  if (s.indoor()) {
    doc["world"] = floor_plan_to_yaml(s.world);
    doc["route"] = route_to_yaml(s.route);
    doc["robot"] = robot_to_yaml(s.robot);
    if (s.kidnap.enabled) doc["kidnap"] = kidnap_to_yaml(s.kidnap);
  } else {
    doc["sound_speed"] = yaml_number(s.sound_speed);
    doc["mission"] = mission_to_yaml(s.mission);
    YAML::Node beacons(YAML::NodeType::Sequence);
    for (const auto& b : s.beacons) {
      YAML::Node beacon;
      beacon["id"] = b.id;
      beacon["position"] = yaml_list(b.position);
      beacons.push_back(beacon);
    }
    doc["beacons"] = beacons;
  }
  for (const SensorKindRow& row : kSensorKinds) {
    if (const auto& station = s.stations[static_cast<std::size_t>(row.kind)]) {
      const std::string section(row.station.section), key(row.station.position);
      doc[section][key] = yaml_list(*station);
    }
  }
  doc["sensors"]["preset"] = "none";
  doc["sensors"]["resolved_from"] = s.preset;
  doc["sensors"]["outliers"] = s.outliers;
  doc["sensors"]["correlated"] = s.correlated;
  for (const auto& p : s.sensors) doc["sensors"][p.name] = to_yaml(p);
  for (const auto& [key, section] : s.estimator_sections) doc[key] = section;
  return yaml_dump(doc);
}

}  // namespace kfloc::scenario
