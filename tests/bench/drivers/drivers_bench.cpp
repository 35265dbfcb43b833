// Driver benchmarks (file "drivers"): one tick of actuator traffic (encode
// 12 commands + decode 12 replies), candump line parsing/formatting speed,
// IMU encode + assemble.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "drivers/actuator/actuator_bus_map.hpp"
#include "drivers/canlog/candump_line.hpp"
#include "drivers/canlog/candump_reader.hpp"
#include "drivers/imu/imu_frames.hpp"
#include "omnileap_config.hpp"
#include "tests/bench/harness/bench_harness.hpp"

using namespace omnileap;

namespace {

struct Tick {
  ActuatorCommand cmd;
  actuator::BusFrame replies[kNumJoints];
};

std::vector<Tick> makeTicks(const actuator::ActuatorBusMap& map, size_t n) {
  std::vector<Tick> t(n);
  for (size_t i = 0; i < n; ++i) {
    for (int j = 0; j < kNumJoints; ++j) {
      const double ph = 0.001 * double(i) + 0.5 * j;
      t[i].cmd.joint[j] = {std::sin(ph), std::cos(ph), 30.0, 1.0, 2.0 * std::sin(3 * ph)};
      actuator::MotorReply r;
      r.motor_id = uint8_t(map.joint(j).motor_id);
      r.position = 0.9 * std::sin(ph);
      r.velocity = 5.0 * std::cos(ph);
      r.torque = 3.0 * std::sin(2 * ph);
      t[i].replies[j].bus = map.joint(j).bus;
      actuator::encodeReply(r, map.protocol(), false, t[i].replies[j].frame);
    }
  }
  return t;
}

std::vector<std::string> makeLines(size_t n) {
  std::vector<std::string> v;
  v.reserve(n);
  char b[96];
  for (size_t k = 0; k < n; ++k) {
    // A realistic Mini Cheetah log mix: 8-byte commands and 6-byte replies.
    if (k % 2 == 0)
      std::snprintf(b, sizeof b, "(%010zu.%06zu) can%zu %03zX#%016llX", 1700000000 + k / 1000, k % 1000000, k % 4,
                    k % 3 + 1, (unsigned long long)(k * 0x9E3779B97F4A7C15ull));
    else
      std::snprintf(b, sizeof b, "(%010zu.%06zu) can%zu 000#%02zX%010llX", 1700000000 + k / 1000, k % 1000000, k % 4,
                    k % 3 + 1, (unsigned long long)((k * 0x9E3779B97F4A7C15ull) >> 24));
    v.emplace_back(b);
  }
  return v;
}

struct Mem {
  const std::string* s;
  size_t pos = 0;
  static long read(void* ctx, char* buf, size_t n) {
    Mem* m = static_cast<Mem*>(ctx);
    const size_t k = std::min(n, m->s->size() - m->pos);
    std::memcpy(buf, m->s->data() + m->pos, k);
    m->pos += k;
    return long(k);
  }
};

}  // namespace

int main(int argc, char** argv) {
  bench::Runner run("drivers", argc, argv);
  const actuator::ActuatorBusMap map(config::kCanMap, config::kProtocol);
  const std::vector<Tick> ticks = makeTicks(map, 4096);
  actuator::BusFrame frames[kNumJoints];
  JointSensors sensors;
  auto tick = [&](size_t i) {
    const Tick& t = ticks[i % ticks.size()];
    const actuator::EncodeReport rep = map.encode(t.cmd, frames);
    bench::doNotOptimize(rep);
    for (int j = 0; j < kNumJoints; ++j) map.decode(t.replies[j].bus, t.replies[j].frame, sensors);
    bench::doNotOptimize(frames);
    bench::doNotOptimize(sensors);
  };
  run.instrStage("encode12_decode12", tick);

  const std::vector<std::string> lines = makeLines(20000);
  canlog::LogRecord rec;
  auto parse = [&](size_t i) {
    const std::string& l = lines[i % lines.size()];
    const canlog::ParseError e = canlog::parseCandumpLine(l.data(), l.size(), rec);
    bench::doNotOptimize(e);
    bench::doNotOptimize(rec);
  };
  run.instrStage("candump_parse_line", parse);
  char out[canlog::kMaxLineLength];
  std::vector<canlog::LogRecord> recs(lines.size());
  for (size_t k = 0; k < lines.size(); ++k) canlog::parseCandumpLine(lines[k].data(), lines[k].size(), recs[k]);
  auto format = [&](size_t i) {
    const size_t n = canlog::formatCandumpLine(recs[i % recs.size()], out, sizeof out);
    bench::doNotOptimize(n);
    bench::doNotOptimize(out);
  };
  run.instrStage("candump_format_line", format);

  ImuSample s;
  can::CanFrame imu_frames[3];
  imu::ImuAssembler assembler(config::kImuCan);
  auto imu_cycle = [&](size_t i) {
    s.sequence = uint32_t(i);
    s.gyro = Vec3(0.1 * double(i % 7), 0.2, -0.3);
    imu::encodeImu(s, config::kImuCan, imu_frames);
    ImuSample o;
    for (const can::CanFrame& f : imu_frames) assembler.push(f, o);
    bench::doNotOptimize(o);
  };
  run.instrStage("imu_encode_assemble", imu_cycle);
  {
    // Parse success is part of what is measured: a benchmark of lines that
    // fail early would be meaningless.
    size_t bad = 0;
    for (const std::string& l : lines) bad += canlog::parseCandumpLine(l.data(), l.size(), rec) != canlog::ParseError::kOk;
    if (bad) {
      std::fprintf(stderr, "drivers bench: %zu generated lines do not parse\n", bad);
      return 1;
    }
  }
  if (run.handleInstrModes()) return 0;

  std::printf("drivers benchmarks (one thread; machine may be loaded)\n");
  run.record("encode12_decode12", bench::timeEach(run.count(100000), tick));
  const bench::Stats ps = bench::timeBatched(run.count(100000) / 10 + 1, 100, parse);
  run.record("candump_parse_line", ps);
  run.recordValue("candump_lines_per_s", ps.median_ns > 0 ? 1e9 / ps.median_ns : 0.0);
  run.record("candump_format_line", bench::timeBatched(run.count(100000) / 10 + 1, 100, format));
  run.record("imu_encode_assemble", bench::timeBatched(run.count(100000) / 10 + 1, 10, imu_cycle));

  // Streaming reader (chunking + line split + parse) over a 200-line file in
  // memory; timed per file so that preemption on a loaded machine only hits
  // some samples and the median stays the CPU cost.
  std::string file;
  for (size_t k = 0; k < 200; ++k) file += lines[k] + "\n";
  auto read_file = [&](size_t) {
    Mem m{&file};
    canlog::CandumpReader rd(&Mem::read, &m);
    while (rd.next() != canlog::CandumpReader::Event::kEnd) {
    }
    bench::doNotOptimize(rd.records());
  };
  const bench::Stats rs = bench::timeEach(run.count(100000) / 50 + 1, read_file);
  run.record("candump_reader_200_lines", rs);
  run.recordValue("candump_reader_lines_per_s", rs.median_ns > 0 ? 200.0 * 1e9 / rs.median_ns : 0.0);
  return 0;
}
