// SPDX-License-Identifier: Apache-2.0
#include "replay.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "boundloc/codec/benewake.hpp"
#include "boundloc/codec/dwm1001.hpp"
#include "boundloc/codec/nlink.hpp"
#include "boundloc/platform/posix_clock.hpp"
#include "boundloc/platform/serial_port.hpp"
#include "recording.hpp"
#include "recording_check.hpp"

namespace boundloc::replay {

struct Replayer::Device {
  std::uint16_t channel = 0;
  DeviceReport report;
  platform::PtyPair pty;
  platform::PosixClock clock;
  std::unique_ptr<platform::PosixSerialPort> port;
  codec::NlinkDecoder nlink;
  codec::MavlinkDecoder mavlink;
  codec::BenewakeDecoder benewake;
  codec::Dwm1001Decoder dwm;
  codec::CoopDecoder coop;

  void feed(std::span<const std::uint8_t> b, std::uint64_t t_us, ReplayObserver& obs) {
    const std::string& p = report.protocol;
    if (p == "nlink") nlink.feed(b, t_us, obs);
    else if (p == "mavlink") mavlink.feed(b, t_us, obs);
    else if (p == "benewake") benewake.feed(b, t_us, obs);
    else if (p == "dwm1001") dwm.feed(b, t_us, obs);
    else coop.feed(b, t_us, obs);
  }
  [[nodiscard]] codec::DecoderCounters counters() const {
    const std::string& p = report.protocol;
    if (p == "nlink") return nlink.counters();
    if (p == "mavlink") return mavlink.counters();
    if (p == "benewake") return benewake.counters();
    if (p == "dwm1001") return dwm.counters();
    return coop.counters();
  }
};

Replayer::Replayer() = default;
Replayer::~Replayer() = default;

bool Replayer::load(const mcap::Reader& rec, std::string& err) {
  rec_ = &rec;
  devices_.clear();
  if (const RecordingCheck c = check_recording(rec); !c.error.empty()) {
    err = c.error;
    return false;
  }
  for (const auto& [id, ch] : rec.channels()) {
    if (ch.message_encoding != kSerialEncoding) continue;
    auto d = std::make_unique<Device>();
    d->channel = id;
    d->report.topic = ch.topic;
    auto get = [&](const char* k) {
      const auto it = ch.metadata.find(k);
      return it == ch.metadata.end() ? std::string() : it->second;
    };
    d->report.name =
        get("device").empty() ? ch.topic.substr(std::min(ch.topic.size(), kSerialPrefix.size())) : get("device");
    d->report.protocol = get("protocol");
    if (!known_protocol(d->report.protocol)) {
      err = "channel " + ch.topic + ": unknown protocol '" + d->report.protocol + "'";
      return false;
    }
    try {
      d->report.baud = static_cast<std::uint32_t>(std::stoul(get("baud").empty() ? "115200" : get("baud")));
    } catch (...) {
      err = "channel " + ch.topic + ": bad baud '" + get("baud") + "'";
      return false;
    }
    if (d->report.protocol == "dwm1001" && !get("self_node").empty()) {
      // The TLV API does not say which tag measured: the recording does.
      codec::DwmConfig dc;
      try {
        std::size_t used = 0;
        const unsigned long v = std::stoul(get("self_node"), &used);
        if (used != get("self_node").size() || v > 0xFFFFFFFFul) throw std::out_of_range("self_node");
        dc.self_node = static_cast<std::uint32_t>(v);
      } catch (...) {
        err = "channel " + ch.topic + ": bad self_node '" + get("self_node") + "'";
        return false;
      }
      d->dwm = codec::Dwm1001Decoder(dc);
    }
    devices_.push_back(std::move(d));
  }
  return true;
}

bool Replayer::run(const ReplayOptions& opt, ReplayObserver& obs, std::string& err) {
  if (rec_ == nullptr) {
    err = "nothing loaded";
    return false;
  }
  for (auto& d : devices_) {
    if (!d->pty.open()) {
      err = "openpty failed";
      return false;
    }
    // The real driver: a serial port on the pty's slave side, raw mode at the recorded baud.
    d->port = std::make_unique<platform::PosixSerialPort>(d->pty.slave_path(), d->report.baud, d->clock);
    if (!d->port->open()) {
      err = "cannot open " + d->pty.slave_path() + " at " + std::to_string(d->report.baud) + " baud";
      return false;
    }
  }
  std::vector<const mcap::Message*> order;
  for (const auto& m : rec_->messages()) order.push_back(&m);
  std::stable_sort(order.begin(), order.end(),
                   [](const mcap::Message* a, const mcap::Message* b) { return a->log_time_ns < b->log_time_ns; });
  const auto wall0 = std::chrono::steady_clock::now();
  const std::uint64_t t0_us = order.empty() ? 0 : order.front()->log_time_ns / 1000u;
  std::uint64_t next_epoch = t0_us + opt.epoch_period_us;
  std::uint8_t buf[4096];
  for (const mcap::Message* m : order) {
    const std::uint64_t t_us = m->log_time_ns / 1000u;
    while (opt.epoch_period_us > 0 && t_us >= next_epoch) {
      obs.on_epoch(next_epoch);
      next_epoch += opt.epoch_period_us;
    }
    if (opt.realtime) {
      const double dt_s = static_cast<double>(t_us - t0_us) * 1e-6 / std::max(opt.speed, 1e-6);
      std::this_thread::sleep_until(wall0 + std::chrono::duration<double>(dt_s));
    }
    const auto& ch = rec_->channels().at(m->channel_id);
    Device* dev = nullptr;
    for (auto& d : devices_)
      if (d->channel == m->channel_id) dev = d.get();
    if (dev == nullptr) {
      if (ch.topic == kTruthTopic) obs.on_truth(t_us, std::string(m->data.begin(), m->data.end()));
      else if (ch.message_encoding == kImageEncoding) obs.on_camera_frame(ch.topic, t_us, m->data);
      continue;
    }
    ++dev->report.messages;
    obs.on_serial_message(ch.topic, t_us);
    // Write in pieces the pty can hold and read everything back before going on, so
    // bytes reach the decoder in recorded order with their recorded time.
    std::size_t off = 0;
    while (off < m->data.size()) {
      const std::size_t piece = std::min<std::size_t>(m->data.size() - off, 1024);
      if (!dev->pty.write_all(m->data.data() + off, piece)) {
        err = "write to pty failed on " + ch.topic;
        return false;
      }
      dev->report.bytes_written += piece;
      std::size_t got = 0;
      for (int tries = 0; got < piece && tries < 400; ++tries) {
        std::size_t n = 0;
        std::uint64_t t_wall = 0;
        const hal::IoStatus st =
            dev->port->read(std::span<std::uint8_t>(buf, std::min(sizeof buf, piece - got)), n, t_wall, 5);
        if (st == hal::IoStatus::Ok) {
          got += n;
          dev->report.bytes_read += n;
          dev->feed(std::span<const std::uint8_t>(buf, n), t_us, obs);
        } else if (st != hal::IoStatus::Timeout) {
          err = "serial port on " + ch.topic + " failed";
          return false;
        }
      }
      if (got < piece) {
        err = "bytes lost in the pty on " + ch.topic;
        return false;
      }
      off += piece;
    }
  }
  if (opt.epoch_period_us > 0 && !order.empty()) obs.on_epoch(next_epoch);
  obs.on_end();
  reports_.clear();
  for (auto& d : devices_) {
    d->report.counters = d->counters();
    reports_.push_back(d->report);
    d->port->close();
    d->pty.close();
  }
  return true;
}

}  // namespace boundloc::replay
