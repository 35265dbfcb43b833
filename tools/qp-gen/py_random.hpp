// The random stream of CPython's random.Random(seed) for an integer seed:
// MT19937 (std::mt19937) seeded the way CPython seeds it (the reference
// init_by_array on the seed's 32-bit words), random() from two outputs with
// 53 bits, uniform(a, b) = a + (b - a) * random(). With it, qp-gen draws the
// very numbers of the Python generator the QP figures were first measured
// with, so its files are byte-identical to those (checked by
// tests/scripts/qp_gen_cli.sh against the published SHA-256 sums).
#pragma once

#include <cstdint>
#include <random>
#include <vector>

namespace omnileap::qpgen {

// A seed sequence whose generate() yields init_by_array's state: std::mt19937
// then starts from exactly CPython's state (its first output regenerates the
// block, as CPython's does).
class InitByArraySeed {
 public:
  using result_type = std::uint32_t;
  explicit InitByArraySeed(std::uint64_t seed) {
    // The seed's 32-bit words, least significant first; at least one word.
    do {
      key_.push_back(std::uint32_t(seed & 0xffffffffu));
      seed >>= 32;
    } while (seed != 0);
  }
  template <class It>
  void generate(It first, It last) const {
    constexpr int n = 624;
    std::uint32_t mt[n];
    mt[0] = 19650218u;  // init_genrand(19650218)
    for (int i = 1; i < n; ++i) mt[i] = 1812433253u * (mt[i - 1] ^ (mt[i - 1] >> 30)) + std::uint32_t(i);
    const int len = int(key_.size());
    int i = 1, j = 0;
    for (int k = n > len ? n : len; k > 0; --k) {
      mt[i] = (mt[i] ^ ((mt[i - 1] ^ (mt[i - 1] >> 30)) * 1664525u)) + key_[size_t(j)] + std::uint32_t(j);
      if (++i >= n) { mt[0] = mt[n - 1]; i = 1; }
      if (++j >= len) j = 0;
    }
    for (int k = n - 1; k > 0; --k) {
      mt[i] = (mt[i] ^ ((mt[i - 1] ^ (mt[i - 1] >> 30)) * 1566083941u)) - std::uint32_t(i);
      if (++i >= n) { mt[0] = mt[n - 1]; i = 1; }
    }
    mt[0] = 0x80000000u;  // a non-zero state whatever the key
    for (int k = 0; first != last && k < n; ++first, ++k) *first = mt[k];
  }

 private:
  std::vector<std::uint32_t> key_;
};

class PyRandom {
 public:
  explicit PyRandom(std::uint64_t seed) {
    InitByArraySeed s(seed);
    mt_.seed(s);
  }
  // A double in [0, 1) with 53 random bits (27 from one output, 26 from the next).
  double random() {
    const std::uint32_t a = std::uint32_t(mt_()) >> 5, b = std::uint32_t(mt_()) >> 6;
    return (double(a) * 67108864.0 + double(b)) * (1.0 / 9007199254740992.0);
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * random(); }

 private:
  std::mt19937 mt_;
};

}  // namespace omnileap::qpgen
