#include "recording.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <set>
#include <tuple>
#include <vector>

#include "comma_list.hpp"
#include "drivers/actuator/actuator_bus_map.hpp"
#include "drivers/actuator/actuator_protocol.hpp"
#include "drivers/canlog/candump_reader.hpp"
#include "omnileap_config.hpp"
#include "platform/parse_number.hpp"

namespace replay {

using namespace omnileap;

namespace {

long readFile(void* ctx, char* buf, size_t n) {
  FILE* f = static_cast<FILE*>(ctx);
  const size_t k = std::fread(buf, 1, n, f);
  if (k == 0 && std::ferror(f)) return -1;
  return long(k);
}

struct Raw {
  canlog::LogRecord rec;
  uint64_t line = 0;
  int64_t comment_tick = -1;  // the last "# tick N" before it
  bool lost_before = false;   // a "# lost N frames" marker just before it
};

std::string trim(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && (s[a] == ' ' || s[a] == '\t' || s[a] == '\r')) ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t' || s[b - 1] == '\r')) --b;
  return s.substr(a, b - a);
}

// The firmware sends only frames to its motors (standard ID of a mapped
// motor on that bus): everything else on the wire is the robot's side.
bool firmwareSends(const actuator::ActuatorBusMap& map, int bus, const can::CanFrame& f) {
  return !f.error && !f.extended && bus < config::kNumCanBuses && map.jointOf(bus, f.id) >= 0 &&
         f.id != map.protocol().master_id;
}

}  // namespace

bool parseBusMap(const std::string& text, std::map<std::string, int>& map, std::string& err) {
  for (const std::string& item : splitCommaList(text)) {
    const size_t eq = item.find('=');
    long long b = -1;
    if (eq == std::string::npos || eq == 0 ||
        platform::parseWhole(item.c_str() + eq + 1, 0, kBuses - 1, b) != platform::NumError::kOk) {
      err = "'" + item + "': expected INTERFACE=BUS with BUS in 0.." + std::to_string(kBuses - 1) +
            " (0..3 the motor buses, 4 the IMU bus), e.g. vcan0=0";
      return false;
    }
    map[item.substr(0, eq)] = int(b);
  }
  return true;
}

bool loadRecording(const std::string& path, const LoadOptions& opt, Recording& out, std::string& err) {
  out = Recording{};
  out.path = path;
  FILE* f = path == "-" ? stdin : std::fopen(path.c_str(), "rb");
  if (!f) {
    err = path + ": " + std::strerror(errno);
    return false;
  }
  canlog::CandumpReader rd(&readFile, f);
  std::vector<Raw> raws;
  int64_t comment_tick = -1;
  bool lost_pending = false;
  for (;;) {
    const canlog::CandumpReader::Event e = rd.next();
    if (e == canlog::CandumpReader::Event::kEnd) break;
    if (e == canlog::CandumpReader::Event::kReadError) {
      err = path + ": read error: " + std::strerror(errno);
      if (f != stdin) std::fclose(f);
      return false;
    }
    if (e == canlog::CandumpReader::Event::kError) {
      err = path + ":" + std::to_string(rd.lineNumber()) + ":" + std::to_string(rd.errorColumn() + 1) +
            ": not a candump line (" + canlog::parseErrorMessage(rd.error()) + "): " + rd.line();
      if (f != stdin) std::fclose(f);
      return false;
    }
    if (e == canlog::CandumpReader::Event::kComment) {
      const std::string l = rd.line();
      if (l.rfind("# tick ", 0) == 0) {
        long long t = -1;
        if (platform::parseWhole(trim(l.substr(7)).c_str(), 0, 1LL << 40, t) != platform::NumError::kOk) {
          err = path + ":" + std::to_string(rd.lineNumber()) + ": bad tick comment: " + l;
          if (f != stdin) std::fclose(f);
          return false;
        }
        comment_tick = t;
      } else if (l.rfind("# lost ", 0) == 0) {
        lost_pending = true;
      } else if (l.rfind("# end of log: complete", 0) == 0) {
        out.complete = true;
      } else if (raws.empty() && l.size() > 2 && l[0] == '#') {
        const size_t colon = l.find(':');
        if (colon != std::string::npos) {
          const std::string key = trim(l.substr(1, colon - 1));
          if (!out.header.count(key)) out.header[key] = trim(l.substr(colon + 1));
          if (key == "omnileap-log") out.has_header = true;
        }
      }
      continue;
    }
    Raw r;
    r.rec = rd.record();
    r.line = rd.lineNumber();
    r.comment_tick = comment_tick;
    r.lost_before = lost_pending;  // frames were lost between the previous frame and this one
    lost_pending = false;
    raws.push_back(r);
  }
  if (f != stdin) std::fclose(f);
  if (raws.empty()) {
    err = path + ": no frame in the log";
    return false;
  }

  // The bus map: the header's "buses" line, then --map.
  std::map<std::string, int> map;
  if (out.header.count("buses")) {
    std::string text = out.get("buses");
    for (char& c : text)
      if (c == ' ') c = ',';
    if (!text.empty() && !parseBusMap(text, map, err)) {
      err = path + ": header line '# buses: " + out.get("buses") + "': " + err;
      return false;
    }
  }
  for (const auto& kv : opt.map) map[kv.first] = kv.second;
  if (map.empty()) {
    err = path + ": no bus map: the log has no '# buses:' header line; give --map IF=BUS,... (e.g. "
          "--map vcan0=0,vcan1=1,vcan2=2,vcan3=3,vcan4=4)";
    return false;
  }
  for (const auto& kv : map) out.bus_name[kv.second] = kv.first;

  // The tick period.
  long long period_us = 1000;
  if (opt.tick_us > 0) {
    period_us = opt.tick_us;
  } else if (out.header.count("tick-period-us")) {
    if (platform::parseWhole(out.get("tick-period-us").c_str(), 1, 1000000, period_us) != platform::NumError::kOk) {
      err = path + ": header line '# tick-period-us: " + out.get("tick-period-us") + "' is not 1..1000000";
      return false;
    }
  }
  out.period_ns = period_us * 1000;

  const actuator::ActuatorBusMap amap(config::kCanMap, config::kProtocol);
  std::string mode = out.get("tick-time");
  const bool has_dir = raws.front().rec.direction != 0;
  if (mode.empty()) mode = has_dir ? "plain-directed" : "plain-bus";
  if (mode != "timestamp" && mode != "comment" && mode != "plain-directed" && mode != "plain-bus") {
    err = path + ": header line '# tick-time: " + mode + "': expected timestamp or comment";
    return false;
  }
  out.tick_time = mode;
  // Plain logs with T/R flags: the first frame starts tick 0.
  const int64_t base = raws.front().rec.frame.timestamp_ns;
  // On the wire (plain-bus): the firmware sends every motor one frame per
  // tick, the tick's enter/exit-motor-mode frames first, in one burst, so a
  // burst is a tick. Bursts are counted, not placed by their timestamps: a
  // slot the firmware skipped (a late tick under load) leaves no burst, and
  // a burst that a stall stretched stays one tick. A firmware frame starts
  // the next tick when its (bus, ID, mode-frame-or-not) was already sent in
  // this one, or it is a mode frame after a command on its bus in this
  // one. The
  // robot's frames after tick k's burst are read at tick k + 1; those after
  // the last burst were read by no tick of the capture and are left out.
  // "After" in time: candump on several interfaces writes each socket's
  // frames in the order it gets round to them (one per ready socket per
  // select), so a capture that fell behind interleaves the buses; the
  // receive stamps give the order (stable: one bus keeps its own).
  std::vector<int64_t> wire_tick;
  if (mode == "plain-bus") {
    wire_tick.assign(raws.size(), 0);
    std::vector<size_t> order(raws.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
      return raws[a].rec.frame.timestamp_ns < raws[b].rec.frame.timestamp_ns;
    });
    int64_t k = -1;
    bool command_sent[kBuses] = {};  // this tick, per bus (a bus's mode frames precede its commands)
    std::set<std::tuple<int, uint32_t, bool>> sent;
    for (size_t i : order) {
      auto it = map.find(raws[i].rec.ifname);
      if (it == map.end()) continue;  // refused below with the line
      const can::CanFrame& frame = raws[i].rec.frame;
      if (!firmwareSends(amap, it->second, frame)) {
        wire_tick[i] = k + 1;
        continue;
      }
      const bool mode_frame = actuator::specialKind(frame) != actuator::SpecialCommand::kNone;
      const auto key = std::make_tuple(it->second, frame.id, mode_frame);
      if (k < 0 || sent.count(key) || (mode_frame && command_sent[it->second])) {
        ++k;
        sent.clear();
        for (bool& c : command_sent) c = false;
      }
      sent.insert(key);
      command_sent[it->second] = command_sent[it->second] || !mode_frame;
      wire_tick[i] = k;
    }
    for (int64_t& t : wire_tick)
      if (t > k) t = -1;
  }
  const double P = double(out.period_ns);
  int64_t prev_tick = 0;
  for (size_t i = 0; i < raws.size(); ++i) {
    const Raw& r = raws[i];
    auto it = map.find(r.rec.ifname);
    if (it == map.end()) {
      err = path + ":" + std::to_string(r.line) + ": interface '" + r.rec.ifname +
            "' is not in the bus map; give --map " + r.rec.ifname + "=BUS";
      return false;
    }
    const int bus = it->second;
    const int64_t ts = r.rec.frame.timestamp_ns;
    bool from_fw;
    if (r.rec.direction == 'T') from_fw = true;
    else if (r.rec.direction == 'R') from_fw = false;
    else from_fw = firmwareSends(amap, bus, r.rec.frame);
    int64_t tick = 0;
    if (mode == "timestamp") {
      tick = int64_t(std::llround(double(ts) / P));
    } else if (mode == "comment") {
      if (r.comment_tick < 0) {
        err = path + ":" + std::to_string(r.line) + ": a frame before the first '# tick N' comment (tick-time: comment)";
        return false;
      }
      tick = r.comment_tick;
    } else if (mode == "plain-directed") {
      tick = int64_t(std::floor(double(ts - base) / P));
    } else {
      tick = wire_tick[i];  // plain-bus: bursts counted (above)
      if (tick < 0) continue;  // after the last burst
    }
    if (tick < 0) tick = 0;
    if (tick > 100000000) {
      err = path + ":" + std::to_string(r.line) + ": tick " + std::to_string(tick) + " is beyond 10^8 ticks";
      return false;
    }
    if (size_t(tick) >= out.ticks.size()) out.ticks.resize(size_t(tick) + 1);
    RecFrame rf;
    rf.bus = bus;
    rf.frame = r.rec.frame;
    rf.line = r.line;
    if (from_fw) {
      out.ticks[size_t(tick)].fw.push_back(rf);
      ++out.fw_frames;
    } else {
      out.ticks[size_t(tick)].robot.push_back(rf);
      ++out.robot_frames;
    }
    if (r.lost_before && out.lost_at_tick < 0) out.lost_at_tick = i == 0 ? 0 : prev_tick;
    prev_tick = tick;
  }
  if (lost_pending && out.lost_at_tick < 0) out.lost_at_tick = prev_tick;  // lost after the last frame
  return true;
}

}  // namespace replay
