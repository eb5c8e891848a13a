// json.cpp - see json.h.
#include "wholetone/core/json.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace wt {

void JsonWriter::separate() {
  if (afterKey_) {
    afterKey_ = false;
    return;
  }
  if (!first_.empty()) {
    if (!first_.back()) out_ += ',';
    first_.back() = false;
  }
}
JsonWriter& JsonWriter::beginObject() {
  separate();
  out_ += '{';
  first_.push_back(true);
  return *this;
}
JsonWriter& JsonWriter::endObject() {
  out_ += '}';
  first_.pop_back();
  return *this;
}
JsonWriter& JsonWriter::beginArray() {
  separate();
  out_ += '[';
  first_.push_back(true);
  return *this;
}
JsonWriter& JsonWriter::endArray() {
  out_ += ']';
  first_.pop_back();
  return *this;
}
JsonWriter& JsonWriter::key(const std::string& k) {
  separate();
  out_ += jsonEscape(k);
  out_ += ':';
  afterKey_ = true;
  return *this;
}
JsonWriter& JsonWriter::value(const std::string& s) {
  separate();
  out_ += jsonEscape(s);
  return *this;
}
JsonWriter& JsonWriter::value(double d) {
  separate();
  if (!std::isfinite(d)) {
    out_ += "null";
    return *this;
  }
  // Shortest of %.15g / %.17g that round-trips, so files stay readable.
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.15g", d);
  if (std::strtod(buf, nullptr) != d) std::snprintf(buf, sizeof buf, "%.17g", d);
  out_ += buf;
  return *this;
}
JsonWriter& JsonWriter::value(int64_t v) {
  separate();
  out_ += std::to_string(v);
  return *this;
}
JsonWriter& JsonWriter::value(bool b) {
  separate();
  out_ += b ? "true" : "false";
  return *this;
}
JsonWriter& JsonWriter::null() {
  separate();
  out_ += "null";
  return *this;
}
JsonWriter& JsonWriter::raw(const std::string& json) {
  separate();
  out_ += json;
  return *this;
}

std::string jsonEscape(const std::string& s) {
  std::string o = "\"";
  for (unsigned char c : s) {
    switch (c) {
      case '"': o += "\\\""; break;
      case '\\': o += "\\\\"; break;
      case '\n': o += "\\n"; break;
      case '\r': o += "\\r"; break;
      case '\t': o += "\\t"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          o += buf;
        } else {
          o += char(c);
        }
    }
  }
  o += '"';
  return o;
}

const JsonValue* JsonValue::find(const std::string& key) const {
  if (type != Type::Object) return nullptr;
  for (const auto& kv : object)
    if (kv.first == key) return &kv.second;
  return nullptr;
}

namespace {

class Parser {
 public:
  explicit Parser(const std::string& t) : t_(t) {}
  Status parse(JsonValue& out) {
    WT_RETURN_IF_ERROR(parseValue(out, 0));
    skipWs();
    if (pos_ != t_.size()) return fail("unexpected text after the JSON value");
    return Status::ok();
  }

 private:
  Status fail(const std::string& what) {
    return badData("invalid JSON at byte " + std::to_string(pos_) + ": " + what);
  }
  void skipWs() {
    while (pos_ < t_.size() &&
           (t_[pos_] == ' ' || t_[pos_] == '\n' || t_[pos_] == '\r' || t_[pos_] == '\t'))
      ++pos_;
  }
  bool literal(const char* word) {
    size_t n = std::char_traits<char>::length(word);
    if (t_.compare(pos_, n, word) == 0) {
      pos_ += n;
      return true;
    }
    return false;
  }
  Status parseValue(JsonValue& v, int depth) {
    if (depth > 64) return fail("nesting deeper than 64");
    skipWs();
    if (pos_ >= t_.size()) return fail("unexpected end of input");
    char c = t_[pos_];
    if (c == '{') return parseObject(v, depth);
    if (c == '[') return parseArray(v, depth);
    if (c == '"') {
      v.type = JsonValue::Type::String;
      return parseString(v.string);
    }
    if (literal("true")) {
      v.type = JsonValue::Type::Bool;
      v.boolean = true;
      return Status::ok();
    }
    if (literal("false")) {
      v.type = JsonValue::Type::Bool;
      return Status::ok();
    }
    if (literal("null")) {
      v.type = JsonValue::Type::Null;
      return Status::ok();
    }
    if (c == '-' || (c >= '0' && c <= '9')) return parseNumber(v);
    return fail(std::string("unexpected character '") + c + "'");
  }
  Status parseNumber(JsonValue& v) {
    size_t start = pos_;
    if (t_[pos_] == '-') ++pos_;
    auto digits = [&] {
      size_t s = pos_;
      while (pos_ < t_.size() && t_[pos_] >= '0' && t_[pos_] <= '9') ++pos_;
      return pos_ > s;
    };
    if (!digits()) return fail("malformed number");
    if (pos_ < t_.size() && t_[pos_] == '.') {
      ++pos_;
      if (!digits()) return fail("malformed number");
    }
    if (pos_ < t_.size() && (t_[pos_] == 'e' || t_[pos_] == 'E')) {
      ++pos_;
      if (pos_ < t_.size() && (t_[pos_] == '+' || t_[pos_] == '-')) ++pos_;
      if (!digits()) return fail("malformed number");
    }
    v.type = JsonValue::Type::Number;
    v.number = std::strtod(t_.substr(start, pos_ - start).c_str(), nullptr);
    if (!std::isfinite(v.number)) return fail("number out of range");
    return Status::ok();
  }
  static void appendUtf8(std::string& s, uint32_t cp) {
    if (cp < 0x80) {
      s += char(cp);
    } else if (cp < 0x800) {
      s += char(0xC0 | (cp >> 6));
      s += char(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      s += char(0xE0 | (cp >> 12));
      s += char(0x80 | ((cp >> 6) & 0x3F));
      s += char(0x80 | (cp & 0x3F));
    } else {
      s += char(0xF0 | (cp >> 18));
      s += char(0x80 | ((cp >> 12) & 0x3F));
      s += char(0x80 | ((cp >> 6) & 0x3F));
      s += char(0x80 | (cp & 0x3F));
    }
  }
  Status hex4(uint32_t& cp) {
    if (pos_ + 4 > t_.size()) return fail("truncated \\u escape");
    cp = 0;
    for (int i = 0; i < 4; ++i) {
      char h = t_[pos_++];
      cp <<= 4;
      if (h >= '0' && h <= '9')
        cp |= uint32_t(h - '0');
      else if (h >= 'a' && h <= 'f')
        cp |= uint32_t(h - 'a' + 10);
      else if (h >= 'A' && h <= 'F')
        cp |= uint32_t(h - 'A' + 10);
      else
        return fail("bad \\u escape");
    }
    return Status::ok();
  }
  Status parseString(std::string& s) {
    ++pos_;  // opening quote
    while (true) {
      if (pos_ >= t_.size()) return fail("unterminated string");
      unsigned char c = static_cast<unsigned char>(t_[pos_++]);
      if (c == '"') return Status::ok();
      if (c < 0x20) return fail("control character in string");
      if (c != '\\') {
        s += char(c);
        continue;
      }
      if (pos_ >= t_.size()) return fail("unterminated escape");
      char e = t_[pos_++];
      switch (e) {
        case '"': s += '"'; break;
        case '\\': s += '\\'; break;
        case '/': s += '/'; break;
        case 'b': s += '\b'; break;
        case 'f': s += '\f'; break;
        case 'n': s += '\n'; break;
        case 'r': s += '\r'; break;
        case 't': s += '\t'; break;
        case 'u': {
          uint32_t cp = 0;
          WT_RETURN_IF_ERROR(hex4(cp));
          if (cp >= 0xD800 && cp < 0xDC00 && t_.compare(pos_, 2, "\\u") == 0) {
            pos_ += 2;
            uint32_t lo = 0;
            WT_RETURN_IF_ERROR(hex4(lo));
            if (lo < 0xDC00 || lo > 0xDFFF) return fail("bad surrogate pair");
            cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
          }
          appendUtf8(s, cp);
          break;
        }
        default: return fail("bad escape");
      }
    }
  }
  Status parseArray(JsonValue& v, int depth) {
    ++pos_;
    v.type = JsonValue::Type::Array;
    skipWs();
    if (pos_ < t_.size() && t_[pos_] == ']') {
      ++pos_;
      return Status::ok();
    }
    while (true) {
      v.array.emplace_back();
      WT_RETURN_IF_ERROR(parseValue(v.array.back(), depth + 1));
      skipWs();
      if (pos_ >= t_.size()) return fail("unterminated array");
      if (t_[pos_] == ',') {
        ++pos_;
        continue;
      }
      if (t_[pos_] == ']') {
        ++pos_;
        return Status::ok();
      }
      return fail("expected ',' or ']'");
    }
  }
  Status parseObject(JsonValue& v, int depth) {
    ++pos_;
    v.type = JsonValue::Type::Object;
    skipWs();
    if (pos_ < t_.size() && t_[pos_] == '}') {
      ++pos_;
      return Status::ok();
    }
    while (true) {
      skipWs();
      if (pos_ >= t_.size() || t_[pos_] != '"') return fail("expected a key string");
      std::string k;
      WT_RETURN_IF_ERROR(parseString(k));
      skipWs();
      if (pos_ >= t_.size() || t_[pos_] != ':') return fail("expected ':'");
      ++pos_;
      v.object.emplace_back(std::move(k), JsonValue());
      WT_RETURN_IF_ERROR(parseValue(v.object.back().second, depth + 1));
      skipWs();
      if (pos_ >= t_.size()) return fail("unterminated object");
      if (t_[pos_] == ',') {
        ++pos_;
        continue;
      }
      if (t_[pos_] == '}') {
        ++pos_;
        return Status::ok();
      }
      return fail("expected ',' or '}'");
    }
  }

  const std::string& t_;
  size_t pos_ = 0;
};

}  // namespace

Result<JsonValue> parseJson(const std::string& text, size_t maxBytes) {
  if (text.size() > maxBytes)
    return tooLarge("JSON text of " + std::to_string(text.size()) + " bytes exceeds the limit of " +
                    std::to_string(maxBytes));
  JsonValue v;
  Parser p(text);
  Status s = p.parse(v);
  if (!s) return s;
  return v;
}

}  // namespace wt
