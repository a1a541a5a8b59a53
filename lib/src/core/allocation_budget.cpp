#include "beamlqr/core/allocation_budget.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <optional>
#include <sstream>

#include "beamlqr/core/error.hpp"

namespace beamlqr {
namespace {

constexpr double kBytesPerGib = 1024.0 * 1024.0 * 1024.0;
constexpr int kGibDigits = 3;      // significant digits of the messages
constexpr int kMaxGibDigits = 17;  // enough to tell any two doubles apart

// The limit set by set_allocation_limit or a ScopedAllocationLimit; 0: none.
std::atomic<std::uint64_t> set_limit{0};

// `digits` significant digits; from 10^digits to 10^9 GiB as a whole number ("1490", not
// "1.49e+03").
std::string gib_text(ByteCount bytes, int digits) {
  const double gib = bytes.to_double() / kBytesPerGib;
  std::ostringstream text;
  if (bytes.saturated()) text << "more than ";
  if (gib >= std::pow(10.0, digits) && gib < 1e9) {
    const double unit = std::pow(10.0, std::floor(std::log10(gib)) - digits + 1);
    text << std::fixed << std::setprecision(0) << std::round(gib / unit) * unit;
  } else {
    text << std::setprecision(digits) << gib;
  }
  text << " GiB";
  return text.str();
}

// The first number of a cgroup limit file, or nothing for "max" (v2's "no limit"), a file
// that does not exist, or text that is not a number.
std::optional<std::uint64_t> read_limit_file(const std::string& path) {
  std::ifstream in(path);
  std::string text;
  if (!(in >> text)) return std::nullopt;
  std::uint64_t value = 0;
  const std::from_chars_result end = std::from_chars(text.data(), text.data() + text.size(), value);
  if (end.ec != std::errc() || end.ptr != text.data() + text.size()) return std::nullopt;
  return value;
}

// The smallest limit of the cgroup at `relative` below the mount `root` and of its ancestors
// (a parent's limit bounds its children).
std::optional<std::uint64_t> smallest_limit_up_from(const std::string& root, std::string relative,
                                                    const char* file) {
  std::optional<std::uint64_t> smallest;
  while (true) {
    if (const std::optional<std::uint64_t> value = read_limit_file(root + relative + "/" + file))
      smallest = std::min(smallest.value_or(*value), *value);
    const std::size_t slash = relative.find_last_of('/');
    if (relative == "/" || slash == std::string::npos) break;
    relative.erase(slash);
  }
  return smallest;
}

// The memory cgroup's limit from /proc/self/cgroup: "0::<path>" (v2, memory.max) or
// "<id>:<controllers with memory>:<path>" (v1, memory.limit_in_bytes). v1 writes "no limit"
// as a number near 2^63, larger than any machine, so it never decides.
std::optional<std::uint64_t> cgroup_limit() {
  std::ifstream in("/proc/self/cgroup");
  std::optional<std::uint64_t> smallest;
  for (std::string line; std::getline(in, line);) {
    const std::size_t first = line.find(':');
    const std::size_t second = first == std::string::npos ? first : line.find(':', first + 1);
    if (second == std::string::npos) continue;
    const std::string controllers = line.substr(first + 1, second - first - 1);
    const std::string path = line.substr(second + 1);
    std::optional<std::uint64_t> value;
    if (line.compare(0, first, "0") == 0 && controllers.empty()) {
      value = smallest_limit_up_from("/sys/fs/cgroup", path, "memory.max");
    } else if (("," + controllers + ",").find(",memory,") != std::string::npos) {
      value = smallest_limit_up_from("/sys/fs/cgroup/memory", path, "memory.limit_in_bytes");
    }
    if (value) smallest = std::min(smallest.value_or(*value), *value);
  }
  return smallest;
}

AllocationLimit compute_system_limit() {
  AllocationLimit limit{std::numeric_limits<std::uint64_t>::max(), "no known limit"};
  const auto consider = [&limit](std::uint64_t bytes, const char* source) {
    if (bytes > 0 && bytes < limit.bytes) limit = {bytes, source};
  };
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page_bytes = sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && page_bytes > 0)
    consider(ByteCount::array(pages, static_cast<std::uint64_t>(page_bytes)).bytes(),
             "the machine's physical memory; set_allocation_limit changes it");
  rlimit rl{};
  if (getrlimit(RLIMIT_AS, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY)
    consider(rl.rlim_cur, "the address-space limit RLIMIT_AS, ulimit -v");
  if (getrlimit(RLIMIT_DATA, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY)
    consider(rl.rlim_cur, "the data-segment limit RLIMIT_DATA, ulimit -d");
  if (const std::optional<std::uint64_t> cgroup = cgroup_limit())
    consider(*cgroup, "the memory cgroup's limit");
  return limit;
}

}  // namespace

ByteCount ByteCount::array(std::int64_t count, std::uint64_t object_bytes) {
  require(count >= 0, "ByteCount: a count of objects must be >= 0, got " + std::to_string(count));
  std::uint64_t bytes = 0;
  if (__builtin_mul_overflow(static_cast<std::uint64_t>(count), object_bytes, &bytes))
    return ByteCount(kSaturated);
  return ByteCount(bytes);
}

ByteCount ByteCount::doubles(std::int64_t count) { return array(count, sizeof(double)); }

ByteCount ByteCount::dense_matrix(std::int64_t rows, std::int64_t cols) {
  require(rows >= 0 && cols >= 0, "ByteCount: a matrix of " + std::to_string(rows) + " x " +
                                      std::to_string(cols) + " entries has a negative size");
  return doubles(rows) * static_cast<std::uint64_t>(cols);
}

ByteCount ByteCount::sparse_matrix(std::int64_t stored_entries, std::int64_t cols) {
  // Eigen::SparseMatrix<double, ColMajor, int>: values and inner indices, outer offsets.
  return array(stored_entries, sizeof(double) + sizeof(int)) + array(cols, sizeof(int)) +
         ByteCount(sizeof(int));
}

ByteCount ByteCount::from_double(double bytes) {
  require(!std::isnan(bytes) && bytes >= 0.0,
          "ByteCount: a byte count must be >= 0, got " + std::to_string(bytes));
  constexpr double kTwoToThe64 = 18446744073709551616.0;
  if (bytes >= kTwoToThe64) return ByteCount(kSaturated);
  return ByteCount(static_cast<std::uint64_t>(std::ceil(bytes)));
}

ByteCount ByteCount::operator+(ByteCount other) const noexcept {
  std::uint64_t sum = 0;
  if (__builtin_add_overflow(bytes_, other.bytes_, &sum)) return ByteCount(kSaturated);
  return ByteCount(sum);
}

ByteCount ByteCount::operator*(std::uint64_t factor) const noexcept {
  std::uint64_t product = 0;
  if (__builtin_mul_overflow(bytes_, factor, &product)) return ByteCount(kSaturated);
  return ByteCount(product);
}

ByteCount larger(ByteCount a, ByteCount b) noexcept { return a <= b ? b : a; }

std::string gib_text(ByteCount bytes) { return gib_text(bytes, kGibDigits); }

const AllocationLimit& system_allocation_limit() {
  static const AllocationLimit limit = compute_system_limit();
  return limit;
}

AllocationLimit allocation_limit() {
  const std::uint64_t bytes = set_limit.load();
  if (bytes == 0) return system_allocation_limit();
  return {bytes, "set by set_allocation_limit"};
}

void set_allocation_limit(std::uint64_t bytes) {
  require(bytes > 0, "set_allocation_limit: the limit must be > 0 bytes");
  set_limit.store(bytes);
}

void reset_allocation_limit() noexcept { set_limit.store(0); }

ScopedAllocationLimit::ScopedAllocationLimit(std::uint64_t bytes) : previous_(set_limit.load()) {
  set_allocation_limit(bytes);
}

ScopedAllocationLimit::~ScopedAllocationLimit() { set_limit.store(previous_); }

AllocationLimit allocation_limit_at_most(double limit_bytes, const std::string& field) {
  std::ostringstream message;
  message.precision(17);
  message << field << " must be > 0 bytes (+infinity for no limit of its own), got " << limit_bytes;
  require(!std::isnan(limit_bytes) && limit_bytes > 0.0, message.str());
  AllocationLimit limit = allocation_limit();
  const std::uint64_t own = std::max<std::uint64_t>(1, ByteCount::from_double(limit_bytes).bytes());
  if (own < limit.bytes) limit = {own, field};
  return limit;
}

AllocationError::AllocationError(const std::string& message, ByteCount requested,
                                 std::uint64_t limit_bytes)
    : std::invalid_argument(message), requested_(requested), limit_bytes_(limit_bytes) {}

void require_allocation(const std::string& what, ByteCount estimate, const AllocationLimit& limit) {
  if (estimate <= ByteCount(limit.bytes)) return;
  // Three digits, or as many as it takes for the estimate not to read as the limit.
  int digits = kGibDigits;
  while (digits < kMaxGibDigits &&
         gib_text(estimate, digits) == gib_text(ByteCount(limit.bytes), digits))
    ++digits;
  const std::string needs = estimate.saturated() ? "" : "an estimated ";
  throw AllocationError(what + ": needs " + needs + gib_text(estimate, digits) +
                            " of memory, above the allocation limit of " +
                            gib_text(ByteCount(limit.bytes), digits) + " (" + limit.source + ")",
                        estimate, limit.bytes);
}

}  // namespace beamlqr
