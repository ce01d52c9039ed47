// SPDX-License-Identifier: MIT
#include "fling/core/limits.hpp"

#include <unistd.h>

#include <cstdio>

#include "fling/core/error.hpp"

namespace fling {
namespace {

std::string gigabytes(double bytes) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g GB", bytes / 1e9);
  return buffer;
}

}  // namespace

std::int64_t physical_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page = ::sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return std::int64_t{1} << 40;
  return static_cast<std::int64_t>(pages) * page;
}

void check_count(std::int64_t count, std::int64_t max, const std::string& file, const std::string& field,
                 const std::string& value, const std::string& what) {
  FLING_CHECK(count >= 0, file, field, value, what, " must not be negative");
  FLING_CHECK(count <= max, file, field, value, what, " is ", count, ", more than the ", max, " fling supports");
}

void check_memory(double bytes, const std::string& file, const std::string& field, const std::string& value,
                  const std::string& what) {
  const double available = static_cast<double>(physical_memory_bytes());
  FLING_CHECK(bytes >= 0 && bytes <= available, file, field, value, what, " needs about ", gigabytes(bytes),
              ", more than this machine's ", gigabytes(available), " of memory");
}

}  // namespace fling
