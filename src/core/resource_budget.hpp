// Work a case asks for, estimated before anything is allocated. A value inside its declared
// range can still ask for more than the machine has (80 GB for numerics.cells_across = 1e5) or
// for hours of set-up; such a case is refused at once, exit 2, naming the key and the reason.
#pragma once
#include <string>

namespace segflow {

class Case;

// Memory this process may use: the smaller of physical memory and the address-space and data
// limits (ulimit -v, -d), in bytes.
double usable_memory_bytes();

// Refuses (InputError at `key`) when `bytes` exceeds half of usable_memory_bytes(), leaving room
// for the solver's own work arrays. `what` names the structure ("streamtube grid and Jacobian").
void require_memory(const Case& c, const std::string& key, double bytes, const std::string& what);

// Refuses (InputError at `key`) when `count` exceeds `limit`; `advice` says how to get under it.
void require_at_most(const Case& c, const std::string& key, double count, double limit, const std::string& what,
                     const std::string& advice);

}  // namespace segflow
