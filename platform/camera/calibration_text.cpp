// SPDX-License-Identifier: Apache-2.0
// The calibration reader: a small document parser for the three text forms a
// camera calibration comes in (OpenCV FileStorage YAML and the ROS camera_info
// YAML, JSON, OpenCV FileStorage XML), then the checks of the camera model.
// OpenCV's own FileStorage parser is not used for reading: libFuzzer found
// inputs on which it throws std::length_error or never returns.
//
// Every loop advances the position by at least one character, nesting is limited
// to kMaxDepth and the document to kMaxNodes nodes, so any input ends in bounded
// time with either a model or a message naming the line.
// GCC 12 reports a false -Wrestrict inside std::string concatenation at -O3 on AArch64
// (GCC bug 105329); the messages built here are ordinary string sums.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "boundloc/platform/camera/camera_files.hpp"

namespace boundloc::platform::camera {

namespace bc = boundloc::camera;

namespace {

constexpr int kMaxDepth = 8;
constexpr std::size_t kMaxNodes = 4096;
constexpr std::size_t kMaxMatrixSide = 16;

struct Node {
  enum class Kind { Scalar, List, Map };
  Kind kind = Kind::Scalar;
  std::string text;  // a scalar's text, unquoted and trimmed
  std::vector<Node> items;
  std::vector<std::string> keys;  // a map's keys, in order; values[i] belongs to keys[i]
  std::vector<Node> values;       // (std::vector allows the incomplete Node, std::pair does not)
  int line = 0;

  const Node* find(std::string_view key) const {
    for (std::size_t i = 0; i < keys.size(); ++i)
      if (keys[i] == key) return &values[i];
    return nullptr;
  }
  void add(std::string key, Node value) {
    keys.push_back(std::move(key));
    values.push_back(std::move(value));
  }
};

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

// Recursive-descent parser state shared by the three forms.
class Parser {
 public:
  explicit Parser(std::string_view text) : s_(text) {}

  bool parse(Node& doc) {
    std::size_t i = 0;
    skip_ws(i, false);
    if (i < s_.size() && s_[i] == '{') {
      if (!parse_flow(i, doc, 0, false)) return false;
      skip_ws(i, false);
      if (i != s_.size()) return fail(line_at(i), "text after the end of the JSON object");
      return true;
    }
    if (i < s_.size() && s_[i] == '<') return parse_xml_document(i, doc);
    return parse_yaml_document(doc);
  }

  int error_line() const { return error_line_; }
  const std::string& error() const { return error_; }

 private:
  std::string_view s_;
  std::size_t nodes_ = 0;
  int error_line_ = 0;
  std::string error_;

  bool fail(int line, std::string why) {
    if (error_.empty()) {
      error_line_ = line;
      error_ = std::move(why);
    }
    return false;
  }

  int line_at(std::size_t pos) const {
    return 1 + static_cast<int>(
                   std::count(s_.begin(), s_.begin() + static_cast<std::ptrdiff_t>(std::min(pos, s_.size())), '\n'));
  }

  bool count_node(std::size_t pos) {
    if (++nodes_ > kMaxNodes) return fail(line_at(pos), "more than 4096 values");
    return true;
  }

  // Whitespace, and in YAML also comments ('#' to the end of the line).
  void skip_ws(std::size_t& i, bool yaml) const {
    while (i < s_.size()) {
      if (is_space(s_[i])) {
        ++i;
      } else if (yaml && s_[i] == '#') {
        while (i < s_.size() && s_[i] != '\n') ++i;
      } else {
        break;
      }
    }
  }

  bool parse_quoted(std::size_t& i, std::string& out) {
    const char q = s_[i];
    const std::size_t start = i++;
    while (i < s_.size() && s_[i] != q) {
      if (s_[i] == '\n') return fail(line_at(start), "a quoted string runs past the end of the line");
      if (q == '"' && s_[i] == '\\' && i + 1 < s_.size()) {
        const char e = s_[i + 1];
        out += (e == 'n') ? '\n' : (e == 't') ? '\t' : e;  // \uXXXX is kept as 'u' + digits: keys are ASCII
        i += 2;
        continue;
      }
      if (q == '\'' && s_[i] == '\'' && i + 1 < s_.size() && s_[i + 1] == '\'') {  // YAML's '' escape
        out += '\'';
        i += 2;
        continue;
      }
      out += s_[i++];
    }
    if (i >= s_.size()) return fail(line_at(start), "a quoted string is not closed");
    ++i;
    return true;
  }

  // A flow value: [ ... ], { ... }, a quoted or a plain scalar. JSON is the
  // special case with quoted keys; YAML flow style allows plain ones and comments.
  bool parse_flow(std::size_t& i, Node& out, int depth, bool yaml) {
    if (depth > kMaxDepth) return fail(line_at(i), "nested more than 8 levels deep");
    if (!count_node(i)) return false;
    skip_ws(i, yaml);
    if (i >= s_.size()) return fail(line_at(i), "a value is missing at the end of the text");
    out.line = line_at(i);
    const char c = s_[i];
    if (c == '[') {
      out.kind = Node::Kind::List;
      ++i;
      for (;;) {
        skip_ws(i, yaml);
        if (i >= s_.size()) return fail(out.line, "'[' is not closed");
        if (s_[i] == ']') {
          ++i;
          return true;
        }
        Node item;
        if (!parse_flow(i, item, depth + 1, yaml)) return false;
        out.items.push_back(std::move(item));
        skip_ws(i, yaml);
        if (i < s_.size() && s_[i] == ',') {
          ++i;
        } else if (i >= s_.size() || s_[i] != ']') {
          return fail(line_at(i), "expected ',' or ']' in a list");
        }
      }
    }
    if (c == '{') {
      out.kind = Node::Kind::Map;
      ++i;
      for (;;) {
        skip_ws(i, yaml);
        if (i >= s_.size()) return fail(out.line, "'{' is not closed");
        if (s_[i] == '}') {
          ++i;
          return true;
        }
        std::string key;
        if (s_[i] == '"' || s_[i] == '\'') {
          if (!parse_quoted(i, key)) return false;
        } else {
          const std::size_t k0 = i;
          while (i < s_.size() && s_[i] != ':' && s_[i] != ',' && s_[i] != '}' && s_[i] != '\n') ++i;
          key = std::string(trim(s_.substr(k0, i - k0)));
          if (key.empty()) return fail(line_at(k0), "a key is missing in a map");
        }
        skip_ws(i, yaml);
        if (i >= s_.size() || s_[i] != ':') return fail(line_at(i), "expected ':' after the key '" + key + "'");
        ++i;
        Node value;
        if (!parse_flow(i, value, depth + 1, yaml)) return false;
        out.add(std::move(key), std::move(value));
        skip_ws(i, yaml);
        if (i < s_.size() && s_[i] == ',') {
          ++i;
        } else if (i >= s_.size() || s_[i] != '}') {
          return fail(line_at(i), "expected ',' or '}' in a map");
        }
      }
    }
    if (c == ']' || c == '}' || c == ',' || c == ':') return fail(out.line, std::string("unexpected '") + c + "'");
    out.kind = Node::Kind::Scalar;
    if (c == '"' || c == '\'') return parse_quoted(i, out.text);
    const std::size_t v0 = i;
    while (i < s_.size() && s_[i] != ',' && s_[i] != ']' && s_[i] != '}' && s_[i] != '\n' &&
           !(yaml && s_[i] == '#' && i > v0 && is_space(s_[i - 1])))
      ++i;
    out.text = std::string(trim(s_.substr(v0, i - v0)));
    return true;
  }

  // --- YAML (block style, as OpenCV and ROS write it) ---

  struct Line {
    std::size_t begin = 0;  // first character of the content
    std::size_t end = 0;    // one past the content (comment removed, trimmed)
    int indent = 0;
    int number = 0;
  };

  // The lines of the document that carry content, with their indentation.
  bool yaml_lines(std::vector<Line>& lines) {
    std::size_t i = 0;
    int number = 0;
    while (i < s_.size()) {
      const std::size_t b = i;
      while (i < s_.size() && s_[i] != '\n') ++i;
      const std::size_t e = i;
      if (i < s_.size()) ++i;
      ++number;
      std::size_t c = b;
      while (c < e && s_[c] == ' ') ++c;
      if (c < e && s_[c] == '\t') return fail(number, "a tab in the indentation");
      // Cut a comment: '#' at the start or after a space, outside quotes.
      std::size_t end = c;
      char quote = 0;
      for (std::size_t k = c; k < e; ++k) {
        const char ch = s_[k];
        if (quote != 0) {
          if (ch == quote) quote = 0;
        } else if (ch == '"' || ch == '\'') {
          quote = ch;
        } else if (ch == '#' && (k == c || s_[k - 1] == ' ' || s_[k - 1] == '\t')) {
          break;
        }
        end = k + 1;
      }
      while (end > c && is_space(s_[end - 1])) --end;
      if (end == c) continue;
      const std::string_view content = s_.substr(c, end - c);
      if (c == b && content.front() == '%') continue;  // %YAML:1.0 and other directives
      if (c == b && (content == "---" || content.substr(0, 4) == "--- ")) continue;
      if (c == b && content == "...") break;
      if (c == b && content.front() == '\0') return fail(number, "not text (a NUL byte)");
      lines.push_back({c, end, static_cast<int>(c - b), number});
    }
    return true;
  }

  bool parse_yaml_document(Node& doc) {
    std::vector<Line> lines;
    if (!yaml_lines(lines)) return false;
    if (lines.empty()) return fail(1, "empty document");
    std::size_t k = 0;
    doc.kind = Node::Kind::Map;
    doc.line = lines[0].number;
    if (lines[0].indent != 0) return fail(lines[0].number, "the first key is indented");
    if (!parse_block_map(lines, k, 0, doc, 0)) return false;
    if (k != lines.size()) return fail(lines[k].number, "unexpected indentation");
    return true;
  }

  // Splits "key: rest" (the key may be quoted). False when the line has no key.
  bool split_key(const Line& ln, std::string& key, std::size_t& rest) {
    std::size_t i = ln.begin;
    if (s_[i] == '"' || s_[i] == '\'') {
      if (!parse_quoted(i, key)) return false;
      while (i < ln.end && s_[i] == ' ') ++i;
      if (i >= ln.end || s_[i] != ':') return fail(ln.number, "expected ':' after the key '" + key + "'");
      rest = i + 1;
      return true;
    }
    for (; i < ln.end; ++i) {
      if (s_[i] == ':' && (i + 1 == ln.end || s_[i + 1] == ' ')) {
        key = std::string(trim(s_.substr(ln.begin, i - ln.begin)));
        rest = i + 1;
        if (key.empty()) return fail(ln.number, "a key is missing before ':'");
        return true;
      }
    }
    return fail(ln.number, "expected 'key: value'");
  }

  bool parse_block_map(const std::vector<Line>& lines, std::size_t& k, int indent, Node& out, int depth) {
    if (depth > kMaxDepth) return fail(lines[k].number, "nested more than 8 levels deep");
    while (k < lines.size() && lines[k].indent == indent) {
      const Line& ln = lines[k];
      if (!count_node(ln.begin)) return false;
      std::string key;
      std::size_t rest = 0;
      if (!split_key(ln, key, rest)) return false;
      Node value;
      if (!parse_block_value(lines, k, rest, indent, value, depth)) return false;
      out.add(std::move(key), std::move(value));
    }
    if (k < lines.size() && lines[k].indent > indent) return fail(lines[k].number, "unexpected indentation");
    return true;
  }

  // The value after "key:" on line k (from position rest); leaves k at the next line to read.
  bool parse_block_value(const std::vector<Line>& lines, std::size_t& k, std::size_t rest, int indent, Node& value,
                         int depth) {
    const Line& ln = lines[k];
    std::size_t i = rest;
    while (i < ln.end && s_[i] == ' ') ++i;
    if (i < ln.end && s_[i] == '!') {  // a tag such as !!opencv-matrix: the shape speaks for itself
      while (i < ln.end && s_[i] != ' ') ++i;
      while (i < ln.end && s_[i] == ' ') ++i;
    }
    value.line = ln.number;
    if (i >= ln.end) {  // a block below, or nothing
      ++k;
      if (k < lines.size() && lines[k].indent > indent) {
        const int inner = lines[k].indent;
        if (s_[lines[k].begin] == '[' || s_[lines[k].begin] == '{') {  // a flow value on the lines below
          std::size_t j = lines[k].begin;
          if (!parse_flow(j, value, depth + 1, true)) return false;
          while (k < lines.size() && lines[k].begin < j) ++k;
          if (k < lines.size() && lines[k].indent > indent) return fail(lines[k].number, "unexpected indentation");
          return true;
        }
        if (s_[lines[k].begin] == '-' && (lines[k].end == lines[k].begin + 1 || s_[lines[k].begin + 1] == ' '))
          return parse_block_list(lines, k, inner, value, depth + 1);
        value.kind = Node::Kind::Map;
        return parse_block_map(lines, k, inner, value, depth + 1);
      }
      value.kind = Node::Kind::Scalar;  // an empty value
      return true;
    }
    if (s_[i] == '[' || s_[i] == '{') {  // a flow value, perhaps over several lines
      std::size_t j = i;
      if (!parse_flow(j, value, depth + 1, true)) return false;
      // The flow value must end its line; the next line to read is the first that starts after it.
      std::size_t after = j;
      while (after < s_.size() && (s_[after] == ' ' || s_[after] == '\t' || s_[after] == '\r')) ++after;
      if (after < s_.size() && s_[after] != '\n' && s_[after] != '#')
        return fail(line_at(after), "text after the end of a value");
      ++k;
      while (k < lines.size() && lines[k].begin < j) ++k;
      return true;
    }
    value.kind = Node::Kind::Scalar;
    if (s_[i] == '"' || s_[i] == '\'') {
      if (!parse_quoted(i, value.text)) return false;
    } else {
      value.text = std::string(trim(s_.substr(i, ln.end - i)));
    }
    ++k;
    return true;
  }

  bool parse_block_list(const std::vector<Line>& lines, std::size_t& k, int indent, Node& out, int depth) {
    if (depth > kMaxDepth) return fail(lines[k].number, "nested more than 8 levels deep");
    out.kind = Node::Kind::List;
    while (k < lines.size() && lines[k].indent == indent && s_[lines[k].begin] == '-') {
      if (!count_node(lines[k].begin)) return false;
      Node item;
      item.line = lines[k].number;
      std::size_t i = lines[k].begin + 1;
      while (i < lines[k].end && s_[i] == ' ') ++i;
      if (i < lines[k].end && (s_[i] == '[' || s_[i] == '{')) {
        std::size_t j = i;
        if (!parse_flow(j, item, depth + 1, true)) return false;
        ++k;
        while (k < lines.size() && lines[k].begin < j) ++k;
      } else {
        item.text = std::string(trim(s_.substr(i, lines[k].end - i)));
        ++k;
      }
      out.items.push_back(std::move(item));
    }
    if (k < lines.size() && lines[k].indent > indent) return fail(lines[k].number, "unexpected indentation");
    return true;
  }

  // --- XML (OpenCV FileStorage) ---

  bool skip_xml_misc(std::size_t& i) {
    for (;;) {
      skip_ws(i, false);
      if (s_.substr(i, 4) == "<!--") {
        const std::size_t e = s_.find("-->", i + 4);
        if (e == std::string_view::npos) return fail(line_at(i), "a comment is not closed");
        i = e + 3;
      } else if (s_.substr(i, 2) == "<?") {
        const std::size_t e = s_.find("?>", i + 2);
        if (e == std::string_view::npos) return fail(line_at(i), "'<?' is not closed");
        i = e + 2;
      } else {
        return true;
      }
    }
  }

  static bool is_name_char(char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
           c == '.' || c == ':';
  }

  // One element: children make a map, text alone a scalar.
  bool parse_xml_element(std::size_t& i, std::string& name, Node& out, int depth) {
    if (depth > kMaxDepth) return fail(line_at(i), "nested more than 8 levels deep");
    if (!count_node(i)) return false;
    out.line = line_at(i);
    if (i >= s_.size() || s_[i] != '<') return fail(out.line, "expected an element");
    ++i;
    const std::size_t n0 = i;
    while (i < s_.size() && is_name_char(s_[i])) ++i;
    name = std::string(s_.substr(n0, i - n0));
    if (name.empty()) return fail(out.line, "an element without a name");
    // Attributes (type_id="opencv-matrix" and the like) are read over, not used.
    for (;;) {
      skip_ws(i, false);
      if (i >= s_.size()) return fail(out.line, "<" + name + "> is not closed");
      if (s_[i] == '/' || s_[i] == '>') break;
      while (i < s_.size() && is_name_char(s_[i])) ++i;
      skip_ws(i, false);
      if (i >= s_.size() || s_[i] != '=') return fail(line_at(i), "a malformed attribute in <" + name + ">");
      ++i;
      skip_ws(i, false);
      if (i >= s_.size() || (s_[i] != '"' && s_[i] != '\''))
        return fail(line_at(i), "an attribute value must be quoted");
      const char q = s_[i++];
      while (i < s_.size() && s_[i] != q) ++i;
      if (i >= s_.size()) return fail(out.line, "an attribute value is not closed");
      ++i;
    }
    if (s_[i] == '/') {
      if (i + 1 >= s_.size() || s_[i + 1] != '>') return fail(line_at(i), "expected '/>'");
      i += 2;
      out.kind = Node::Kind::Scalar;
      return true;
    }
    ++i;  // '>'
    std::string text;
    for (;;) {
      const std::size_t t0 = i;
      while (i < s_.size() && s_[i] != '<') ++i;
      text.append(s_.substr(t0, i - t0));
      if (i >= s_.size()) return fail(out.line, "<" + name + "> is not closed");
      if (s_.substr(i, 4) == "<!--" || s_.substr(i, 2) == "<?") {
        if (!skip_xml_misc(i)) return false;
        continue;
      }
      if (s_.substr(i, 2) == "</") {
        i += 2;
        const std::size_t c0 = i;
        while (i < s_.size() && is_name_char(s_[i])) ++i;
        if (s_.substr(c0, i - c0) != name) return fail(line_at(c0), "<" + name + "> is closed by another element");
        skip_ws(i, false);
        if (i >= s_.size() || s_[i] != '>') return fail(line_at(i), "expected '>'");
        ++i;
        break;
      }
      std::string child_name;
      Node child;
      if (!parse_xml_element(i, child_name, child, depth + 1)) return false;
      out.add(std::move(child_name), std::move(child));
    }
    if (!out.keys.empty()) {
      if (!trim(text).empty()) return fail(out.line, "<" + name + "> mixes text and elements");
      out.kind = Node::Kind::Map;
    } else {
      out.kind = Node::Kind::Scalar;
      out.text = std::string(trim(text));
    }
    return true;
  }

  bool parse_xml_document(std::size_t& i, Node& doc) {
    if (!skip_xml_misc(i)) return false;
    std::string name;
    if (!parse_xml_element(i, name, doc, 0)) return false;
    if (name != "opencv_storage") return fail(doc.line, "the root element is <" + name + ">, not <opencv_storage>");
    if (!skip_xml_misc(i)) return false;
    if (i != s_.size()) return fail(line_at(i), "text after </opencv_storage>");
    if (doc.kind != Node::Kind::Map) doc.kind = Node::Kind::Map;  // an empty storage
    return true;
  }
};

bool parse_number(std::string_view t, double& out) {
  t = trim(t);
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  if (t.empty()) return false;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), out);
  return r.ec == std::errc() && r.ptr == t.data() + t.size() && std::isfinite(out);
}

// A matrix as a flat row-major list: an {rows, cols, data} map (OpenCV, ROS),
// a list of numbers (one row), or a list of equal rows.
bool read_matrix(const Node& n, std::vector<double>& v, std::string& why) {
  v.clear();
  auto scalar_numbers = [&](const Node& s) {  // XML's data: numbers separated by white space
    std::string_view t = s.text;
    for (;;) {
      t = trim(t);
      if (t.empty()) return true;
      std::size_t e = 0;
      while (e < t.size() && !is_space(t[e])) ++e;
      double x = 0;
      if (!parse_number(t.substr(0, e), x)) {
        why = "'" + std::string(t.substr(0, e)) + "' is not a finite number";
        return false;
      }
      v.push_back(x);
      if (v.size() > kMaxMatrixSide * kMaxMatrixSide) {
        why = "more than 256 values";
        return false;
      }
      t.remove_prefix(e);
    }
  };
  auto list_numbers = [&](const Node& l) {
    for (const Node& e : l.items) {
      double x = 0;
      if (e.kind != Node::Kind::Scalar || !parse_number(e.text, x)) {
        why = e.kind == Node::Kind::Scalar ? "'" + e.text + "' is not a finite number" : "a value is not a number";
        return false;
      }
      v.push_back(x);
    }
    if (v.size() > kMaxMatrixSide * kMaxMatrixSide) {
      why = "more than 256 values";
      return false;
    }
    return true;
  };
  if (n.kind == Node::Kind::List) {
    if (!n.items.empty() && n.items.front().kind == Node::Kind::List) {  // rows
      const std::size_t cols = n.items.front().items.size();
      for (const Node& row : n.items) {
        if (row.kind != Node::Kind::List || row.items.size() != cols) {
          why = "rows of different lengths";
          return false;
        }
        if (!list_numbers(row)) return false;
      }
      return true;
    }
    return list_numbers(n);
  }
  if (n.kind != Node::Kind::Map) {
    why = "not a matrix";
    return false;
  }
  const Node *rows = n.find("rows"), *cols = n.find("cols"), *data = n.find("data");
  double r = 0, c = 0;
  if (rows == nullptr || cols == nullptr || data == nullptr) {
    why = "a matrix needs 'rows', 'cols' and 'data'";
    return false;
  }
  if (rows->kind != Node::Kind::Scalar || !parse_number(rows->text, r) || cols->kind != Node::Kind::Scalar ||
      !parse_number(cols->text, c) || r != std::floor(r) || c != std::floor(c) || r < 1 || c < 1 ||
      r > static_cast<double>(kMaxMatrixSide) || c > static_cast<double>(kMaxMatrixSide)) {
    why = "'rows' and 'cols' must be whole numbers from 1 to 16";
    return false;
  }
  if (data->kind == Node::Kind::List) {
    if (!list_numbers(*data)) return false;
  } else if (data->kind == Node::Kind::Scalar) {
    if (!scalar_numbers(*data)) return false;
  } else {
    why = "'data' is not a list of numbers";
    return false;
  }
  if (v.size() != static_cast<std::size_t>(r) * static_cast<std::size_t>(c)) {
    why = "'data' has " + std::to_string(v.size()) + " values for " + std::to_string(static_cast<int>(r)) + "x" +
          std::to_string(static_cast<int>(c));
    return false;
  }
  return true;
}

bool read_size(const Node* n, std::uint32_t& out) {
  double x = 0;
  if (n == nullptr || n->kind != Node::Kind::Scalar || !parse_number(n->text, x) || x != std::floor(x) || x < 1 ||
      x > 65535)
    return false;
  out = static_cast<std::uint32_t>(x);
  return true;
}

}  // namespace

bool parse_calibration(std::string_view text, std::string_view name, bc::CameraModel& out, std::string& error) {
  const std::string where = "calibration file '" + std::string(name) + "': ";
  if (text.size() > kMaxCalibrationBytes) {
    error = where + "larger than 64 KiB";
    return false;
  }
  Node doc;
  Parser parser(text);
  if (!parser.parse(doc)) {
    error = where + "line " + std::to_string(parser.error_line()) + ": " + parser.error();
    return false;
  }
  if (doc.kind != Node::Kind::Map) {
    error = where + "not a map of named values";
    return false;
  }
  std::vector<double> K, D;
  std::string why;
  const Node* k = doc.find("camera_matrix");
  if (k == nullptr || !read_matrix(*k, K, why)) {
    error = where + "missing or malformed 'camera_matrix'" + (why.empty() ? "" : " (" + why + ")");
    return false;
  }
  if (K.size() != 9) {
    error = where + "'camera_matrix' must be 3x3";
    return false;
  }
  why.clear();
  const Node* d = doc.find("distortion_coefficients");
  if (d == nullptr || !read_matrix(*d, D, why)) {
    error = where + "missing or malformed 'distortion_coefficients'" + (why.empty() ? "" : " (" + why + ")");
    return false;
  }
  const std::size_t nd = D.size();
  if (nd != 4 && nd != 5 && nd != 8 && nd != 12 && nd != 14) {
    error = where + "'distortion_coefficients' must have 4, 5, 8, 12 or 14 values (has " + std::to_string(nd) + ")";
    return false;
  }
  for (std::size_t i = 5; i < nd; ++i)
    if (D[i] != 0.0) {
      error = where + "rational, thin-prism and tilt distortion terms (coefficient " + std::to_string(i) +
              ") are not supported; only k1 k2 p1 p2 k3";
      return false;
    }
  bc::CameraModel cam;
  if (!read_size(doc.find("image_width"), cam.width) || !read_size(doc.find("image_height"), cam.height)) {
    error = where + "missing 'image_width' / 'image_height', or not a whole number from 1 to 65535";
    return false;
  }
  if (K[1] != 0.0 || K[3] != 0.0 || K[6] != 0.0 || K[7] != 0.0 || K[8] != 1.0) {
    error = where + "'camera_matrix' must be [fx 0 cx; 0 fy cy; 0 0 1] (zero skew)";
    return false;
  }
  cam.fx = K[0];
  cam.fy = K[4];
  cam.cx = K[2];
  cam.cy = K[5];
  for (std::size_t i = 0; i < 5; ++i) cam.dist[i] = i < nd ? D[i] : 0.0;
  const bc::CameraError e = cam.check_injective();
  if (e != bc::CameraError::Ok) {
    error = where + std::string(bc::camera_error_text(e));
    return false;
  }
  out = cam;
  return true;
}

std::string format_calibration(const bc::CameraModel& cam) {
  // OpenCV FileStorage's YAML layout, with 17 significant digits (exact round trip).
  auto num = [](double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.17g", x);
    std::string s = b;
    if (s.find_first_of(".en") == std::string::npos) s += '.';  // a real, as OpenCV writes it
    return s;
  };
  std::string t = "%YAML:1.0\n---\n";
  t += "image_width: " + std::to_string(cam.width) + "\n";
  t += "image_height: " + std::to_string(cam.height) + "\n";
  t += "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ " + num(cam.fx) + ", 0., " +
       num(cam.cx) + ", 0., " + num(cam.fy) + ", " + num(cam.cy) + ", 0., 0., 1. ]\n";
  t += "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: [ ";
  for (std::size_t i = 0; i < 5; ++i) t += num(cam.dist[i]) + (i + 1 < 5 ? ", " : " ]\n");
  return t;
}

}  // namespace boundloc::platform::camera
