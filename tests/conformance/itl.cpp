// SPDX-License-Identifier: Apache-2.0
#include "itl.hpp"

#include <algorithm>
#include <cctype>
#include <cfenv>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace boundloc::itl {

namespace {

std::string trim(const std::string& s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// Removes /* */ and // comments, keeping line breaks (for line numbers).
std::string strip_comments(const std::string& t) {
  std::string r;
  r.reserve(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t.compare(i, 2, "/*") == 0) {
      const std::size_t e = t.find("*/", i + 2);
      const std::size_t stop = e == std::string::npos ? t.size() : e + 2;
      for (std::size_t k = i; k < stop; ++k)
        if (t[k] == '\n') r += '\n';
      i = stop - 1;
    } else if (t.compare(i, 2, "//") == 0) {
      while (i < t.size() && t[i] != '\n') ++i;
      if (i < t.size()) r += '\n';
    } else {
      r += t[i];
    }
  }
  return r;
}

/// Parses a sequence of values ("[a, b]_dec [empty] 3 ...").
bool parse_values(const std::string& s, std::vector<Value>& out, bool& decorated, bool& skip, std::string& reason) {
  std::size_t i = 0;
  while (i < s.size()) {
    if (std::isspace(static_cast<unsigned char>(s[i]))) {
      ++i;
      continue;
    }
    if (s[i] == '[') {
      const std::size_t e = s.find(']', i);
      if (e == std::string::npos) return false;
      const std::string body = lower(trim(s.substr(i + 1, e - i - 1)));
      i = e + 1;
      if (i < s.size() && s[i] == '_') {  // decoration: the bare interval is checked
        const std::size_t d = i + 1;
        while (i < s.size() && (std::isalnum(static_cast<unsigned char>(s[i])) || s[i] == '_')) ++i;
        decorated = true;
        if (lower(s.substr(d, i - d)) == "ill") {
          skip = true;
          reason = "nai";
        }
      }
      Value v;
      if (body == "empty") {
        v.x = Interval::empty();
      } else if (body == "entire") {
        v.x = Interval::entire();
      } else if (body == "nai") {
        skip = true;
        reason = "nai";
      } else {
        const std::size_t c = body.find(',');
        const std::string a = trim(body.substr(0, c)), b = c == std::string::npos ? a : trim(body.substr(c + 1));
        double lo = 0.0, hi = 0.0;
        if (!parse_bound(a, -1, lo) || !parse_bound(b, +1, hi)) return false;
        if (!(lo <= hi) || lo == kInf || hi == -kInf) {
          skip = true;  // an invalid interval literal (tests of constructors, not of us)
          reason = "invalid literal";
        }
        v.x = Interval(lo, hi);
      }
      out.push_back(v);
    } else {
      std::size_t e = i;
      while (e < s.size() && !std::isspace(static_cast<unsigned char>(s[e]))) ++e;
      Value v;
      v.kind = Value::Kind::Number;
      if (!parse_bound(s.substr(i, e - i), 0, v.number)) return false;
      out.push_back(v);
      i = e;
    }
  }
  return true;
}

}  // namespace

bool parse_bound(const std::string& raw, int dir, double& out) {
  const std::string s = lower(trim(raw));
  if (s.empty()) return false;
  if (s == "infinity" || s == "+infinity" || s == "inf" || s == "+inf") {
    out = kInf;
    return true;
  }
  if (s == "-infinity" || s == "-inf") {
    out = -kInf;
    return true;
  }
  const int old = std::fegetround();
  std::fesetround(dir < 0 ? FE_DOWNWARD : dir > 0 ? FE_UPWARD : FE_TONEAREST);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  std::fesetround(old);
  if (end == s.c_str() || *end != '\0') return false;
  out = v;
  return true;
}

std::string read_file(const std::string& path) {
  std::ifstream f(path);
  if (!f) return {};
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::vector<Case> parse(const std::string& text, std::vector<std::string>& errors) {
  const std::string t = strip_comments(text);
  std::vector<Case> cases;
  std::size_t pos = 0;
  while (true) {
    const std::size_t k = t.find("testcase", pos);
    if (k == std::string::npos) break;
    const std::size_t open = t.find('{', k);
    const std::size_t close = t.find('}', open);
    if (open == std::string::npos || close == std::string::npos) {
      errors.push_back("unterminated testcase at offset " + std::to_string(k));
      break;
    }
    const std::string name = trim(t.substr(k + 8, open - k - 8));
    int line = 1 + static_cast<int>(std::count(t.begin(), t.begin() + static_cast<long>(open), '\n'));
    std::size_t s = open + 1;
    while (s < close) {
      std::size_t e = t.find(';', s);
      if (e == std::string::npos || e > close) e = close;
      const std::string stmt_raw = t.substr(s, e - s);
      const std::size_t first = std::min(stmt_raw.find_first_not_of(" \t\r\n"), stmt_raw.size());
      const int stmt_line =
          line + static_cast<int>(std::count(stmt_raw.begin(), stmt_raw.begin() + static_cast<long>(first), '\n'));
      line += static_cast<int>(std::count(stmt_raw.begin(), stmt_raw.end(), '\n'));
      s = e + 1;
      std::string stmt = trim(stmt_raw);
      if (stmt.empty()) continue;
      Case c;
      c.testcase = name;
      c.line = stmt_line;
      c.text = stmt;
      const std::size_t sig = stmt.find("signal");
      if (sig != std::string::npos) stmt = trim(stmt.substr(0, sig));
      const std::size_t eq = stmt.find('=');
      const std::size_t sp = stmt.find_first_of(" \t\n");
      if (eq == std::string::npos || sp == std::string::npos || sp > eq) {
        errors.push_back(name + ": cannot read '" + c.text + "'");
        continue;
      }
      c.op = stmt.substr(0, sp);
      if (!parse_values(stmt.substr(sp, eq - sp), c.args, c.decorated, c.skip, c.skip_reason) ||
          !parse_values(stmt.substr(eq + 1), c.results, c.decorated, c.skip, c.skip_reason)) {
        errors.push_back(name + ": bad values in '" + c.text + "'");
        continue;
      }
      cases.push_back(std::move(c));
    }
    pos = close + 1;
  }
  return cases;
}

}  // namespace boundloc::itl
