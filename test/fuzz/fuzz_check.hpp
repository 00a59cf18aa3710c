// What the fuzz targets share: stopping with a message when a property a user relies on breaks.
#pragma once

#include <cstdio>
#include <cstdlib>

namespace nps::fuzz {

// Aborts with 'property' when 'holds' is false: libFuzzer then keeps the input as a crash, so a
// broken promise of the API is a finding like a sanitizer report.
inline void require(bool holds, const char* property) {
  if (holds) return;
  std::fprintf(stderr, "fuzz property broken: %s\n", property);
  std::abort();
}

}  // namespace nps::fuzz
