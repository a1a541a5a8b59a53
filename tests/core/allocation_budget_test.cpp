// The allocation budget: byte counts that saturate instead of wrapping, the process-wide
// limit and its overrides, and the refusal's type and message. Every count here is exact
// integer arithmetic, so the checks are equalities.
#include "beamlqr/core/allocation_budget.hpp"

#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

namespace {

using beamlqr::AllocationError;
using beamlqr::AllocationLimit;
using beamlqr::ByteCount;
using Catch::Contains;

constexpr std::uint64_t kGib = std::uint64_t{1} << 30;
constexpr std::uint64_t kMaxBytes = std::numeric_limits<std::uint64_t>::max();

}  // namespace

TEST_CASE("ByteCount counts objects exactly and saturates instead of wrapping", "[core]") {
  CHECK(ByteCount::doubles(3).bytes() == 24);
  CHECK(ByteCount::array(5, 16).bytes() == 80);
  CHECK(ByteCount::dense_matrix(1000, 2000).bytes() == 16'000'000);
  // Values and inner indices (8 + 4 bytes per entry) and cols + 1 int offsets.
  CHECK(ByteCount::sparse_matrix(10, 4).bytes() == 10 * 12 + 5 * 4);
  CHECK((ByteCount(7) + ByteCount(8)).bytes() == 15);
  CHECK((3 * ByteCount(7)).bytes() == 21);
  CHECK(beamlqr::larger(ByteCount(3), ByteCount(9)).bytes() == 9);
  CHECK_FALSE(ByteCount::doubles(3).saturated());

  // 2^32 x 2^32 doubles = 2^67 bytes: wraps to 0 in plain uint64 arithmetic.
  const std::int64_t two_to_32 = std::int64_t{1} << 32;
  CHECK(ByteCount::dense_matrix(two_to_32, two_to_32).saturated());
  CHECK(ByteCount::array(std::numeric_limits<std::int64_t>::max(), 3).saturated());
  CHECK((ByteCount(kMaxBytes - 1) + ByteCount(5)).saturated());
  CHECK((ByteCount(kMaxBytes / 2 + 1) * 2).saturated());
  // Once saturated, adding or multiplying never brings it back below.
  CHECK((ByteCount(kMaxBytes) + ByteCount(1)).bytes() == kMaxBytes);
  CHECK((ByteCount(kMaxBytes) * 2).bytes() == kMaxBytes);

  CHECK_THROWS_AS(ByteCount::array(-1, 8), std::invalid_argument);
  CHECK_THROWS_WITH(ByteCount::dense_matrix(-2, 3), Contains("-2 x 3"));
}

TEST_CASE("ByteCount::from_double rounds up and saturates at 2^64", "[core]") {
  CHECK(ByteCount::from_double(2.5).bytes() == 3);
  CHECK(ByteCount::from_double(0.0).bytes() == 0);
  CHECK(ByteCount::from_double(1e30).saturated());
  CHECK(ByteCount::from_double(std::numeric_limits<double>::infinity()).saturated());
  CHECK_THROWS_AS(ByteCount::from_double(std::nan("")), std::invalid_argument);
  CHECK_THROWS_AS(ByteCount::from_double(-1.0), std::invalid_argument);
}

TEST_CASE("gib_text gives three significant digits of GiB", "[core]") {
  CHECK(beamlqr::gib_text(ByteCount(kGib)) == "1 GiB");
  CHECK(beamlqr::gib_text(ByteCount(3 * kGib / 2)) == "1.5 GiB");
  CHECK(beamlqr::gib_text(ByteCount(10'000'000'000)) == "9.31 GiB");  // 9.3132... GiB
  CHECK(beamlqr::gib_text(ByteCount(1493 * kGib)) == "1490 GiB");
  CHECK(beamlqr::gib_text(ByteCount(999 * kGib)) == "999 GiB");
  CHECK(beamlqr::gib_text(ByteCount(1024)) == "9.54e-07 GiB");
  // 2^64 bytes = 2^34 GiB = 1.718e10 GiB.
  CHECK(beamlqr::gib_text(ByteCount(kMaxBytes)) == "more than 1.72e+10 GiB");
}

TEST_CASE("require_allocation refuses above the limit with both numbers in GiB", "[core]") {
  const AllocationLimit limit{kGib, "a test limit"};
  CHECK_NOTHROW(beamlqr::require_allocation("a table", ByteCount(kGib), limit));
  try {
    beamlqr::require_allocation("a table of 3 x 2^29 bytes", ByteCount(3 * kGib / 2), limit);
    FAIL("no AllocationError");
  } catch (const AllocationError& error) {
    CHECK(std::string(error.what()) ==
          "a table of 3 x 2^29 bytes: needs an estimated 1.5 GiB of memory, above the "
          "allocation limit of 1 GiB (a test limit)");
    CHECK(error.requested().bytes() == 3 * kGib / 2);
    CHECK(error.limit_bytes() == kGib);
  }
  // A bad-input refusal: every caller that maps std::invalid_argument to "bad input" (the
  // command line's exit status 2) treats it so.
  CHECK_THROWS_AS(beamlqr::require_allocation("x", ByteCount(kGib + 1), limit),
                  std::invalid_argument);
  // One byte above 1 GiB is 1 + 9.3e-10 GiB: ten digits tell it from the limit.
  CHECK_THROWS_WITH(beamlqr::require_allocation("x", ByteCount(kGib + 1), limit),
                    Contains("estimated 1.000000001 GiB") && Contains("limit of 1 GiB"));
  CHECK_THROWS_WITH(beamlqr::require_allocation("x", ByteCount(kMaxBytes), limit),
                    Contains("x: needs more than 1.72e+10 GiB of memory"));
}

TEST_CASE("the system limit is at most the physical memory", "[core]") {
  const AllocationLimit& system = beamlqr::system_allocation_limit();
  const std::uint64_t physical = static_cast<std::uint64_t>(sysconf(_SC_PHYS_PAGES)) *
                                 static_cast<std::uint64_t>(sysconf(_SC_PAGE_SIZE));
  CHECK(system.bytes > 0);
  CHECK(system.bytes <= physical);
  CHECK_FALSE(system.source.empty());
}

TEST_CASE("set_allocation_limit and ScopedAllocationLimit override the system limit", "[core]") {
  const AllocationLimit before = beamlqr::allocation_limit();
  {
    const beamlqr::ScopedAllocationLimit outer(1000);
    CHECK(beamlqr::allocation_limit().bytes == 1000);
    CHECK_THAT(beamlqr::allocation_limit().source, Contains("set_allocation_limit"));
    // The default argument of require_allocation is the process-wide limit.
    CHECK_THROWS_AS(beamlqr::require_allocation("1001 bytes", ByteCount(1001)), AllocationError);
    CHECK_NOTHROW(beamlqr::require_allocation("1000 bytes", ByteCount(1000)));
    {
      const beamlqr::ScopedAllocationLimit inner(10);
      CHECK(beamlqr::allocation_limit().bytes == 10);
    }
    CHECK(beamlqr::allocation_limit().bytes == 1000);
  }
  CHECK(beamlqr::allocation_limit().bytes == before.bytes);
  CHECK(beamlqr::allocation_limit().source == before.source);

  beamlqr::set_allocation_limit(123);
  CHECK(beamlqr::allocation_limit().bytes == 123);
  beamlqr::reset_allocation_limit();
  CHECK(beamlqr::allocation_limit().bytes == beamlqr::system_allocation_limit().bytes);
  CHECK_THROWS_WITH(beamlqr::set_allocation_limit(0), Contains("must be > 0"));
  CHECK_THROWS_AS(beamlqr::ScopedAllocationLimit(0), std::invalid_argument);
}

TEST_CASE("allocation_limit_at_most lowers the process-wide limit, never raises it", "[core]") {
  const beamlqr::ScopedAllocationLimit process(kGib);
  const AllocationLimit none_of_its_own =
      beamlqr::allocation_limit_at_most(std::numeric_limits<double>::infinity(), "spec.limit");
  CHECK(none_of_its_own.bytes == kGib);
  CHECK_THAT(none_of_its_own.source, Contains("set_allocation_limit"));
  const AllocationLimit lower = beamlqr::allocation_limit_at_most(1e6, "spec.limit");
  CHECK(lower.bytes == 1'000'000);
  CHECK(lower.source == "spec.limit");
  CHECK(beamlqr::allocation_limit_at_most(1e12, "spec.limit").bytes == kGib);
  for (const double bad : {0.0, -1.0, std::nan("")}) {
    CAPTURE(bad);
    CHECK_THROWS_WITH(beamlqr::allocation_limit_at_most(bad, "spec.limit"),
                      Contains("spec.limit must be > 0 bytes"));
  }
}
