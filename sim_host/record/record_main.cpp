// SPDX-License-Identifier: Apache-2.0
// boundloc-record: captures raw bytes from serial ports into an MCAP recording (one
// channel per device, receive timestamps from the monotonic clock). Ports that
// disappear are reopened automatically; recording stops after --duration or on SIGINT.
//   boundloc-record -o OUT.mcap --device NAME=PATH:BAUD:PROTOCOL [...]
//                   [--duration S] [--scene FILE.json] [--assembler FILE.json]   (--help: the options)
// Exit status: 0 ok, 2 bad arguments, 1 I/O failure.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "boundloc/cli/cli.hpp"
#include "boundloc/platform/posix_clock.hpp"
#include "boundloc/platform/serial_port.hpp"
#include "mcap.hpp"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

const char* kSerialEncoding = "boundloc.serial.raw";  // see sim_host/replay/recording.hpp

bool read_file(const std::string& p, std::string& out) {
  std::ifstream f(p);
  if (!f) return false;
  std::stringstream s;
  s << f.rdbuf();
  out = s.str();
  return true;
}

struct Dev {
  std::string name, path, protocol;
  std::uint32_t baud = 0;
  std::uint16_t channel = 0;
  std::unique_ptr<boundloc::platform::PosixSerialPort> port;
  std::uint64_t bytes = 0;
};
}  // namespace

int main(int argc, char** argv) {
  using namespace boundloc;
  namespace cli = boundloc::cli;
  std::string out, scene, assembler;
  double duration = 0;
  std::vector<Dev> devs;
  std::vector<std::string> specs;
  std::string scene_path, assembler_path;
  CLI::App app{
      "Captures raw bytes from serial ports into an MCAP recording (one channel per device, receive "
      "timestamps from the monotonic clock). Ports that disappear are reopened.",
      "boundloc-record"};
  app.add_option("-o", out, "the recording to write")->type_name("OUT.mcap")->required();
  app.add_option("--device", specs,
                 "a port to record (repeat for several; required), e.g. uwb=/dev/ttyUSB0:921600:nlink")
      ->option_text("NAME=PATH:BAUD:PROTOCOL ...")
      ->required()
      ->check(CLI::Validator(
          [](const std::string& s) -> std::string {
            const auto eq = s.find('='), c2 = s.rfind(':');
            const auto c1 = c2 == std::string::npos || c2 == 0 ? std::string::npos : s.rfind(':', c2 - 1);
            if (eq == std::string::npos || eq == 0 || c1 == std::string::npos || c1 <= eq + 1 || c2 + 1 == s.size())
              return "'" + s + "' is not NAME=PATH:BAUD:PROTOCOL";
            std::string baud = s.substr(c1 + 1, c2 - c1 - 1);
            const std::string e = cli::integer<std::uint32_t>(1)(baud);
            return e.empty() ? e : "'" + s + "': baud " + e;
          },
          ""));
  app.add_option("--duration", duration, "stop after S seconds; 0 or without it: on SIGINT/SIGTERM")
      ->type_name("S")
      ->check(cli::real(0));
  app.add_option("--scene", scene_path, "scene problem file stored in the recording's boundloc.config metadata")
      ->type_name("FILE");
  app.add_option("--assembler", assembler_path, "assembler configuration stored beside the scene")->type_name("FILE");
  app.footer("Exit status: 0 ok; 2 bad arguments; 1 I/O failure.");
  if (const auto rc = cli::parse(app, argc, argv)) return *rc;
  if (!scene_path.empty() && !read_file(scene_path, scene))
    return cli::usage_error(app, "--scene: cannot read " + scene_path);
  if (!assembler_path.empty() && !read_file(assembler_path, assembler))
    return cli::usage_error(app, "--assembler: cannot read " + assembler_path);
  for (const std::string& s : specs) {
    const auto eq = s.find('='), c2 = s.rfind(':'), c1 = s.rfind(':', c2 - 1);
    Dev d;
    d.name = s.substr(0, eq);
    d.path = s.substr(eq + 1, c1 - eq - 1);
    d.baud = static_cast<std::uint32_t>(std::strtoul(s.substr(c1 + 1, c2 - c1 - 1).c_str(), nullptr, 10));
    d.protocol = s.substr(c2 + 1);
    devs.push_back(std::move(d));
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  platform::PosixClock clock;
  mcap::Writer w;
  if (!w.open(out, "boundloc", "boundloc-record"))
    return std::fprintf(stderr, "boundloc-record: cannot create %s\n", out.c_str()), 1;
  for (auto& d : devs) {
    d.channel = w.add_channel(
        "/serial/" + d.name, kSerialEncoding,
        {{"device", d.name}, {"protocol", d.protocol}, {"baud", std::to_string(d.baud)}, {"path", d.path}});
    d.port = std::make_unique<platform::PosixSerialPort>(d.path, d.baud, clock, 500);
    if (!d.port->open()) std::fprintf(stderr, "boundloc-record: %s not available yet, will retry\n", d.path.c_str());
  }
  if (!scene.empty() || !assembler.empty())
    w.write_metadata("boundloc.config", {{"scene", scene}, {"assembler", assembler}});
  const std::uint64_t t_end = duration > 0 ? clock.now_us() + static_cast<std::uint64_t>(duration * 1e6) : 0;
  std::uint8_t buf[4096];
  while (!g_stop && (t_end == 0 || clock.now_us() < t_end)) {
    for (auto& d : devs) {
      std::size_t n = 0;
      std::uint64_t t = 0;
      const hal::IoStatus st = d.port->read(buf, n, t, devs.size() > 1 ? 2 : 20);
      if (st == hal::IoStatus::Ok) {
        w.write_message(d.channel, t * 1000u, buf, n);
        d.bytes += n;
      }
    }
  }
  const bool ok = w.close();
  for (const auto& d : devs)
    std::fprintf(stderr, "%s: %llu bytes, %u reconnects\n", d.name.c_str(), static_cast<unsigned long long>(d.bytes),
                 d.port->reconnects());
  return ok ? 0 : 1;
}
