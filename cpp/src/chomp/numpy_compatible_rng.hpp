// NumpyCompatibleRng (internal): the uniform doubles of numpy.random.default_rng(seed), bit for
// bit, for choices whose results must not change when they move from Python into C++ (the
// goal-region IK restarts, goal_region_choice.hpp, were drawn by default_rng(seed).uniform).
// No C++ library reproduces numpy's seeding, so it is written here from numpy's definitions:
// SeedSequence (pool of 4 uint32 words, hashmix / mix, generate_state) seeds PCG64 (128-bit
// LCG, XSL-RR output), and a double is (next64 >> 11) * 2^-53. A test compares it with numpy.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace legible::detail {

class NumpyCompatibleRng {
 public:
  explicit NumpyCompatibleRng(std::uint64_t seed) {
    const std::array<std::uint64_t, 4> words = seedWords(seed);
    const unsigned __int128 initstate = (static_cast<unsigned __int128>(words[0]) << 64) | words[1];
    const unsigned __int128 initseq = (static_cast<unsigned __int128>(words[2]) << 64) | words[3];
    inc_ = (initseq << 1u) | 1u;
    state_ = 0;
    step();
    state_ += initstate;
    step();
  }

  std::uint64_t next64() {
    step();
    const std::uint64_t x = static_cast<std::uint64_t>(state_ >> 64) ^ static_cast<std::uint64_t>(state_);
    const unsigned rot = static_cast<unsigned>(state_ >> 122);
    return (x >> rot) | (x << ((64u - rot) & 63u));
  }

  /// A double in [0, 1), as numpy's Generator.random().
  double uniform() { return static_cast<double>(next64() >> 11) * (1.0 / 9007199254740992.0); }

 private:
  static constexpr std::uint32_t kInitA = 0x43b0d7e5, kMultA = 0x931e8875;
  static constexpr std::uint32_t kInitB = 0x8b51f9dd, kMultB = 0x58f38ded;
  static constexpr std::uint32_t kMixL = 0xca01f9dd, kMixR = 0x4973f715;

  // SeedSequence(seed).generate_state(4, uint64).
  static std::array<std::uint64_t, 4> seedWords(std::uint64_t seed) {
    std::vector<std::uint32_t> entropy;
    for (std::uint64_t s = seed; s > 0; s >>= 32) entropy.push_back(static_cast<std::uint32_t>(s));
    if (entropy.empty()) entropy.push_back(0);
    std::uint32_t hash = kInitA;
    auto hashmix = [&hash](std::uint32_t v) {
      v ^= hash;
      hash *= kMultA;
      v *= hash;
      return v ^ (v >> 16);
    };
    auto mix = [](std::uint32_t x, std::uint32_t y) {
      std::uint32_t r = kMixL * x - kMixR * y;
      return r ^ (r >> 16);
    };
    std::array<std::uint32_t, 4> pool;
    for (std::size_t i = 0; i < 4; ++i) pool[i] = hashmix(i < entropy.size() ? entropy[i] : 0u);
    for (std::size_t src = 0; src < 4; ++src)
      for (std::size_t dst = 0; dst < 4; ++dst)
        if (src != dst) pool[dst] = mix(pool[dst], hashmix(pool[src]));
    for (std::size_t src = 4; src < entropy.size(); ++src)
      for (std::size_t dst = 0; dst < 4; ++dst) pool[dst] = mix(pool[dst], hashmix(entropy[src]));
    std::uint32_t hash_b = kInitB;
    std::array<std::uint32_t, 8> state32;
    for (std::size_t i = 0; i < 8; ++i) {
      std::uint32_t v = pool[i % 4] ^ hash_b;
      hash_b *= kMultB;
      v *= hash_b;
      state32[i] = v ^ (v >> 16);
    }
    std::array<std::uint64_t, 4> words;
    for (std::size_t i = 0; i < 4; ++i)
      words[i] = static_cast<std::uint64_t>(state32[2 * i]) | (static_cast<std::uint64_t>(state32[2 * i + 1]) << 32);
    return words;
  }

  void step() {
    constexpr unsigned __int128 kMultiplier =
        (static_cast<unsigned __int128>(2549297995355413924ULL) << 64) + 4865540595714422341ULL;
    state_ = state_ * kMultiplier + inc_;
  }

  unsigned __int128 state_ = 0, inc_ = 0;
};

}  // namespace legible::detail
