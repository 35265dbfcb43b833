#include "drivers/imu/imu_frames.hpp"

#include <cmath>

namespace omnileap::imu {

namespace {

constexpr int32_t kQuatMax = 8191;   // int14 codes used symmetrically: -8191..8191
constexpr int32_t kInt16Max = 32767;

void putInt16(uint8_t* d, int32_t v) {
  const uint16_t u = uint16_t(v & 0xFFFF);
  d[0] = uint8_t(u >> 8);
  d[1] = uint8_t(u & 0xFFu);
}
int32_t getInt16(const uint8_t* d) {
  const int32_t u = (int32_t(d[0]) << 8) | d[1];
  return u >= 0x8000 ? u - 0x10000 : u;
}

void encodeVec(const Vec3& v, double range, unsigned id, uint8_t seq, can::CanFrame& f) {
  f = can::CanFrame{};
  f.id = id;
  f.dlc = 7;
  for (int k = 0; k < 3; ++k) putInt16(f.data + 2 * k, quantiseSigned(v[k] / range, 1.0, kInt16Max));
  f.data[6] = seq;
}

}  // namespace

const char* imuFrameKindName(ImuFrameKind k) {
  switch (k) {
    case ImuFrameKind::kNone: return "none";
    case ImuFrameKind::kQuat: return "imu_quat";
    case ImuFrameKind::kGyro: return "imu_gyro";
    case ImuFrameKind::kAccel: return "imu_accel";
  }
  return "?";
}

const char* imuDecodeStatusName(ImuDecodeStatus s) {
  switch (s) {
    case ImuDecodeStatus::kOk: return "ok";
    case ImuDecodeStatus::kNotImu: return "not an IMU frame";
    case ImuDecodeStatus::kWrongDlc: return "IMU frame with the wrong length";
    case ImuDecodeStatus::kBadQuat: return "quaternion of zero norm";
  }
  return "?";
}

int32_t quantiseSigned(double x, double full_scale, int32_t max_code) {
  if (!(x == x)) return 0;
  const double c = std::round(x / full_scale * double(max_code));
  if (c >= double(max_code)) return max_code;
  if (c <= -double(max_code)) return -max_code;
  return int32_t(c);
}

bool encodeImu(const ImuSample& s, const ImuCanParams& p, can::CanFrame (&frames)[3]) {
  const uint8_t seq = uint8_t(s.sequence & 0xFFu);
  Quat q = s.orientation;
  Vec3 gyro = s.gyro, accel = s.accel;
  const double n = q.norm();
  const bool ok = std::isfinite(n) && n > 1e-9 && gyro.allFinite() && accel.allFinite();
  if (!ok) {
    q = Quat::Identity();
    gyro.setZero();
    accel.setZero();
  } else {
    q.coeffs() /= n;
    if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  }
  // Quaternion: w, x, y, z as 14-bit two's complement, packed big-endian
  // into bytes 0..6 (w in the top bits), sequence in byte 7.
  const double comp[4] = {q.w(), q.x(), q.y(), q.z()};
  uint64_t word = 0;
  for (int k = 0; k < 4; ++k) {
    const int32_t c = quantiseSigned(comp[k], 1.0, kQuatMax);
    word = (word << 14) | (uint64_t(uint32_t(c)) & 0x3FFFu);
  }
  can::CanFrame& fq = frames[0];
  fq = can::CanFrame{};
  fq.id = p.quat_id;
  fq.dlc = 8;
  for (int b = 0; b < 7; ++b) fq.data[b] = uint8_t((word >> (8 * (6 - b))) & 0xFFu);
  fq.data[7] = seq;
  encodeVec(gyro, p.gyro_range, p.gyro_id, seq, frames[1]);
  encodeVec(accel, p.accel_range, p.accel_id, seq, frames[2]);
  return ok;
}

ImuDecodeStatus decodeImuFrame(const can::CanFrame& f, const ImuCanParams& p, ImuFramePayload& out) {
  if (f.extended || f.rtr || f.error) return ImuDecodeStatus::kNotImu;
  if (f.id == p.quat_id) {
    if (f.dlc != 8) return ImuDecodeStatus::kWrongDlc;
    uint64_t word = 0;
    for (int b = 0; b < 7; ++b) word = (word << 8) | f.data[b];
    double n2 = 0.0;
    for (int k = 0; k < 4; ++k) {
      int32_t c = int32_t((word >> (14 * (3 - k))) & 0x3FFFu);
      if (c >= 0x2000) c -= 0x4000;
      out.v[k] = double(c) / kQuatScale;
      n2 += out.v[k] * out.v[k];
    }
    out.kind = ImuFrameKind::kQuat;
    out.sequence = f.data[7];
    return n2 < 0.25 ? ImuDecodeStatus::kBadQuat : ImuDecodeStatus::kOk;
  }
  const bool gyro = f.id == p.gyro_id;
  if (!gyro && f.id != p.accel_id) return ImuDecodeStatus::kNotImu;
  if (f.dlc != 7) return ImuDecodeStatus::kWrongDlc;
  const double range = gyro ? p.gyro_range : p.accel_range;
  for (int k = 0; k < 3; ++k) out.v[k] = double(getInt16(f.data + 2 * k)) / kInt16Scale * range;
  out.v[3] = 0.0;
  out.kind = gyro ? ImuFrameKind::kGyro : ImuFrameKind::kAccel;
  out.sequence = f.data[6];
  return ImuDecodeStatus::kOk;
}

ImuAssembler::Result ImuAssembler::push(const can::CanFrame& f, ImuSample& out) {
  ImuFramePayload pl;
  const ImuDecodeStatus st = decodeImuFrame(f, p_, pl);
  if (st == ImuDecodeStatus::kNotImu) return Result::kIgnored;
  if (st != ImuDecodeStatus::kOk) {
    ++malformed_;
    return Result::kMalformed;
  }
  if (pending_ && pl.sequence != pending_seq_) {
    ++incomplete_;  // the previous sequence never completed
    pending_ = false;
  }
  if (!pending_) {
    pending_ = true;
    pending_seq_ = pl.sequence;
    have_ = 0;
  }
  const uint8_t bit = pl.kind == ImuFrameKind::kQuat ? 1u : pl.kind == ImuFrameKind::kGyro ? 2u : 4u;
  if (have_ & bit) ++duplicates_;  // the later copy wins
  have_ = uint8_t(have_ | bit);
  if (pl.kind == ImuFrameKind::kQuat)
    for (int k = 0; k < 4; ++k) quat_[k] = pl.v[k];
  else
    for (int k = 0; k < 3; ++k) (pl.kind == ImuFrameKind::kGyro ? gyro_ : accel_)[k] = pl.v[k];
  if (have_ != 7u) return Result::kNone;

  pending_ = false;
  Quat q(quat_[0], quat_[1], quat_[2], quat_[3]);
  q.normalize();
  out.orientation = q;
  out.gyro = Vec3(gyro_[0], gyro_[1], gyro_[2]);
  out.accel = Vec3(accel_[0], accel_[1], accel_[2]);
  // Unwrap: the signed 8-bit difference to the last emitted sequence.
  if (!started_) {
    last_seq_ = pl.sequence;
    started_ = true;
  } else {
    last_seq_ += uint32_t(int32_t(int8_t(uint8_t(pl.sequence - last_seq8_))));
  }
  last_seq8_ = pl.sequence;
  out.sequence = last_seq_;
  ++samples_;
  return Result::kSample;
}

}  // namespace omnileap::imu
