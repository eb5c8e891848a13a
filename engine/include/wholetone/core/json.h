// json.h - a small JSON writer and parser for reports, graph dumps, fix
// lists and settings files.
//
// Writer: builds compact text; numbers are printed with %.17g-style shortest
// round-trip formatting ("%.10g" for doubles meant for people; see
// JsonWriter::number), NaN/Inf are written as null. Parser: RFC 8259 values,
// depth limit 64, input limit set by the caller; errors name the byte offset.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "wholetone/core/status.h"

namespace wt {

class JsonWriter {
 public:
  JsonWriter& beginObject();
  JsonWriter& endObject();
  JsonWriter& beginArray();
  JsonWriter& endArray();
  JsonWriter& key(const std::string& k);
  JsonWriter& value(const std::string& s);
  JsonWriter& value(const char* s) { return value(std::string(s)); }
  JsonWriter& value(double d);
  JsonWriter& value(int v) { return value(int64_t(v)); }
  JsonWriter& value(int64_t v);
  JsonWriter& value(bool b);
  JsonWriter& null();
  JsonWriter& raw(const std::string& json);  // an already-encoded value
  const std::string& str() const { return out_; }

 private:
  void separate();
  std::string out_;
  std::vector<bool> first_;  // per open container: no element yet
  bool afterKey_ = false;
};

std::string jsonEscape(const std::string& s);  // with the quotes

struct JsonValue {
  enum class Type { Null, Bool, Number, String, Array, Object };
  Type type = Type::Null;
  bool boolean = false;
  double number = 0;
  std::string string;
  std::vector<JsonValue> array;
  std::vector<std::pair<std::string, JsonValue>> object;  // in file order

  bool isNull() const { return type == Type::Null; }
  bool isNumber() const { return type == Type::Number; }
  bool isString() const { return type == Type::String; }
  bool isArray() const { return type == Type::Array; }
  bool isObject() const { return type == Type::Object; }
  const JsonValue* find(const std::string& key) const;  // objects only
};

Result<JsonValue> parseJson(const std::string& text, size_t maxBytes = 64u << 20);

}  // namespace wt
