// kfloc-bridge: a real sensor's protocol in, kfloc sensor messages out. Reads a serial port,
// pty, character device or file (--device) or UDP datagrams (--udp), parses PD6 (DVL),
// NMEA attitude (AHRS) or kfloc's CSV lines (depth, ranges), and publishes SENSOR_* with
// utime = receive time - --latency (docs/vehicle.md).
#include <spdlog/spdlog.h>

#include <array>
#include <optional>

#include "kfloc/bridges/bridge_node.hpp"
#include "kfloc/bridges/byte_source.hpp"
#include "kfloc/common/lcm_io.hpp"
#include "kfloc/common/process.hpp"
#include "kfloc/common/shutdown.hpp"

using namespace kfloc;
using namespace kfloc::bridges;

namespace {
void log_counts(const BridgeCounters& c) {
  spdlog::info("lines {}: published {}, ignored {}, malformed {}, bad checksum {}, too long {}",
               c.lines, c.published, c.ignored, c.malformed, c.bad_checksum, c.too_long);
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"kfloc-bridge: a sensor's own protocol (PD6, NMEA attitude, CSV lines) to kfloc "
               "sensor messages"};
  ProcessOptions process;
  std::string protocol, device, udp_address = "0.0.0.0", channel;
  std::optional<int> udp_port;
  int baud = 115200;
  double latency = 0.0;
  add_process_options(app, process);
  app.add_option("--protocol", protocol, "pd6 (Teledyne RDI DVL), nmea-attitude, csv")
      ->required()->check(CLI::IsMember(protocol_names()));
  auto* dev = app.add_option("--device", device, "serial port, pty, character device or file");
  auto* udp = app.add_option("--udp", udp_port, "UDP port to receive lines on")
                  ->check(CLI::Range(1, 65535));
  dev->excludes(udp);
  app.add_option("--udp-address", udp_address, "address to bind --udp to (default 0.0.0.0)");
  app.add_option("--baud", baud, "serial baud rate (default 115200)");
  app.add_option("--latency", latency,
                 "s from measurement to reception: utime = receive time - latency (default 0)")
      ->check(CLI::Range(0.0, 10.0));
  app.add_option("--channel", channel, "publish on this channel (default SENSOR_DVL, "
                 "SENSOR_AHRS, SENSOR_DEPTH, SENSOR_RANGE<id>)");

  return run_process("kfloc-bridge", app, process, argc, argv, [&]() -> int {
    if (device.empty() == !udp_port.has_value()) {
      spdlog::error("give exactly one of --device PATH and --udp PORT");
      return kExitUsage;
    }
    try {  // bad values are usage errors (exit 2: not restarted), before anything opens
      if (!device.empty()) baud_constant(baud);
      protocol_named(protocol);
    } catch (const std::invalid_argument& e) {
      spdlog::error("{}", e.what());
      return kExitUsage;
    }
    const auto lcm = open_lcm(process.lcm_url);
    BridgeNode node(protocol_named(protocol), latency,
                    [&](const std::string& ch, const std::vector<std::uint8_t>& bytes) {
                      if (lcm->publish(ch, bytes.data(), static_cast<unsigned>(bytes.size())) != 0) {
                        spdlog::warn("publishing on {} failed", ch);
                      }
                    }, channel);
    std::optional<ByteSource> opened;
    try {
      opened.emplace(device.empty() ? ByteSource::open_udp(udp_address, *udp_port)
                                    : ByteSource::open_device(device, baud));
    } catch (const std::invalid_argument& e) {
      spdlog::error("{}", e.what());
      return kExitUsage;
    }
    ByteSource& source = *opened;
    spdlog::info("{} from {}, latency {} s", protocol, source.name(), latency);
    std::array<char, 4096> buf{};
    Utime last_log = monotonic_utime();
    while (!shutdown_requested()) {
      std::size_t got = 0;
      const auto r = source.read(buf.data(), buf.size(), 100, got);
      if (r == ByteSource::Read::End) {
        spdlog::info("{}: end of input", source.name());
        break;
      }
      if (r == ByteSource::Read::Lost) {  // exit 1: the launcher or systemd restarts it
        node.finish(wall_utime());
        log_counts(node.counters());
        spdlog::error("{}: the device went away (unplugged or hung up)", source.name());
        return kExitFailure;
      }
      if (r == ByteSource::Read::Data) {
        node.on_bytes(buf.data(), got, wall_utime());
        if (source.datagrams()) node.finish(wall_utime());  // a datagram holds whole lines
      }
      if (monotonic_utime() - last_log > 10000000) {
        last_log = monotonic_utime();
        log_counts(node.counters());
      }
    }
    node.finish(wall_utime());
    log_counts(node.counters());
    return kExitOk;
  });
}
