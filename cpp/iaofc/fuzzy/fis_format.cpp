#include "iaofc/fuzzy/fis_format.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <cctype>
#include <map>
#include <tuple>
#include <sstream>

#include "iaofc/core/pi.hpp"

namespace iaofc::fuzzy {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

// Shortest of %.15g / %.17g that reads back to the same double.
std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  if (std::strtod(buf, nullptr) != v) std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

bool parse_double(const std::string& s, double& out) {
  const std::string t = trim(s);
  if (t.empty()) return false;
  errno = 0;
  char* end = nullptr;
  out = std::strtod(t.c_str(), &end);
  return end == t.c_str() + t.size() && std::isfinite(out);
}

bool parse_int(const std::string& s, int& out) {
  double d;
  if (!parse_double(s, d) || d != std::floor(d) || std::abs(d) > 1e9) return false;
  out = static_cast<int>(d);
  return true;
}

struct Line {
  int number;
  std::string text;
};

// The numbers in brackets, as MATLAB writes and reads them: elements separated by
// blanks or commas, each a number or a safe arithmetic expression (numbers with optional
// e notation, pi, + - * /, unary signs, parentheses; nothing is executed). As in MATLAB,
// "[1 -2]" is two elements and "[1 - 2]" or "[1-2]" one: a sign with a blank before it and
// none after it starts a new element.
class VectorReader {
 public:
  VectorReader(const Line& ln, const std::string& body, const char* what)
      : ln_(ln), s_(body), what_(what) {}

  std::vector<double> read() {
    std::vector<double> v;
    skip();
    while (p_ < s_.size()) {
      const std::size_t start = p_;
      const double x = expr(0);
      if (!std::isfinite(x))
        fail("expected a finite number in " + what_ + ", got '" + trim(s_.substr(start, p_ - start)) + "'");
      v.push_back(x);
      skip();
      if (p_ < s_.size() && s_[p_] == ',') {
        ++p_;
        skip();
        if (p_ >= s_.size()) fail("expected a number after ',' in " + what_);
      }
    }
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& m) const { throw ParseError(ln_.number, m); }
  static bool blank(char c) { return c == ' ' || c == '\t'; }
  void skip() {
    while (p_ < s_.size() && blank(s_[p_])) ++p_;
  }
  bool operand_start(std::size_t q) const {
    if (q >= s_.size()) return false;
    const char c = s_[q];
    return std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == '(' ||
           std::isalpha(static_cast<unsigned char>(c)) || c == '_';
  }
  // depth > 0 inside parentheses, where blanks never separate elements.
  double expr(int depth) {
    double v = term(depth);
    for (;;) {
      const std::size_t before = p_;
      skip();
      if (p_ >= s_.size() || (s_[p_] != '+' && s_[p_] != '-')) {
        if (depth == 0) p_ = before;
        return v;
      }
      const bool spaced_before = p_ > before, spaced_after = p_ + 1 < s_.size() && blank(s_[p_ + 1]);
      if (depth == 0 && spaced_before && !spaced_after) {  // "[1 -2]": a new element
        p_ = before;
        return v;
      }
      const char op = s_[p_++];
      const double r = term(depth);
      v = op == '+' ? v + r : v - r;
    }
  }
  double term(int depth) {
    double v = unary(depth);
    for (;;) {
      const std::size_t before = p_;
      skip();
      if (p_ >= s_.size() || (s_[p_] != '*' && s_[p_] != '/')) {
        p_ = before;
        return v;
      }
      const char op = s_[p_++];
      const double r = unary(depth);
      v = op == '*' ? v * r : v / r;
    }
  }
  double unary(int depth) {
    bool negative = false;  // a loop, not recursion: "- - - 1" from a fuzzer cannot overflow the stack
    for (skip(); p_ < s_.size() && (s_[p_] == '-' || s_[p_] == '+'); skip())
      negative ^= s_[p_++] == '-';
    const double v = primary(depth);
    return negative ? -v : v;
  }
  double primary(int depth) {
    skip();
    if (p_ >= s_.size()) fail("expected a number in " + what_ + ", got nothing after '" + s_ + "'");
    const char c = s_[p_];
    double v;
    if (c == '(') {
      if (depth >= kMaxDepth) fail("parentheses nested deeper than 32 in " + what_);
      ++p_;
      v = expr(depth + 1);
      skip();
      if (p_ >= s_.size() || s_[p_] != ')') fail("expected ')' in " + what_ + " '" + s_ + "'");
      ++p_;
    } else if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') {
      const std::size_t b = p_;
      bool digits = false;
      while (p_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[p_]))) { ++p_; digits = true; }
      if (p_ < s_.size() && s_[p_] == '.') ++p_;
      while (p_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[p_]))) { ++p_; digits = true; }
      if (digits && p_ < s_.size() && (s_[p_] == 'e' || s_[p_] == 'E')) {
        std::size_t q = p_ + 1;
        if (q < s_.size() && (s_[q] == '+' || s_[q] == '-')) ++q;
        if (q < s_.size() && std::isdigit(static_cast<unsigned char>(s_[q]))) {
          while (q < s_.size() && std::isdigit(static_cast<unsigned char>(s_[q]))) ++q;
          p_ = q;
        } else {
          digits = false;
        }
      }
      if (!digits || (p_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[p_])) || s_[p_] == '_'))) {
        std::size_t e = p_;
        while (e < s_.size() && !blank(s_[e]) && s_[e] != ',') ++e;
        fail("expected a finite number in " + what_ + ", got '" + s_.substr(b, e - b) + "'");
      }
      v = std::strtod(s_.substr(b, p_ - b).c_str(), nullptr);
    } else if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      const std::size_t b = p_;
      while (p_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[p_])) || s_[p_] == '_')) ++p_;
      const std::string name = s_.substr(b, p_ - b);
      if (name != "pi") fail("expected a finite number in " + what_ + ", got '" + name + "'");
      v = core::kPi;
    } else {
      std::size_t e = p_;
      while (e < s_.size() && !blank(s_[e]) && s_[e] != ',') ++e;
      fail("expected a finite number in " + what_ + ", got '" + s_.substr(p_, std::max<std::size_t>(1, e - p_)) + "'");
    }
    // Two operands side by side must be separated (blank or comma) at the top level.
    if (depth == 0 && operand_start(p_))
      fail("expected a blank or ',' between the numbers in " + what_ + " '" + s_ + "'");
    return v;
  }

  static constexpr int kMaxDepth = 32;
  const Line& ln_;
  const std::string& s_;
  std::string what_;
  std::size_t p_ = 0;
};

// Parses "[a b c]" at position pos (after optional spaces); advances pos past ']'.
std::vector<double> parse_vector(const Line& ln, const std::string& s, std::size_t& pos,
                                 const char* what) {
  while (pos < s.size() && (s[pos] == ' ' || s[pos] == '\t')) ++pos;
  if (pos >= s.size() || s[pos] != '[')
    throw ParseError(ln.number, std::string("expected '[' starting ") + what + " in '" + ln.text + "'");
  const auto close = s.find(']', pos);
  if (close == std::string::npos)
    throw ParseError(ln.number, std::string("expected ']' closing ") + what + " in '" + ln.text + "'");
  const std::string body = s.substr(pos + 1, close - pos - 1);
  std::vector<double> v = VectorReader(ln, body, what).read();
  pos = close + 1;
  return v;
}

std::string unquote(const Line& ln, const std::string& value, const char* key) {
  const std::string v = trim(value);
  if (v.size() < 2 || v.front() != '\'' || v.back() != '\'')
    throw ParseError(ln.number, std::string("expected a quoted string for ") + key + ", got '" + v + "'");
  return v.substr(1, v.size() - 2);
}

struct MfSpec {
  int line;
  std::string name;
  std::string shape;
  std::vector<double> params;
  bool has_lower = false;
  double scale = 1.0, lag_l = 0.0, lag_r = 0.0;
};

struct VarSpec {
  int line = 0;
  std::string name;
  bool has_name = false, has_range = false;
  double min = 0, max = 1;
  int num_mfs = -1;
  int num_mfs_line = 0;
  int range_line = 0;
  int name_line = 0;
  // The MF lines in file order, each with the number its key gives (MFk=). As MATLAB's readfis,
  // the j-th line is MF j whatever its label says (MathWorks' own slcp1.fis labels its third
  // MF line MF2= again); iaofc.fuzzy warns when a label disagrees.
  std::vector<std::pair<int, MfSpec>> mfs;
};

MfSpec parse_mf(const Line& ln, int index, const std::string& value) {
  // 'Name':'shape',[params]  optionally  ,[scale],[lag_left lag_right]
  MfSpec mf;
  mf.line = ln.number;
  const std::string v = trim(value);
  std::size_t p = 0;
  auto quoted = [&](const char* what) {
    if (p >= v.size() || v[p] != '\'')
      throw ParseError(ln.number, std::string("expected quoted ") + what + " in MF" +
                                      std::to_string(index) + " definition '" + ln.text + "'");
    const auto q = v.find('\'', p + 1);
    if (q == std::string::npos)
      throw ParseError(ln.number, std::string("unterminated quote in ") + what);
    std::string s = v.substr(p + 1, q - p - 1);
    p = q + 1;
    return s;
  };
  mf.name = quoted("MF name");
  while (p < v.size() && v[p] == ' ') ++p;
  if (p >= v.size() || v[p] != ':')
    throw ParseError(ln.number, "expected ':' between MF name and shape in '" + ln.text + "'");
  ++p;
  while (p < v.size() && v[p] == ' ') ++p;
  mf.shape = quoted("MF shape");
  auto comma = [&]() {
    while (p < v.size() && v[p] == ' ') ++p;
    if (p < v.size() && v[p] == ',') {
      ++p;
      return true;
    }
    return false;
  };
  if (!comma()) throw ParseError(ln.number, "expected ',' and [parameters] after the MF shape");
  mf.params = parse_vector(ln, v, p, "the MF parameters");
  if (comma()) {
    const auto s = parse_vector(ln, v, p, "the lower-MF scale");
    if (s.size() != 1)
      throw ParseError(ln.number, "expected one lower-MF scale in [ ], got " + std::to_string(s.size()));
    if (!comma()) throw ParseError(ln.number, "expected ',' and [lag] after the lower-MF scale");
    const auto l = parse_vector(ln, v, p, "the lower-MF lag");
    if (l.size() != 1 && l.size() != 2)
      throw ParseError(ln.number, "expected one or two lag values in [ ], got " + std::to_string(l.size()));
    mf.has_lower = true;
    mf.scale = s[0];
    mf.lag_l = l[0];
    mf.lag_r = l.size() == 2 ? l[1] : l[0];
  }
  if (trim(v.substr(p)).size() != 0)
    throw ParseError(ln.number, "unexpected text after the MF definition: '" + trim(v.substr(p)) + "'");
  return mf;
}

Rule parse_rule(const Line& ln, std::size_t ni, std::size_t no) {
  const std::string& s = ln.text;
  const auto comma = s.find(',');
  const auto open = s.find('(');
  const auto close = s.find(')');
  const auto colon = s.find(':');
  if (comma == std::string::npos || open == std::string::npos || close == std::string::npos ||
      colon == std::string::npos || !(comma < open && open < close && close < colon))
    throw ParseError(ln.number, "expected a rule 'a1 .. an, c1 .. cm (weight) : connective', got '" + s + "'");
  auto ints = [&](const std::string& part, std::size_t want, const char* what) {
    std::istringstream in(part);
    std::vector<int> v;
    std::string tok;
    while (in >> tok) {
      int k;
      if (!parse_int(tok, k))
        throw ParseError(ln.number, std::string("expected an integer MF index in the ") + what +
                                        ", got '" + tok + "'");
      v.push_back(k);
    }
    if (v.size() != want)
      throw ParseError(ln.number, "expected " + std::to_string(want) + " " + what + " indices, got " +
                                      std::to_string(v.size()));
    return v;
  };
  Rule r;
  r.antecedents = ints(s.substr(0, comma), ni, "antecedent");
  r.consequents = ints(s.substr(comma + 1, open - comma - 1), no, "consequent");
  if (!parse_double(s.substr(open + 1, close - open - 1), r.weight))
    throw ParseError(ln.number, "expected a number for the rule weight in ( )");
  int conn;
  if (!parse_int(s.substr(colon + 1), conn) || (conn != 1 && conn != 2))
    throw ParseError(ln.number, "expected connective 1 (AND) or 2 (OR) after ':'");
  r.connective = conn == 1 ? Connective::And : Connective::Or;
  return r;
}

// Splits the text into lines (LF, CR LF or CR alone, as old Mac files), dropping a UTF-8
// byte-order mark, and refuses text that is not UTF-8: a UTF-16 file, NUL bytes, or an
// invalid UTF-8 sequence (e.g. a Latin-1 name), naming the line.
std::vector<std::string> split_lines(const std::string& raw) {
  std::size_t p = 0;
  if (raw.size() >= 2 && ((static_cast<unsigned char>(raw[0]) == 0xFF && static_cast<unsigned char>(raw[1]) == 0xFE) ||
                          (static_cast<unsigned char>(raw[0]) == 0xFE && static_cast<unsigned char>(raw[1]) == 0xFF)))
    throw ParseError(1, "the text is UTF-16 (it starts with a UTF-16 byte-order mark); save the .fis file "
                        "as UTF-8 or ASCII");
  if (raw.compare(0, 3, "\xEF\xBB\xBF") == 0) p = 3;
  std::vector<std::string> lines;
  std::string cur;
  int line = 1;
  std::size_t col = 1;
  auto bad = [&](unsigned char b) {
    char hex[8];
    std::snprintf(hex, sizeof hex, "0x%02X", b);
    throw ParseError(line, std::string("the text is not valid UTF-8 (byte ") + hex + " at column " +
                               std::to_string(col) + "); save the .fis file as UTF-8 or ASCII");
  };
  while (p < raw.size()) {
    const unsigned char c = static_cast<unsigned char>(raw[p]);
    if (c == '\n' || c == '\r') {
      lines.push_back(std::move(cur));
      cur.clear();
      p += (c == '\r' && p + 1 < raw.size() && raw[p + 1] == '\n') ? 2 : 1;
      ++line;
      col = 1;
      continue;
    }
    if (c == 0)
      throw ParseError(line, "NUL byte at column " + std::to_string(col) +
                                 " (UTF-16 or binary data?); save the .fis file as UTF-8 or ASCII");
    std::size_t len = 1;
    if (c >= 0x80) {
      unsigned char lo = 0x80, hi = 0xBF;  // allowed range of the second byte
      if (c >= 0xC2 && c <= 0xDF) len = 2;
      else if (c >= 0xE0 && c <= 0xEF) {
        len = 3;
        if (c == 0xE0) lo = 0xA0;
        if (c == 0xED) hi = 0x9F;  // no UTF-16 surrogates
      } else if (c >= 0xF0 && c <= 0xF4) {
        len = 4;
        if (c == 0xF0) lo = 0x90;
        if (c == 0xF4) hi = 0x8F;
      } else {
        bad(c);
      }
      if (p + len > raw.size()) bad(c);
      for (std::size_t k = 1; k < len; ++k) {
        const unsigned char b = static_cast<unsigned char>(raw[p + k]);
        if (k == 1 ? (b < lo || b > hi) : (b < 0x80 || b > 0xBF)) bad(c);
      }
    }
    cur.append(raw, p, len);
    p += len;
    ++col;
  }
  lines.push_back(std::move(cur));
  return lines;
}

// ---- parse_fis in four steps: sections, [System], variables, rules ----

// The lines that say something (not blank, not a % or # comment), trimmed, with their numbers.
std::vector<Line> significant_lines(const std::string& text) {
  std::vector<Line> lines;
  int n = 0;
  for (const std::string& s : split_lines(text)) {
    ++n;
    const std::string t = trim(s);
    if (t.empty() || t[0] == '%' || t[0] == '#') continue;
    lines.push_back({n, t});
  }
  return lines;
}

// The text sorted by section: [System]'s keys as written, each [InputN] / [OutputN] read into a
// VarSpec (its MF lines parsed), the rule lines kept for the rule step.
struct Sections {
  std::map<std::string, std::pair<int, std::string>> system;  // key -> (line, value); the last wins
  int system_line = 0;                                         // 0: no [System] section
  std::map<int, VarSpec> inputs, outputs;
  std::vector<Line> rules;
};

// One Key=value line of an [InputN] / [OutputN] section.
void read_variable_key(const Line& ln, const std::string& key, const std::string& value, VarSpec& v) {
  if (key == "Name") {
    v.name = unquote(ln, value, "Name");
    v.has_name = true;
    v.name_line = ln.number;
  } else if (key == "Range") {
    std::size_t p = 0;
    const auto r = parse_vector(ln, value, p, "the range");
    if (r.size() != 2 || trim(value.substr(p)).size()) throw ParseError(ln.number, "expected Range=[min max]");
    v.min = r[0];
    v.max = r[1];
    v.has_range = true;
    v.range_line = ln.number;
  } else if (key == "NumMFs") {
    if (!parse_int(value, v.num_mfs) || v.num_mfs < 0)
      throw ParseError(ln.number, "expected a non-negative integer for NumMFs, got '" + value + "'");
    v.num_mfs_line = ln.number;
  } else if (key.rfind("MF", 0) == 0) {
    int k = 0;
    if (!parse_int(key.substr(2), k) || k < 1)
      throw ParseError(ln.number, "expected MF<number>=..., got key '" + key + "'");
    v.mfs.emplace_back(k, parse_mf(ln, k, value));
  } else {
    throw ParseError(ln.number, "unknown key '" + key + "' (expected Name, Range, NumMFs or MF<n>)");
  }
}

Sections read_sections(const std::vector<Line>& lines) {
  Sections out;
  enum { None, System, Variable, Rules } section = None;
  VarSpec* cur = nullptr;
  // [InputN] / [OutputN] with N >= 1, each once.
  auto open_variable = [&](std::map<int, VarSpec>& vs, int k, const Line& ln, const std::string& name) {
    if (vs.count(k)) throw ParseError(ln.number, "section [" + name + "] appears twice");
    cur = &vs[k];
    cur->line = ln.number;
    section = Variable;
  };
  for (const Line& ln : lines) {
    const std::string& t = ln.text;
    if (t.front() == '[') {
      if (t.back() != ']') throw ParseError(ln.number, "expected ']' closing the section header");
      const std::string name = t.substr(1, t.size() - 2);
      int k = 0;
      if (name == "System") {
        section = System;
        out.system_line = ln.number;
      } else if (name == "Rules") {
        section = Rules;
      } else if (name.rfind("Input", 0) == 0 && parse_int(name.substr(5), k) && k >= 1) {
        open_variable(out.inputs, k, ln, name);
      } else if (name.rfind("Output", 0) == 0 && parse_int(name.substr(6), k) && k >= 1) {
        open_variable(out.outputs, k, ln, name);
      } else {
        throw ParseError(ln.number, "unknown section [" + name +
                                        "] (expected [System], [InputN], [OutputN] or [Rules])");
      }
      continue;
    }
    if (section == Rules) {
      out.rules.push_back(ln);
      continue;
    }
    const auto eq = t.find('=');
    if (eq == std::string::npos) throw ParseError(ln.number, "expected 'Key=value', got '" + t + "'");
    const std::string key = trim(t.substr(0, eq)), value = trim(t.substr(eq + 1));
    if (section == None) throw ParseError(ln.number, "expected the [System] section first");
    if (section == System)
      out.system[key] = {ln.number, value};
    else
      read_variable_key(ln, key, value, *cur);
  }
  if (!out.system_line) throw ParseError(lines.empty() ? 1 : lines.front().number, "missing [System] section");
  return out;
}

// Runs f; an std::invalid_argument from the engine becomes a ParseError at line.
template <class F>
void with_line(int line, F&& f) {
  try {
    f();
  } catch (const ParseError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw ParseError(line, e.what());
  }
}

// [System]'s values with the line each came from (the section's own line for a default).
class SystemKeys {
 public:
  explicit SystemKeys(const Sections& s) : keys_(s.system), line_(s.system_line) {}

  bool has(const std::string& key) const { return keys_.count(key) != 0; }
  std::pair<int, std::string> raw(const std::string& key, const std::string& fallback = std::string(),
                                  bool required = false) const {
    auto it = keys_.find(key);
    if (it == keys_.end()) {
      if (required) throw ParseError(line_, "[System] is missing " + key + "=");
      return {line_, fallback};
    }
    return it->second;
  }
  std::pair<int, std::string> text(const std::string& key, const std::string& fallback,
                                   bool required = false) const {
    auto [line, v] = raw(key, "'" + fallback + "'", required);
    return std::make_pair(line, unquote(Line{line, v}, v, key.c_str()));
  }
  std::pair<int, int> count(const std::string& key) const {
    auto [line, v] = raw(key, "", true);
    int k;
    if (!parse_int(v, k) || k < 0)
      throw ParseError(line, "expected a non-negative integer for " + key + ", got '" + v + "'");
    return std::make_pair(line, k);
  }

 private:
  const std::map<std::string, std::pair<int, std::string>>& keys_;
  int line_;
};

// What [System] declares before anything is built: name, type, the three counts (with lines).
struct SystemHeader {
  int name_line = 0;
  std::string name;
  SystemType type = SystemType::Mamdani;
  bool declared_type2 = false;
  std::pair<int, int> inputs, outputs, rules;  // (line, count)
};

SystemHeader read_system_header(const SystemKeys& keys) {
  SystemHeader h;
  std::tie(h.name_line, h.name) = keys.text("Name", "fis");
  const auto [type_line, type_s] = keys.text("Type", "mamdani", true);
  if (type_s == "mamdani") h.type = SystemType::Mamdani;
  else if (type_s == "mamdanitype2") { h.type = SystemType::Mamdani; h.declared_type2 = true; }
  else if (type_s == "sugeno") h.type = SystemType::Sugeno;
  else if (type_s == "sugenotype2") { h.type = SystemType::Sugeno; h.declared_type2 = true; }
  else
    throw ParseError(type_line, "expected Type 'mamdani', 'mamdanitype2', 'sugeno' or 'sugenotype2', got '" +
                                    type_s + "'");
  h.inputs = keys.count("NumInputs");
  h.outputs = keys.count("NumOutputs");
  h.rules = keys.count("NumRules");
  return h;
}

// A file whose MF lines carry lower-MF groups is type-2 whatever its Type says.
bool any_lower_mf(const Sections& s) {
  bool any = false;
  for (const auto* vs : {&s.inputs, &s.outputs})
    for (const auto& [k, v] : *vs)
      for (const auto& [j, mf] : v.mfs) any |= mf.has_lower;
  return any;
}

// The empty system [System] describes: its operators, defuzzification, type reduction, grid.
FuzzySystem make_system(const SystemHeader& h, bool type2, const SystemKeys& keys) {
  FuzzySystem fis;
  with_line(h.name_line, [&] { fis = FuzzySystem(h.name, h.type, type2); });
  const bool mamdani = h.type == SystemType::Mamdani;
  auto m = keys.text("AndMethod", "min");
  with_line(m.first, [&] { fis.set_and_method(parse_and_method(m.second)); });
  m = keys.text("OrMethod", "max");
  with_line(m.first, [&] { fis.set_or_method(parse_or_method(m.second)); });
  m = keys.text("ImpMethod", mamdani ? "min" : "prod");
  with_line(m.first, [&] { fis.set_imp_method(parse_imp_method(m.second)); });
  m = keys.text("AggMethod", mamdani ? "max" : "sum");
  with_line(m.first, [&] { fis.set_agg_method(parse_agg_method(m.second)); });
  m = keys.text("DefuzzMethod", mamdani ? "centroid" : "wtaver");
  with_line(m.first, [&] { fis.set_defuzz_method(parse_defuzz_method(m.second)); });
  const auto tr = keys.has("TypeRedMethod") ? keys.text("TypeRedMethod", "karnikmendel")
                                            : keys.text("TypeReductionMethod", "karnikmendel");
  with_line(tr.first, [&] { fis.set_type_reduction(parse_type_reduction(tr.second)); });
  if (keys.has("NumPoints")) {
    const auto [line, v] = keys.raw("NumPoints");
    int n;
    if (!parse_int(v, n)) throw ParseError(line, "expected an integer for NumPoints, got '" + v + "'");
    with_line(line, [&] { fis.set_num_points(n); });
  }
  return fis;
}

// One MF line's term: parameters without MATLAB's zero padding, the lower MF as written or
// the shape's default (kShapeTable) in a type-2 system.
Membership make_membership(MfSpec& mf, const std::string& where, std::size_t num_inputs, bool type2) {
  const Shape shape = parse_shape(mf.shape);
  // Older MATLAB versions pad every parameter list with zeros to the longest one in
  // the file: trailing zeros beyond the shape's count are dropped, nothing else.
  const std::size_t want = shape_param_count(shape, num_inputs);
  if (mf.params.size() > want) {
    for (std::size_t q = want; q < mf.params.size(); ++q)
      if (mf.params[q] != 0.0)
        throw std::invalid_argument(where + ": " + mf.shape + " takes " + std::to_string(want) +
                                    " parameters, got " + std::to_string(mf.params.size()) +
                                    " (values after the first " + std::to_string(want) +
                                    " may only be MATLAB's zero padding, found " + num(mf.params[q]) + ")");
    mf.params.resize(want);
  }
  Membership m(shape, mf.params);
  if (mf.has_lower) {
    m.scale = mf.scale;
    m.lag_left = mf.lag_l;
    m.lag_right = mf.lag_r;
  } else if (type2) {
    // MATLAB's default lower MF; Sugeno consequents have none (a wrong shape for the
    // variable is refused by add_term whatever its lag).
    m.lag_left = m.lag_right = shape_info(shape).default_lag;
  }
  return m;
}

// The [InputN] or [OutputN] sections, checked against Num<kind>s= and added in order.
void add_variables(FuzzySystem& fis, std::map<int, VarSpec>& vs, std::pair<int, int> declared,
                   VariableKind kind, std::size_t num_inputs, bool type2) {
  const char* what = kind == VariableKind::Input ? "Input" : "Output";
  const auto [count_line, count] = declared;
  if (static_cast<int>(vs.size()) != count || (count > 0 && vs.rbegin()->first != count))
    throw ParseError(count_line, std::string("Num") + what + "s=" + std::to_string(count) + " but found " +
                                     std::to_string(vs.size()) + " [" + what + "N] sections numbered 1..N");
  for (auto& [k, v] : vs) {
    if (!v.has_name) throw ParseError(v.line, std::string("[") + what + std::to_string(k) + "] has no Name=");
    if (!v.has_range) throw ParseError(v.line, std::string("[") + what + std::to_string(k) + "] has no Range=");
    int idx = 0;
    try {
      idx = kind == VariableKind::Input ? fis.add_input(v.name, v.min, v.max) : fis.add_output(v.name, v.min, v.max);
    } catch (const std::invalid_argument& e) {
      // The range's line for range problems, the Name= line for the name's.
      const bool range = std::string(e.what()).find(": range ") != std::string::npos;
      throw ParseError(range ? v.range_line : v.name_line, e.what());
    }
    if (v.num_mfs >= 0 && v.num_mfs != static_cast<int>(v.mfs.size()))
      throw ParseError(v.num_mfs_line, "NumMFs=" + std::to_string(v.num_mfs) + " but " +
                                           std::to_string(v.mfs.size()) + " MF lines follow");
    for (auto& [label, mf] : v.mfs) {
      with_line(mf.line, [&] {
        const std::string where =
            std::string(kind == VariableKind::Input ? "input '" : "output '") + v.name + "', MF '" + mf.name + "'";
        fis.add_term(kind, idx, mf.name, make_membership(mf, where, num_inputs, type2),
                     /*allow_duplicate_name=*/true);
      });
    }
  }
}

// The [Rules] lines, checked against NumRules=.
void add_rules(FuzzySystem& fis, const std::vector<Line>& rules, std::pair<int, int> declared) {
  const auto [count_line, count] = declared;
  if (static_cast<int>(rules.size()) != count)
    throw ParseError(count_line, "NumRules=" + std::to_string(count) + " but found " +
                                     std::to_string(rules.size()) + " rule lines");
  for (const Line& ln : rules) {
    Rule r = parse_rule(ln, fis.num_inputs(), fis.num_outputs());
    with_line(ln.number, [&] { fis.add_rule(r); });
  }
}

}  // namespace

FuzzySystem parse_fis(const std::string& text) {
  Sections sections = read_sections(significant_lines(text));
  const SystemKeys keys(sections);
  const SystemHeader header = read_system_header(keys);
  const bool type2 = header.declared_type2 || any_lower_mf(sections);
  FuzzySystem fis = make_system(header, type2, keys);
  const auto num_inputs = static_cast<std::size_t>(header.inputs.second);
  add_variables(fis, sections.inputs, header.inputs, VariableKind::Input, num_inputs, type2);
  add_variables(fis, sections.outputs, header.outputs, VariableKind::Output, num_inputs, type2);
  add_rules(fis, sections.rules, header.rules);
  return fis;
}

FuzzySystem parse_fis(const std::string& text, const std::string& source) {
  try {
    return parse_fis(text);
  } catch (const ParseError& e) {
    throw ParseError(e.line(), e.detail(), source);
  }
}

FuzzySystem read_fis(const std::string& path) {
  // A path with a NUL would open the file named by its first part only.
  if (path.find('\0') != std::string::npos)
    throw std::invalid_argument("cannot open .fis file: the path contains a NUL character");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument("cannot open .fis file '" + path + "'");
  std::ostringstream s;
  s << in.rdbuf();
  return parse_fis(s.str(), path);
}

std::string to_fis(const FuzzySystem& sys) {
  std::ostringstream out;
  const bool t2 = sys.is_type2();
  const bool sugeno = sys.type() == SystemType::Sugeno;
  out << "[System]\n";
  out << "Name='" << sys.name() << "'\n";
  out << "Type='" << (sugeno ? "sugeno" : "mamdani") << (t2 ? "type2" : "") << "'\n";
  out << "Version=2.0\n";
  out << "NumInputs=" << sys.num_inputs() << "\n";
  out << "NumOutputs=" << sys.num_outputs() << "\n";
  out << "NumRules=" << sys.num_rules() << "\n";
  out << "AndMethod='" << method_name(sys.and_method()) << "'\n";
  out << "OrMethod='" << method_name(sys.or_method()) << "'\n";
  out << "ImpMethod='" << method_name(sys.imp_method()) << "'\n";
  out << "AggMethod='" << method_name(sys.agg_method()) << "'\n";
  out << "DefuzzMethod='" << method_name(sys.defuzz_method()) << "'\n";
  // A type-1 system ignores it; written there only if changed, so that round trips are exact.
  if (t2 || sys.type_reduction() != TypeReduction::KarnikMendel)
    out << "TypeRedMethod='" << type_reduction_name(sys.type_reduction()) << "'\n";
  if (sys.num_points() != 101) out << "NumPoints=" << sys.num_points() << "\n";
  // A type-2 MF line carries its lower MF, except a Sugeno consequent's (it has none).
  auto write_var = [&](const Variable& v, const char* section, std::size_t k) {
    out << "\n[" << section << k << "]\n";
    out << "Name='" << v.name << "'\n";
    out << "Range=[" << num(v.min) << " " << num(v.max) << "]\n";
    out << "NumMFs=" << v.terms.size() << "\n";
    for (std::size_t t = 0; t < v.terms.size(); ++t) {
      const Membership& m = v.terms[t].mf;
      out << "MF" << t + 1 << "='" << v.terms[t].name << "':'" << shape_name(m.shape) << "',[";
      for (std::size_t i = 0; i < m.params.size(); ++i) out << (i ? " " : "") << num(m.params[i]);
      out << "]";
      if (t2 && !shape_info(m.shape).sugeno)
        out << ",[" << num(m.scale) << "],[" << num(m.lag_left) << " " << num(m.lag_right) << "]";
      out << "\n";
    }
  };
  for (std::size_t i = 0; i < sys.num_inputs(); ++i) write_var(sys.input(i), "Input", i + 1);
  for (std::size_t o = 0; o < sys.num_outputs(); ++o) write_var(sys.output(o), "Output", o + 1);
  out << "\n[Rules]\n";
  for (const Rule& r : sys.rules()) {
    for (std::size_t i = 0; i < r.antecedents.size(); ++i) out << (i ? " " : "") << r.antecedents[i];
    out << ",";
    for (int c : r.consequents) out << " " << c;
    out << " (" << num(r.weight) << ") : " << static_cast<int>(r.connective) << "\n";
  }
  return out.str();
}

}  // namespace iaofc::fuzzy
