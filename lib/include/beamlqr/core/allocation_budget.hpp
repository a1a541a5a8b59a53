#pragma once
/// @file
/// Every large allocation is bounded before it is made: its size is estimated from the
/// formula of what will be allocated (ByteCount, which cannot wrap round), compared with one
/// process-wide limit (allocation_limit), and a request above it is refused by an
/// AllocationError that names the request, its estimate and the limit, in GiB.
///
/// The limit is the memory the process can be given at all (system_allocation_limit: the
/// physical memory, the address-space and data rlimits, the memory cgroup's limit), unless
/// the caller sets another (set_allocation_limit, ScopedAllocationLimit, or a study's
/// memory_limit_bytes). A request estimated above it could only end in std::bad_alloc or
/// the kernel's out-of-memory killer; one below it may still fail if the rest of the process
/// or the machine holds the memory: the check bounds one request, it does not reserve.
/// @code
///   beamlqr::require_allocation("mode table of 1001 x 400 doubles",
///                               beamlqr::ByteCount::dense_matrix(1001, 400));
///   const beamlqr::ScopedAllocationLimit cap(std::uint64_t{1} << 30);  // refuse above 1 GiB
/// @endcode

#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

namespace beamlqr {

/// A number of bytes whose sums and products saturate at 2^64 - 1 instead of wrapping round
/// (checked arithmetic): the estimate of a request too large to count is "more than 2^64
/// bytes", never a small number that passes the check.
class ByteCount {
 public:
  constexpr ByteCount() noexcept = default;
  constexpr explicit ByteCount(std::uint64_t bytes) noexcept : bytes_(bytes) {}

  /// `count` objects of `object_bytes` bytes each.
  /// @throws std::invalid_argument if count < 0 (a size computed wrongly upstream).
  [[nodiscard]] static ByteCount array(std::int64_t count, std::uint64_t object_bytes);
  /// `count` doubles.
  [[nodiscard]] static ByteCount doubles(std::int64_t count);
  /// A dense rows x cols matrix of doubles (Eigen::MatrixXd). @throws as array().
  [[nodiscard]] static ByteCount dense_matrix(std::int64_t rows, std::int64_t cols);
  /// A compressed sparse matrix of doubles (Eigen::SparseMatrix<double>): a double and an
  /// int index per stored entry, and cols + 1 int offsets. @throws as array().
  [[nodiscard]] static ByteCount sparse_matrix(std::int64_t stored_entries, std::int64_t cols);
  /// A byte count given as a double (a study's estimate): values >= 2^64 saturate.
  /// @throws std::invalid_argument if `bytes` is NaN or negative.
  [[nodiscard]] static ByteCount from_double(double bytes);

  [[nodiscard]] constexpr std::uint64_t bytes() const noexcept { return bytes_; }
  /// True when the count reached 2^64 - 1: the true size is at least that.
  [[nodiscard]] constexpr bool saturated() const noexcept { return bytes_ == kSaturated; }
  [[nodiscard]] double to_double() const noexcept { return static_cast<double>(bytes_); }

  [[nodiscard]] ByteCount operator+(ByteCount other) const noexcept;
  [[nodiscard]] ByteCount operator*(std::uint64_t factor) const noexcept;
  ByteCount& operator+=(ByteCount other) noexcept { return *this = *this + other; }
  [[nodiscard]] friend ByteCount operator*(std::uint64_t factor, ByteCount count) noexcept {
    return count * factor;
  }
  [[nodiscard]] friend constexpr bool operator<=(ByteCount a, ByteCount b) noexcept {
    return a.bytes_ <= b.bytes_;
  }
  [[nodiscard]] friend constexpr bool operator==(ByteCount a, ByteCount b) noexcept {
    return a.bytes_ == b.bytes_;
  }

 private:
  static constexpr std::uint64_t kSaturated = std::numeric_limits<std::uint64_t>::max();
  std::uint64_t bytes_ = 0;
};

/// The larger of two estimates (phases of a computation that are not alive together).
[[nodiscard]] ByteCount larger(ByteCount a, ByteCount b) noexcept;

/// `bytes` in GiB (2^30 bytes) with three significant digits, "21.4 GiB"; a saturated count
/// is "more than 1.72e+10 GiB".
[[nodiscard]] std::string gib_text(ByteCount bytes);

/// A limit and where it comes from, for the messages ("the physical memory", "RLIMIT_AS",
/// "set_allocation_limit", ...).
struct AllocationLimit {
  std::uint64_t bytes = std::numeric_limits<std::uint64_t>::max();
  std::string source;
};

/// The memory this process can be given at all, computed once: the smallest of the physical
/// memory (sysconf _SC_PHYS_PAGES x _SC_PAGE_SIZE), the soft RLIMIT_AS and RLIMIT_DATA
/// (ulimit -v, -d) and the limit of the process's memory cgroup and its ancestors (cgroup v2
/// memory.max, v1 memory.limit_in_bytes; read where /sys/fs/cgroup shows them).
[[nodiscard]] const AllocationLimit& system_allocation_limit();

/// The limit every check compares with by default: the value of set_allocation_limit, else
/// system_allocation_limit(). Thread-safe.
[[nodiscard]] AllocationLimit allocation_limit();

/// Sets the process-wide limit: lower to refuse early, higher to accept requests that will
/// swap. Thread-safe; checks running meanwhile see the old or the new limit.
/// @throws std::invalid_argument if bytes == 0.
void set_allocation_limit(std::uint64_t bytes);

/// Returns to system_allocation_limit(). Thread-safe.
void reset_allocation_limit() noexcept;

/// Sets the process-wide limit for its lifetime, then restores the previous one (tests, or a
/// caller that wants one computation bounded). Not for concurrent scopes on several threads.
class ScopedAllocationLimit {
 public:
  /// @throws std::invalid_argument if bytes == 0.
  explicit ScopedAllocationLimit(std::uint64_t bytes);
  ~ScopedAllocationLimit();
  ScopedAllocationLimit(const ScopedAllocationLimit&) = delete;
  ScopedAllocationLimit& operator=(const ScopedAllocationLimit&) = delete;

 private:
  std::uint64_t previous_;  // 0: no limit was set
};

/// The smaller of allocation_limit() and a caller's own `limit_bytes` (a study's
/// memory_limit_bytes: > 0, +infinity for none of its own), with `field` as the source when
/// it is the smaller: a run's own limit can lower the process-wide one, never raise it.
/// @throws std::invalid_argument naming `field` if limit_bytes is NaN or <= 0.
[[nodiscard]] AllocationLimit allocation_limit_at_most(double limit_bytes,
                                                       const std::string& field);

/// A request refused before anything is allocated: its estimate exceeds the allocation limit.
/// A std::invalid_argument, as every refusal of a request that cannot be served (the command
/// line's exit status 2; Python's beamlqr.AllocationError, a MemoryError and a ValueError).
class AllocationError : public std::invalid_argument {
 public:
  AllocationError(const std::string& message, ByteCount requested, std::uint64_t limit_bytes);
  [[nodiscard]] ByteCount requested() const noexcept { return requested_; }
  [[nodiscard]] std::uint64_t limit_bytes() const noexcept { return limit_bytes_; }

 private:
  ByteCount requested_;
  std::uint64_t limit_bytes_;
};

/// Refuses a request whose estimate exceeds `limit`, before it is allocated. `what` names the
/// request and its size ("fem::BeamModel: 16777216 elements (...)").
/// @throws AllocationError "<what>: needs an estimated E GiB of memory, above the allocation
///         limit of L GiB (<limit.source>)", E and L with the digits that tell them apart.
void require_allocation(const std::string& what, ByteCount estimate,
                        const AllocationLimit& limit = allocation_limit());

}  // namespace beamlqr
