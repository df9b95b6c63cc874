// core::CounterStream (core/counter_stream.hpp), the one Philox stream of optim and sim:
// Random123's known answers, and the keyings of the three wrappers it replaced, written out
// with Random123 directly, so that every stream keeps its numbers.
#include <doctest/doctest.h>

#include <Random123/philox.h>

#include <cstdint>
#include <vector>

#include "iaofc/core/counter_stream.hpp"
#include "iaofc/optim/stream.hpp"

using namespace iaofc;

TEST_CASE("core stream: Random123's known answers for a zero key and counter") {
  core::Philox32Stream s32({{0, 0}}, {{0, 0, 0, 0}}, 0);
  CHECK(s32.bits() == 0x6627e8d5u);
  CHECK(s32.bits() == 0xe169c58du);
  CHECK(s32.bits() == 0xbc57ac4cu);
  CHECK(s32.bits() == 0x9b00dbd8u);
  core::Philox64Stream s64({{0, 0}}, {{0, 0, 0, 0}}, 3);
  CHECK(s64.bits() == 0x16554d9eca36314cull);
  CHECK(s64.bits() == 0xdb20fe9d672d0fdcull);
  CHECK(s64.bits() == 0xd7e772cee186176bull);
  CHECK(s64.bits() == 0x7e68b68aec7ba23bull);
}

TEST_CASE("core stream: optim's keying (seed, run | iteration, individual, purpose, draw)") {
  optim::Stream s(12345, 7, 3, 11, 42);
  for (std::uint64_t block = 0; block < 5; ++block) {
    const r123::Philox4x64::ctr_type out = r123::Philox4x64()({{3, 11, 42, block}}, {{12345, 7}});
    for (int j = 0; j < 4; ++j) {
      const std::uint64_t w = out[j];
      if (block % 2) {
        CHECK(s.uniform() == static_cast<double>(w >> 11) * 0x1.0p-53);
      } else {
        CHECK(s.bits() == w);
      }
    }
  }
  // Same state, same normals; a different individual, other numbers.
  optim::Stream a(1, 2, 3, 4, 5), b(1, 2, 3, 4, 5), c(1, 2, 3, 5, 5);
  for (int k = 0; k < 9; ++k) CHECK(a.normal() == b.normal());
  CHECK(a.uniform() != c.uniform());
}

TEST_CASE("core stream: the simulator's keying (seed | block, 0, purpose, 0), uniform (w + 1/2) 2^-32") {
  const std::uint64_t seed = 0x0123456789abcdefull;
  const std::uint32_t purpose = 0x4d4150u | (3u << 24);
  core::Philox32Stream s(core::seed_key(seed), {{0, 0, purpose, 0}}, 0);
  const r123::Philox4x32::key_type key = {{0x89abcdefu, 0x01234567u}};
  for (std::uint32_t block = 0; block < 6; ++block) {
    const r123::Philox4x32::ctr_type out = r123::Philox4x32()({{block, 0, purpose, 0}}, key);
    for (int j = 0; j < 4; ++j) CHECK(s.uniform() == (out[j] + 0.5) * (1.0 / 4294967296.0));
  }
  // One draw per (step, ray): the first block of a counter with no free word.
  core::Philox32Stream ray(key, {{5, 1, 2, 0x53454e53u}}, 0);
  const r123::Philox4x32::ctr_type out = r123::Philox4x32()({{5, 1, 2, 0x53454e53u}}, key);
  for (int j = 0; j < 3; ++j) CHECK(ray.uniform() == (out[j] + 0.5) * (1.0 / 4294967296.0));
  // integer() covers [lo, hi] and nothing else.
  int seen[4] = {0, 0, 0, 0};
  for (int k = 0; k < 400; ++k) {
    const int v = s.integer(3, 6);
    REQUIRE(v >= 3);
    REQUIRE(v <= 6);
    ++seen[v - 3];
  }
  for (int c : seen) CHECK(c > 50);
}

TEST_CASE("core stream: philox4x32_block is Random123's Philox4x32 (known answer, then many counters and keys)") {
  std::uint32_t out[4];
  core::philox4x32_block(0, 0, 0, 0, 0, 0, out);
  CHECK(out[0] == 0x6627e8d5u);
  CHECK(out[1] == 0xe169c58du);
  CHECK(out[2] == 0xbc57ac4cu);
  CHECK(out[3] == 0x9b00dbd8u);
  std::uint64_t x = 0x9E3779B97F4A7C15ull;  // a splitmix-like walk over counters and keys
  for (int t = 0; t < 2000; ++t) {
    x = x * 6364136223846793005ull + 1442695040888963407ull;
    const std::uint32_t c0 = static_cast<std::uint32_t>(x), c1 = static_cast<std::uint32_t>(x >> 32),
                        c2 = static_cast<std::uint32_t>(x >> 7), c3 = static_cast<std::uint32_t>(x >> 21),
                        k0 = static_cast<std::uint32_t>(x >> 13), k1 = static_cast<std::uint32_t>(x >> 29);
    const r123::Philox4x32::ctr_type ref = r123::Philox4x32()({{c0, c1, c2, c3}}, {{k0, k1}});
    core::philox4x32_block(c0, c1, c2, c3, k0, k1, out);
    for (int w = 0; w < 4; ++w) REQUIRE(out[w] == ref[w]);
  }
}

TEST_CASE("core stream: several blocks per refill give the same words in the same order") {
  // Switched on mid-block and changed between refills: every word is still block b's word w.
  optim::Stream plain(99, 1, 4, 2, 5), burst(99, 1, 4, 2, 5);
  for (int i = 0; i < 3; ++i) CHECK(burst.bits() == plain.bits());
  for (int blocks : {4, 2, 3, 1, 4, 0, 9}) {
    burst.set_blocks_per_refill(blocks);
    for (int i = 0; i < 23; ++i) CHECK(burst.bits() == plain.bits());
    CHECK(burst.normal() == plain.normal());  // the polar method's spare too
  }
  core::Philox32Stream a({{3, 4}}, {{1, 2, 3, 0}}, 3), b({{3, 4}}, {{1, 2, 3, 0}}, 3);
  b.set_blocks_per_refill(4);
  for (int i = 0; i < 37; ++i) CHECK(a.bits() == b.bits());
}

#if IAOFC_AVX2_DISPATCH
TEST_CASE("core stream: philox4x64_x4_avx2 gives Random123's Philox4x64 words (many counters, keys, words)") {
  if (!core::cpu_has_avx2()) {
    MESSAGE("no AVX2 on this CPU: the scalar blocks only");
    return;
  }
  std::uint64_t x = 0x2545F4914F6CDD1Dull;
  std::uint64_t out[16];
  for (int t = 0; t < 3000; ++t) {
    std::uint64_t v[6];
    for (auto& w : v) {
      x = x * 6364136223846793005ull + 1442695040888963407ull;
      w = x ^ (x >> 29);
    }
    if (t % 7 == 0) v[3] = ~std::uint64_t{0} - static_cast<std::uint64_t>(t % 4);  // the draw word wraps
    if (t % 11 == 0) v[4] = 0;
    const int dw = t % 4;
    const std::uint64_t ctr[4] = {v[0], v[1], v[2], v[3]}, key[2] = {v[4], v[5]};
    core::philox4x64_x4_avx2(ctr, key, dw, out);
    for (int b = 0; b < 4; ++b) {
      r123::Philox4x64::ctr_type c = {{ctr[0], ctr[1], ctr[2], ctr[3]}};
      c[dw] += static_cast<std::uint64_t>(b);
      const r123::Philox4x64::ctr_type ref = r123::Philox4x64()(c, {{key[0], key[1]}});
      for (int w = 0; w < 4; ++w) REQUIRE(out[4 * b + w] == ref[w]);
    }
  }
}
#endif

TEST_CASE("core stream: normals(out, n) are n calls of normal(), and leave the stream where they do") {
  // Every start: a spare pending or not, an odd or even word position, one or four blocks per
  // refill; then the next words and normals agree too.
  for (int n : {0, 1, 2, 3, 7, 31, 32, 33, 60, 61, 200}) {
    for (int start = 0; start < 6; ++start) {
      for (int blocks : {1, 4}) {
        optim::Stream a(21, 3, 9, static_cast<std::uint64_t>(n), static_cast<std::uint64_t>(start)), b = a;
        a.set_blocks_per_refill(blocks);
        if (start % 2) b.set_blocks_per_refill(blocks);
        for (int k = 0; k < start / 2; ++k) CHECK(a.bits() == b.bits());
        if (start % 2) CHECK(a.normal() == b.normal());  // leaves a spare
        std::vector<double> got(static_cast<std::size_t>(n) + 1, -7.0);
        b.normals(got.data(), n);
        for (int k = 0; k < n; ++k) {
          CAPTURE(n);
          CAPTURE(start);
          CAPTURE(blocks);
          CAPTURE(k);
          REQUIRE(got[k] == a.normal());
        }
        CHECK(got[n] == -7.0);  // nothing written past n
        CHECK(a.normal() == b.normal());
        for (int k = 0; k < 9; ++k) CHECK(a.bits() == b.bits());
      }
    }
  }
}
