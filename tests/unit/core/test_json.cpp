// core/json.h: writer and parser round trip; malformed input is refused.
#include <cmath>
#include <cstring>

#include "test_support.h"
#include "wholetone/core/json.h"

using namespace wt;

TEST_CASE("JSON writer and parser round trip; malformed input is rejected", "[json]") {
  JsonWriter w;
  w.beginObject().key("a").value(1).key("s").value("x\"y\n").key("arr").beginArray();
  w.value(0.1).value(true).null().endArray().endObject();
  auto v = parseJson(w.str());
  REQUIRE(v.isOk());
  CHECK(v.value().find("a")->number == 1);
  CHECK(v.value().find("s")->string == "x\"y\n");
  CHECK(v.value().find("arr")->array.size() == 3);
  CHECK(v.value().find("arr")->array[0].number == 0.1);
  for (const char* bad : {"", "{", "[1,]", "{\"a\":}", "nul", "\"\\q\"", "1 2", "[1e999]"})
    CHECK_FALSE(parseJson(bad).isOk());
  std::string deep(100, '[');
  CHECK_FALSE(parseJson(deep).isOk());
}
