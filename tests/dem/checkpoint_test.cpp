// Checkpoint loading against damaged files: random bit flips and 4-byte writes are refused as
// corrupt by the checksum; the same damage with the checksum recomputed (a file crafted to pass it)
// is refused by the index checks or, where it only changed a number, loads a state the engine can
// step. Nothing crashes (the suite runs under ASan and UBSan in CI).
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "helpers.hpp"
#include "tdk/core/error.hpp"
#include "tdk/io/study.hpp"

namespace tdk::dem {
namespace {

struct Case {
  Model m;
  State s;
};

// 27 spheres settling in a box with a floor and four side walls, CDT rolling (no aux history), 60 steps.
Case settled() {
  test::Scene sc;
  sc.gravity = {0, 0, -9.81};
  sc.cdt = true;
  sc.rolling_friction = 0.1;
  sc.dt = 5e-6;
  sc.lo = {-4e-3, -4e-3, 0};
  sc.hi = {4e-3, 4e-3, 12e-3};
  Case c{sc.model(true), {}};
  for (const auto& [p, n] : {std::pair{Vec3{-4e-3, 0, 0}, Vec3{1, 0, 0}},
                             {Vec3{4e-3, 0, 0}, Vec3{-1, 0, 0}},
                             {Vec3{0, -4e-3, 0}, Vec3{0, 1, 0}},
                             {Vec3{0, 4e-3, 0}, Vec3{0, -1, 0}}})
    c.m.walls.push_back(PlaneWall{"side", p, n, 0, {}});
  std::vector<ParticleInit> ps;
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i)
        ps.push_back({{(i - 1) * 2.05e-3 + 1e-5 * k, (j - 1) * 2.05e-3, 1.01e-3 + k * 2.02e-3}, 1e-3, 0, {}, {}});
  c.s = make_state(c.m, ps);
  EXPECT_TRUE(advance(c.m, c.s, 60));
  return c;
}

// The file with its checksum (the last 8 bytes: FNV-1a 64 of the rest) recomputed.
std::string reseal(std::string b) {
  const std::uint64_t h = io::fnv1a64(std::string_view(b).substr(0, b.size() - 8));
  std::memcpy(b.data() + b.size() - 8, &h, 8);
  return b;
}

// Damage: a bit flip or a 4-byte write at a random place of the payload (after magic and tag).
std::string damage(const std::string& good, std::mt19937_64& rng, bool word) {
  std::string b = good;
  std::uniform_int_distribution<std::size_t> at(16, b.size() - 9 - (word ? 3 : 0));
  const std::size_t k = at(rng);
  if (word) {
    const std::uint32_t v = static_cast<std::uint32_t>(rng());
    std::memcpy(b.data() + k, &v, 4);
  } else {
    b[k] = static_cast<char>(b[k] ^ (1 << (rng() % 8)));
  }
  return b;
}

TEST(Checkpoint, RefusesEveryDamagedFileAsCorrupt) {
  const Case c = settled();
  const std::string good = encode_checkpoint(c.s, 9);
  EXPECT_EQ(state_hash(decode_checkpoint(good, 9, c.m, "good")), state_hash(c.s));
  std::mt19937_64 rng(2024);
  for (int t = 0; t < 60; ++t) {
    const std::string bad = damage(good, rng, t % 2 == 1);
    if (bad == good) continue;  // a 4-byte write of the same bytes
    try {
      (void)decode_checkpoint(bad, 9, c.m, "bad.bin");
      ADD_FAILURE() << "damaged file " << t << " was accepted";
    } catch (const RuntimeError& e) {
      EXPECT_NE(std::string(e.what()).find("bad.bin: corrupt"), std::string::npos) << e.what();
    }
  }
  // Cut short, or with bytes added: refused too.
  EXPECT_THROW((void)decode_checkpoint(good.substr(0, good.size() / 2), 9, c.m, "cut"), RuntimeError);
  EXPECT_THROW((void)decode_checkpoint(good + "x", 9, c.m, "long"), RuntimeError);
  EXPECT_THROW((void)decode_checkpoint(good.substr(0, 12), 9, c.m, "stub"), RuntimeError);
}

TEST(Checkpoint, NeverUsesAnIndexOutOfRangeEvenWithAValidChecksum) {
  const Case c = settled();
  const std::string good = encode_checkpoint(c.s, 9);
  std::mt19937_64 rng(7);
  int refused = 0, loaded = 0;
  for (int t = 0; t < 300; ++t) {
    const std::string bad = reseal(damage(good, rng, t % 2 == 1));
    try {
      State s = decode_checkpoint(bad, 9, c.m, "crafted.bin");
      ++loaded;
      (void)advance(c.m, s, 3);  // a changed number only: the engine steps it (or stops on a non-finite value)
      (void)measure(c.m, s);
      (void)state_hash(s);
    } catch (const RuntimeError&) {
      ++refused;
    }
  }
  // Both kinds happen: damage in an index or a count is refused, damage in a value loads.
  EXPECT_GT(refused, 30);
  EXPECT_GT(loaded, 30);
}

TEST(Checkpoint, RefusesAStateThatDoesNotFitTheModel) {
  Case c = settled();
  // A particle of a material the study does not have, an id repeated, a neighbour out of range.
  const auto refused = [&](State s, const char* what) {
    try {
      (void)decode_checkpoint(encode_checkpoint(s, 9), 9, c.m, "f");
      ADD_FAILURE() << what << " was accepted";
    } catch (const RuntimeError& e) {
      EXPECT_NE(std::string(e.what()).find("corrupt"), std::string::npos) << e.what();
    }
  };
  State s = c.s;
  s.type[4] = 1;
  refused(s, "material 1");
  s = c.s;
  s.id[3] = s.id[5];
  refused(s, "a repeated id");
  s = c.s;
  ASSERT_FALSE(s.nl.j.empty());
  s.nl.j[0] = static_cast<std::uint32_t>(s.size());
  refused(s, "neighbour index n");
  s = c.s;
  s.nl.row[3] = s.nl.row[4] + 1;
  refused(s, "decreasing rows");
  s = c.s;
  s.nl.wall_mask[2] |= 1u << 20;
  refused(s, "a wall beyond the model's");
  s = c.s;
  s.nl.ovf_slot.push_back(0);
  refused(s, "an overflow list longer than its rows");
}

}  // namespace
}  // namespace tdk::dem
