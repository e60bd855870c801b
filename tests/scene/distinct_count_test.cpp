// Tests of DistinctCount: the count of distinct positions it gives, in runs through a temporary
// file or in memory, is the number of positions weld_vertices leaves, for every input.
#include "scene/distinct_count.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <system_error>
#include <vector>

#include "harness/test.h"
#include "scene/mesh_file.h"

namespace {

// What a plain load counts: the positions weld_vertices leaves.
std::size_t welded(const std::vector<rt::Point3>& positions) {
  rt::MeshData mesh;
  mesh.positions = positions;
  rt::weld_vertices(mesh);
  return mesh.positions.size();
}

// `positions` through a DistinctCount of runs of `run` (in the file when `may_spill`).
std::size_t counted(const std::vector<rt::Point3>& positions, std::size_t run, bool may_spill,
                    std::size_t* runs = nullptr,
                    std::size_t merge = rt::DistinctCount::kMergePositions) {
  rt::DistinctCount c;
  c.reset(run, may_spill, 0, merge);
  for (const rt::Point3& p : positions) c.add(p);
  CHECK_EQ(c.added(), positions.size());
  const std::size_t n = c.count();
  CHECK(!c.error());
  if (runs) *runs = c.runs_in_file();
  return n;
}

// Coordinates that welding must tell apart or not: both zeros, NaNs of other payloads and
// signs (each equal to none), subnormals, infinities, and neighbours of one another.
std::vector<double> coordinates() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return {0.0,
          -0.0,
          1.0,
          -1.0,
          std::nextafter(1.0, 2.0),
          nan,
          -nan,
          std::bit_cast<double>(std::bit_cast<std::uint64_t>(nan) | 0x1234),
          std::numeric_limits<double>::denorm_min(),
          -std::numeric_limits<double>::denorm_min(),
          2 * std::numeric_limits<double>::denorm_min(),
          std::numeric_limits<double>::infinity(),
          -std::numeric_limits<double>::infinity(),
          1e30};
}

// `n` positions drawn (seeded) from coordinates(): many repeats; a NaN in about one in five.
std::vector<rt::Point3> random_positions(std::size_t n, std::uint32_t seed) {
  const std::vector<double> c = coordinates();
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, c.size() - 1);
  std::vector<rt::Point3> out;
  for (std::size_t i = 0; i < n; ++i) out.push_back({c[pick(rng)], c[pick(rng)], c[pick(rng)]});
  return out;
}

}  // namespace

TEST(DistinctCount, EmptyCountsNone) {
  for (const bool spill : {true, false}) {
    CHECK_EQ(counted({}, 1, spill), std::size_t{0});
    CHECK_EQ(counted({}, 5, spill), std::size_t{0});
  }
}

// -0.0 and 0.0 are one position; each position with a NaN is its own, even repeated.
TEST(DistinctCount, ZerosOneNansEach) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<rt::Point3> positions = {
      {0.0, 0.0, 0.0}, {-0.0, 0.0, -0.0}, {nan, 0, 0}, {nan, 0, 0}, {0, 0, nan}, {-0.0, -0.0, -0.0}};
  CHECK_EQ(welded(positions), std::size_t{4});
  for (std::size_t run = 1; run <= 7; ++run) {
    TEST_CONTEXT("run " << run);
    CHECK_EQ(counted(positions, run, true), std::size_t{4});
    CHECK_EQ(counted(positions, run, false), std::size_t{4});
  }
}

// The three places the weld rule is applied agree, case by case: weld_vertices (a plain
// load), weld_in_place (a stand-in that began to fold part way) and DistinctCount (one that
// folds from its start). Both zeros are one; each NaN is its own, whatever its payload and
// however often it comes; subnormals and infinities are positions as any other.
TEST(DistinctCount, WeldRuleAgreesEverywhere) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double payload = std::bit_cast<double>(std::bit_cast<std::uint64_t>(nan) | 0x1234);
  const double tiny = std::numeric_limits<double>::denorm_min();
  const double inf = std::numeric_limits<double>::infinity();
  const struct {
    std::vector<rt::Point3> positions;
    std::size_t distinct;
  } cases[] = {
      {{{0.0, 0.0, 0.0}, {-0.0, 0.0, 0.0}, {0.0, -0.0, -0.0}}, 1},
      {{{nan, 0, 0}, {nan, 0, 0}, {payload, 0, 0}, {0, -nan, 0}}, 4},
      {{{payload, 1, 1}, {payload, 1, 1}}, 2},
      {{{tiny, 0, 0}, {tiny, -0.0, 0}, {-tiny, 0, 0}, {2 * tiny, 0, 0}, {0, 0, 0}}, 4},
      {{{inf, 0, 0}, {inf, -0.0, 0}, {-inf, 0, 0}, {inf, inf, inf}, {inf, inf, inf}}, 3},
      {{{1, 2, 3}, {1, 2, 3}, {nan, 2, 3}, {-0.0, tiny, -inf}, {0.0, tiny, -inf}}, 3},
  };
  for (const auto& c : cases) {
    TEST_CONTEXT("case of " << c.positions.size() << " first x " << c.positions[0].x);
    CHECK_EQ(welded(c.positions), c.distinct);
    std::vector<rt::Point3> in_place = c.positions;
    const std::size_t nans = rt::weld_in_place(in_place);
    CHECK_EQ(nans + in_place.size(), c.distinct);
    for (const rt::Point3& p : in_place) {
      CHECK(!rt::has_nan(p));
      // Every zero welded is +0.0.
      CHECK(!std::signbit(p.x) || p.x != 0.0);
      CHECK(!std::signbit(p.y) || p.y != 0.0);
      CHECK(!std::signbit(p.z) || p.z != 0.0);
    }
    for (const std::size_t run : {1, 2, 100}) {
      CHECK_EQ(counted(c.positions, run, true), c.distinct);
      CHECK_EQ(counted(c.positions, run, false), c.distinct);
    }
  }
}

// Random positions with many repeats, in runs of 1 to 7 and of more than all of them, through
// the file and in memory: the count weld_vertices gives, every time.
TEST(DistinctCount, SameAsWeldVertices) {
  for (const std::size_t n : {1, 2, 3, 7, 50, 400, 3000}) {
    for (std::uint32_t seed = 1; seed <= 3; ++seed) {
      const std::vector<rt::Point3> positions = random_positions(n, seed);
      const std::size_t expected = welded(positions);
      for (const std::size_t run : {1, 2, 3, 4, 5, 6, 7, 64, 10000}) {
        TEST_CONTEXT("n " << n << " seed " << seed << " run " << run);
        std::size_t runs = 0;
        CHECK_EQ(counted(positions, run, true, &runs), expected);
        // Every full run went to the file; what is left of the last one stayed in memory.
        std::size_t without_nan = 0;
        for (const rt::Point3& p : positions) without_nan += p == p ? 1 : 0;
        CHECK_EQ(runs, without_nan / run);
        CHECK_EQ(counted(positions, run, false, &runs), expected);
        CHECK_EQ(runs, std::size_t{0});
      }
    }
  }
}

// A run is at least the room it is given: a mesh whose positions fit stays in memory.
TEST(DistinctCount, RoomKeepsRunsInMemory) {
  const std::vector<rt::Point3> positions = random_positions(500, 9);
  rt::DistinctCount c;
  c.reset(4, true, 500 * sizeof(rt::Point3));
  for (const rt::Point3& p : positions) c.add(p);
  CHECK_EQ(c.count(), welded(positions));
  CHECK_EQ(c.runs_in_file(), std::size_t{0});
}

// Runs larger than their share of the merge's buffers are read back a share at a time: from
// one position a read (a share of 0 made 1) to a few.
TEST(DistinctCount, RunsReadBackInShares) {
  std::vector<rt::Point3> positions;
  std::mt19937 rng(4);
  std::uniform_int_distribution<int> pick(0, 2000);
  for (int i = 0; i < 20000; ++i) positions.push_back({double(pick(rng)), 0.5, -0.0});
  const std::size_t expected = welded(positions);
  for (const std::size_t merge : {1, 10, 100, 1000}) {
    TEST_CONTEXT("merge " << merge);
    std::size_t runs = 0;
    CHECK_EQ(counted(positions, 100, true, &runs, merge), expected);
    CHECK_EQ(runs, std::size_t{200});
  }
}

// A read of the file that fails, at the first refill of a run or in the middle of the merge
// (runs of 10 read back a few positions at a time), gives 0 and the system's reason (EIO, as
// the seam fails it); once every read succeeds, the count is weld_vertices' again.
TEST(DistinctCount, FailedReadBackGivesTheReason) {
  const std::vector<rt::Point3> positions = random_positions(100, 5);
  std::size_t runs = 0;
  std::size_t reads = 0;
  for (; reads < 1000; ++reads) {
    TEST_CONTEXT("reads " << reads);
    rt::DistinctCount c;
    c.reset(10, true, 0, 20);
    c.fail_after_reads(reads);
    for (const rt::Point3& p : positions) c.add(p);
    runs = c.runs_in_file();
    const std::size_t n = c.count();
    if (!c.error()) {
      CHECK_EQ(n, welded(positions));
      break;
    }
    CHECK_EQ(n, std::size_t{0});
    CHECK_EQ(*c.error(), std::make_error_code(std::errc::io_error).message());
  }
  // Each run is read at least once, and some more than once: failures in the merge too.
  CHECK(runs > 1);
  CHECK(reads > runs);
  CHECK(reads < 1000);
}
