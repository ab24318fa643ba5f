// Keyword tables: typed getters, defaults and the unknown-key error.
#include <doctest/doctest.h>

#include "core/base/error.hpp"
#include "core/base/params.hpp"

using hemo::Params;

TEST_CASE("getters, defaults and types") {
  Params p("thing");
  p.set("a", 2.5);
  p.set("n", 3.0);
  p.set("flag", true);
  p.set("name", std::string("water"));
  p.set("box", std::vector<double>{1, 2, 3});
  CHECK(p.number("a") == 2.5);
  CHECK(p.integer("n") == 3);
  CHECK(p.boolean("flag", false));
  CHECK(p.string("name") == "water");
  CHECK(p.numbers("box", 3)[2] == 3);
  CHECK(p.number("missing", 7.0) == 7.0);
  CHECK_NOTHROW(p.checkAllUsed());
  CHECK_THROWS_WITH_AS(p.integer("a"), "thing: key 'a' must be an integer", hemo::Error);
  CHECK_THROWS_WITH_AS(p.number("name"), "thing: key 'name' must be a number", hemo::Error);
  CHECK_THROWS_WITH_AS(p.numbers("box", 2), doctest::Contains("a list of 2 numbers"), hemo::Error);
  CHECK_THROWS_WITH_AS(p.number("absent"), "thing: missing required key 'absent'", hemo::Error);
}

TEST_CASE("an unknown key names itself and the accepted keys") {
  Params p("Simulation");
  p.set("dt", 0.01);
  p.set("sede", 3.0);
  p.number("dt", 0.005);
  p.integer("seed", 1);
  CHECK_THROWS_WITH_AS(p.checkAllUsed(),
                       "Simulation: unknown key 'sede' (accepted: dt, seed)", hemo::Error);
}
