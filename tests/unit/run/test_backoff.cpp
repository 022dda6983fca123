// hexapod-run --site's restart back-off: 0.5 s doubling to 30 s, back to 0.5 s after 60 s up.
#include "backoff.hpp"

#include <catch2/catch.hpp>

using hexapod::run::Backoff;

TEST_CASE("restart delays double up to the cap and reset after a healthy run", "[run]") {
  Backoff b;
  CHECK(b.onExit(0.1) == 0.5);
  CHECK(b.onExit(0.1) == 1.0);
  CHECK(b.onExit(59) == 2.0);  // not yet healthy
  for (int i = 0; i < 10; ++i) b.onExit(1);
  CHECK(b.onExit(1) == 30.0);
  CHECK(b.onExit(60) == 0.5);  // ran 60 s: healthy, start over
  CHECK(b.onExit(0.1) == 1.0);
  CHECK(b.restarts() == 16);  // 3 + 10 + 3 exits
}
