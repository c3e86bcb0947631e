#include "core/resource_budget.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/case.hpp"

namespace segflow {

namespace {

std::string sci(double v) {  // 2-3 significant digits: 64, 640, 3.9e+07
  char b[32];
  std::snprintf(b, sizeof b, v >= 1e5 ? "%.2g" : "%.3g", v);
  return b;
}

double limit_of(int resource) {
  rlimit r{};
  if (getrlimit(resource, &r) != 0 || r.rlim_cur == RLIM_INFINITY) return INFINITY;
  return static_cast<double>(r.rlim_cur);
}

}  // namespace

double usable_memory_bytes() {
  const double phys = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGESIZE));
  return std::min({phys > 0 ? phys : INFINITY, limit_of(RLIMIT_AS), limit_of(RLIMIT_DATA)});
}

void require_memory(const Case& c, const std::string& key, double bytes, const std::string& what) {
  const double budget = 0.5 * usable_memory_bytes();
  if (bytes <= budget) return;
  c.fail(key, "the " + what + " would need about " + sci(bytes / 1e9) + " GB, more than half of the " +
                  sci(2.0 * budget / 1e9) + " GB this machine (or its ulimit) allows; choose a smaller value");
}

void require_at_most(const Case& c, const std::string& key, double count, double limit, const std::string& what,
                     const std::string& advice) {
  if (count <= limit) return;
  c.fail(key, "this asks for about " + sci(count) + " " + what + "; at most " + sci(limit) + " are supported (" + advice +
                  ")");
}

}  // namespace segflow
