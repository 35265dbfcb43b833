// CAN bus benchmarks (file "drivers"): SLCAN parsing and formatting, and the
// in-process bus's send+receive. No I/O: the SLCAN stages run the codec on
// a memory buffer; the pty/tty path is dominated by system calls.
#include <cstdio>
#include <string>
#include <vector>

#include "drivers/can/inproc_bus.hpp"
#include "drivers/slcan/slcan_codec.hpp"
#include "tests/bench/harness/bench_harness.hpp"

using namespace omnileap;

namespace {

// A tick's worth of traffic as an adapter would deliver it: 12 motor
// replies (id 0, 6 bytes) and 3 IMU frames (8 bytes), repeated.
std::string makeStream(size_t frames, std::vector<size_t>* starts) {
  std::string s;
  char line[slcan::kMaxFrameLine];
  for (size_t i = 0; i < frames; ++i) {
    can::CanFrame f;
    const bool imu = i % 15 >= 12;
    f.id = imu ? uint32_t(0x100 + i % 15 - 12) : 0;
    f.dlc = imu ? 8 : 6;
    for (int k = 0; k < f.dlc; ++k) f.data[k] = uint8_t(i * 7 + k * 13);
    if (!imu) f.data[0] = uint8_t(1 + i % 3);
    const size_t n = slcan::formatFrame(f, line, sizeof(line));
    if (starts) starts->push_back(s.size());
    s.append(line, n);
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  bench::Runner run("drivers", argc, argv);

  constexpr size_t kFrames = 1500;  // 100 ticks
  std::vector<size_t> starts;
  const std::string stream = makeStream(kFrames, &starts);
  starts.push_back(stream.size());
  const uint8_t* bytes = reinterpret_cast<const uint8_t*>(stream.data());

  slcan::Parser parser;
  slcan::Event ev;
  size_t parsed = 0;
  // One call = one PDU through the parser.
  auto parseOne = [&](size_t i) {
    const size_t k = i % kFrames;
    const size_t len = starts[k + 1] - starts[k];
    parser.feed(bytes + starts[k], len, ev);
    parsed += ev.kind == slcan::EventKind::kFrame;
    bench::doNotOptimize(ev.frame.data[0]);
  };
  can::CanFrame f;
  f.id = 0x001;
  f.dlc = 8;
  char out[slcan::kMaxFrameLine];
  auto formatOne = [&](size_t i) {
    f.data[0] = uint8_t(i);
    bench::doNotOptimize(slcan::formatFrame(f, out, sizeof(out)));
  };
  can::InProcLink link("bench");
  auto sendReceive = [&](size_t i) {
    f.data[1] = uint8_t(i);
    link.a().send(f);
    can::CanFrame g;
    link.b().receive(g);
    bench::doNotOptimize(g.data[1]);
  };
  // A 1 kHz tick's traffic: 12 commands one way, 12 replies + 3 IMU frames back.
  auto tick15 = [&](size_t i) {
    f.data[2] = uint8_t(i);
    for (int k = 0; k < 12; ++k) link.a().send(f);
    for (int k = 0; k < 15; ++k) link.b().send(f);
    can::CanFrame g;
    while (link.b().receive(g)) bench::doNotOptimize(g.data[2]);
    while (link.a().receive(g)) bench::doNotOptimize(g.data[2]);
  };

  run.instrStage("slcan_parse", parseOne);
  run.instrStage("slcan_format", formatOne);
  run.instrStage("inproc_send_receive", sendReceive);
  run.instrStage("inproc_tick15", tick15);
  if (run.handleInstrModes()) return 0;

  const size_t n = run.count(2000);
  const bench::Stats sp = bench::timeBatched(n, kFrames, parseOne);
  run.record("slcan_parse", sp);
  if (parsed == 0) {
    std::fprintf(stderr, "slcan_parse: the parser produced no frames\n");
    return 1;
  }
  run.recordValue("slcan_frames_per_s", sp.median_ns > 0 ? 1e9 / sp.median_ns : 0.0);
  run.record("slcan_format", bench::timeBatched(n, 1000, formatOne));
  const bench::Stats sr = bench::timeBatched(n, 1000, sendReceive);
  run.record("inproc_send_receive", sr);
  run.recordValue("inproc_frames_per_s", sr.median_ns > 0 ? 1e9 / sr.median_ns : 0.0);
  run.record("inproc_tick15", bench::timeEach(n * 5, tick15));
  return 0;
}
