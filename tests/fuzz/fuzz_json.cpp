// fuzz_json.cpp - libFuzzer target: wt::parseJson on arbitrary text (depth
// limit, numbers, escapes, surrogates), and a round trip through JsonWriter
// for strings it accepted. The threshold CLI's fix-list reader lives inside
// engine/cli/cmd_threshold.cpp (it reads a file and needs a label image), so
// it is covered by the node bad-input tests instead; its parsing is this one.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "wholetone/core/json.h"

namespace {
// Re-encodes a parsed value; parsing that again must give the same text.
void write(wt::JsonWriter& w, const wt::JsonValue& v) {
  using T = wt::JsonValue::Type;
  switch (v.type) {
    case T::Null: w.null(); break;
    case T::Bool: w.value(v.boolean); break;
    case T::Number: w.value(v.number); break;
    case T::String: w.value(v.string); break;
    case T::Array:
      w.beginArray();
      for (const auto& e : v.array) write(w, e);
      w.endArray();
      break;
    case T::Object:
      w.beginObject();
      for (const auto& kv : v.object) {
        w.key(kv.first);
        write(w, kv.second);
      }
      w.endObject();
      break;
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  auto parsed = wt::parseJson(text, 1 << 16);
  if (!parsed) {
    if (parsed.status().message().empty()) abort();
    return 0;
  }
  wt::JsonWriter w1;
  write(w1, parsed.value());
  auto again = wt::parseJson(w1.str(), 1 << 20);
  if (!again) abort();  // our own output must parse
  wt::JsonWriter w2;
  write(w2, again.value());
  if (w1.str() != w2.str()) abort();
  return 0;
}
