// SPDX-License-Identifier: Apache-2.0
#include "boundloc/sim/problem_json.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <unordered_map>
#include <vector>

#include "boundloc/decimal.hpp"

namespace boundloc::sim {

namespace {

using nlohmann::json;

/// Thrown inside the reader only, caught in parse_problem (host code).
struct Bad {
  std::string field;
  std::string message;
};

std::string num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

const json& need(const json& obj, const char* key, const std::string& path) {
  if (!obj.is_object()) throw Bad{path, "expected an object"};
  const auto it = obj.find(key);
  if (it == obj.end()) throw Bad{path.empty() ? key : path + "." + key, "missing field"};
  return *it;
}

/// Outward enclosures of the numbers of the document being read, by field path in the
/// reader's spelling ("robots[0].prior.x[1]"), taken from the numbers' text.
using Enclosures = std::unordered_map<std::string, Interval>;
thread_local const Enclosures* g_enclosures = nullptr;  // set by parse_problem() for the duration of parse()

/// Builds the DOM through nlohmann's SAX interface and keeps each number's enclosure.
/// Errors (syntax, 1e999, invalid UTF-8, nesting deeper than kMaxDepth) end the parse.
class EnclosingSax {
 public:
  static constexpr std::size_t kMaxDepth = 64;
  explicit EnclosingSax(json& root) : dom_(root, false) {}
  std::string error;
  Enclosures numbers;

  bool null() { return scalar() && dom_.null(); }
  bool boolean(bool v) { return scalar() && dom_.boolean(v); }
  bool number_integer(json::number_integer_t v) {
    return number(integer_enclosure(static_cast<long long>(v))) && dom_.number_integer(v);
  }
  bool number_unsigned(json::number_unsigned_t v) {
    return number(integer_enclosure(static_cast<unsigned long long>(v))) && dom_.number_unsigned(v);
  }
  bool number_float(json::number_float_t v, const std::string& text) {
    Interval e;
    const DecimalError de = decimal_enclosure(text, e);
    if (de != DecimalError::Ok) {
      error = child_path() + ": " + decimal_error_text(de);
      return false;
    }
    return number(e) && dom_.number_float(v, text);
  }
  bool string(std::string& v) { return scalar() && dom_.string(v); }
  bool binary(json::binary_t& v) { return scalar() && dom_.binary(v); }
  bool start_object(std::size_t n) { return open(false) && dom_.start_object(n); }
  bool key(std::string& k) {
    frames_.back().key = k;
    return dom_.key(k);
  }
  bool end_object() { return close() && dom_.end_object(); }
  bool start_array(std::size_t n) { return open(true) && dom_.start_array(n); }
  bool end_array() { return close() && dom_.end_array(); }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) {
    error = std::string("JSON syntax error: ") + e.what();
    return false;
  }

 private:
  struct Frame {
    std::string path;
    bool array = false;
    std::size_t index = 0;
    std::string key;
  };
  std::string child_path() const {
    if (frames_.empty()) return {};
    const Frame& f = frames_.back();
    if (f.array) return f.path + "[" + std::to_string(f.index) + "]";
    return f.path.empty() ? f.key : f.path + "." + f.key;
  }
  bool scalar() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
    return true;
  }
  bool number(const Interval& e) {
    numbers[child_path()] = e;
    return scalar();
  }
  bool open(bool array) {
    if (frames_.size() >= kMaxDepth) {
      error = child_path() + ": nested deeper than " + std::to_string(kMaxDepth) + " levels";
      return false;
    }
    frames_.push_back(Frame{child_path(), array, 0, {}});
    return true;
  }
  bool close() {
    frames_.pop_back();
    return scalar();
  }
  nlohmann::detail::json_sax_dom_parser<json> dom_;
  std::vector<Frame> frames_;
};

/// Printable ASCII only: other bytes (invalid UTF-8 echoed by a parser) as \xNN.
std::string printable(const std::string& s) {
  std::string out;
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c >= 0x20 && c < 0x7f) {
      out += ch;
    } else {
      static const char* kHex = "0123456789abcdef";
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    }
  }
  return out;
}

const json* opt(const json& obj, const char* key) {
  const auto it = obj.find(key);
  return it == obj.end() || it->is_null() ? nullptr : &*it;
}

double number(const json& v, const std::string& path) {
  if (!v.is_number()) throw Bad{path, "expected a number"};
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw Bad{path, "not a finite number"};
  return d;
}

std::int32_t integer(const json& v, const std::string& path) {
  if (!v.is_number_integer()) throw Bad{path, "expected an integer"};
  const auto i = v.get<std::int64_t>();
  if (i < std::numeric_limits<std::int32_t>::min() || i > std::numeric_limits<std::int32_t>::max())
    throw Bad{path, "integer out of range"};
  return static_cast<std::int32_t>(i);
}

/// The outward enclosure of the number at path (a point when the DOM did not come from text).
Interval enclosure(const json& v, const std::string& path) {
  const double d = number(v, path);
  if (g_enclosures != nullptr) {
    const auto it = g_enclosures->find(path);
    if (it != g_enclosures->end()) return it->second;
  }
  return Interval(d);
}

/// [lo, hi] read outward: lo rounded down, hi rounded up (formats/problem-v1.md, decimals).
Interval interval(const json& v, const std::string& path) {
  if (!v.is_array() || v.size() != 2) throw Bad{path, "expected an interval [lo, hi]"};
  const double lo = number(v[0], path + "[0]"), hi = number(v[1], path + "[1]");
  if (!(lo <= hi)) throw Bad{path, "reversed interval [" + num(lo) + ", " + num(hi) + "]"};
  return Interval(enclosure(v[0], path + "[0]").lb(), enclosure(v[1], path + "[1]").ub());
}

Box3 box3(const json& v, const std::string& path) {
  if (!v.is_array() || v.size() != 3) throw Bad{path, "expected three intervals"};
  Box3 b;
  for (std::size_t i = 0; i < 3; ++i) b[i] = interval(v[i], path + "[" + std::to_string(i) + "]");
  return b;
}

const json& array_of(const json& v, const std::string& path) {
  if (!v.is_array()) throw Bad{path, "expected an array"};
  return v;
}

void check_capacity(std::size_t n, std::size_t cap, const std::string& path) {
  if (n > cap) throw Bad{path, std::to_string(n) + " entries, capacity " + std::to_string(cap)};
}

constexpr const char* kPoseNames[6] = {"x", "y", "z", "roll", "pitch", "yaw"};

void parse(const json& doc, Problem& p) {
  if (!doc.is_object()) throw Bad{"", "the document is not a JSON object"};
  if (const json* f = opt(doc, "format")) {
    if (!f->is_string() || f->get<std::string>() != "boundloc-problem/1")
      throw Bad{"format", "expected \"boundloc-problem/1\""};
  }
  p = Problem{};
  const json& cam = need(doc, "camera", "");
  p.camera.fx = number(need(cam, "fx", "camera"), "camera.fx");
  p.camera.fy = number(need(cam, "fy", "camera"), "camera.fy");
  p.camera.cx = number(need(cam, "cx", "camera"), "camera.cx");
  p.camera.cy = number(need(cam, "cy", "camera"), "camera.cy");
  if (!(p.camera.fx > 0.0)) throw Bad{"camera.fx", "must be > 0"};
  if (!(p.camera.fy > 0.0)) throw Bad{"camera.fy", "must be > 0"};
  if (const json* w = opt(cam, "width")) p.camera.width = integer(*w, "camera.width");
  if (const json* h = opt(cam, "height")) p.camera.height = integer(*h, "camera.height");
  if (const json* R = opt(cam, "R_cam_robot")) {
    if (!R->is_array() || R->size() != 3) throw Bad{"camera.R_cam_robot", "expected a 3x3 array"};
    for (std::size_t i = 0; i < 3; ++i) {
      const std::string pi = "camera.R_cam_robot[" + std::to_string(i) + "]";
      if (!(*R)[i].is_array() || (*R)[i].size() != 3) throw Bad{pi, "expected a row of 3 numbers"};
      for (std::size_t j = 0; j < 3; ++j)
        p.camera.R_cam_robot[3 * i + j] = number((*R)[i][j], pi + "[" + std::to_string(j) + "]");
    }
  }
  if (const json* t = opt(cam, "t_cam_robot")) {
    if (!t->is_array() || t->size() != 3) throw Bad{"camera.t_cam_robot", "expected 3 numbers"};
    for (std::size_t j = 0; j < 3; ++j)
      p.camera.t_cam_robot[j] = number((*t)[j], "camera.t_cam_robot[" + std::to_string(j) + "]");
  }
  p.base_p_w = box3(need(need(doc, "base_station", ""), "position", "base_station"), "base_station.position");

  const json& lms = array_of(need(doc, "landmarks", ""), "landmarks");
  check_capacity(lms.size(), kMaxLandmarks, "landmarks");
  for (std::size_t i = 0; i < lms.size(); ++i) {
    const std::string path = "landmarks[" + std::to_string(i) + "]";
    const std::int32_t id = integer(need(lms[i], "id", path), path + ".id");
    if (p.find_landmark(id).has_value()) throw Bad{path + ".id", "duplicate landmark id " + std::to_string(id)};
    (void)p.add_landmark(id, box3(need(lms[i], "position", path), path + ".position"));
  }

  const json& robots = array_of(need(doc, "robots", ""), "robots");
  check_capacity(robots.size(), kMaxRobots, "robots");
  if (robots.empty()) throw Bad{"robots", "no robot"};
  for (std::size_t r = 0; r < robots.size(); ++r) {
    const std::string path = "robots[" + std::to_string(r) + "]";
    const json& ro = robots[r];
    const std::int32_t id = integer(need(ro, "id", path), path + ".id");
    if (p.find_robot(id).has_value()) throw Bad{path + ".id", "duplicate robot id " + std::to_string(id)};
    const json& pr = need(ro, "prior", path);
    PoseBox prior;
    for (std::size_t k = 0; k < 6; ++k)
      prior[k] = interval(need(pr, kPoseNames[k], path + ".prior"), path + ".prior." + kPoseNames[k]);
    const std::optional<std::size_t> ri = p.add_robot(id, prior);
    RobotInput& in = p.robots[*ri];
    if (const json* ips = opt(ro, "image_points")) {
      array_of(*ips, path + ".image_points");
      check_capacity(ips->size(), kMaxObservationsPerRobot, path + ".image_points");
      for (std::size_t o = 0; o < ips->size(); ++o) {
        const std::string po = path + ".image_points[" + std::to_string(o) + "]";
        const json& ip = (*ips)[o];
        const std::int32_t lid = integer(need(ip, "landmark", po), po + ".landmark");
        if (!p.find_landmark(lid)) throw Bad{po + ".landmark", "unknown landmark id " + std::to_string(lid)};
        (void)in.add_image_point(lid, interval(need(ip, "u", po), po + ".u"), interval(need(ip, "v", po), po + ".v"));
      }
    }
    if (const json* rb = opt(ro, "range_to_base")) {
      const Interval d = interval(*rb, path + ".range_to_base");
      if (d.ub() < 0.0) throw Bad{path + ".range_to_base", "negative range"};
      in.set_range_to_base(d);
    }
    // `truth` is deliberately not read here.
  }

  if (const json* irs = opt(doc, "inter_ranges")) {
    array_of(*irs, "inter_ranges");
    check_capacity(irs->size(), kMaxInterRanges, "inter_ranges");
    for (std::size_t i = 0; i < irs->size(); ++i) {
      const std::string path = "inter_ranges[" + std::to_string(i) + "]";
      const json& ir = (*irs)[i];
      const std::int32_t a = integer(need(ir, "a", path), path + ".a");
      const std::int32_t b = integer(need(ir, "b", path), path + ".b");
      if (!p.find_robot(a)) throw Bad{path + ".a", "unknown robot id " + std::to_string(a)};
      if (!p.find_robot(b)) throw Bad{path + ".b", "unknown robot id " + std::to_string(b)};
      if (a == b) throw Bad{path, "range from robot " + std::to_string(a) + " to itself"};
      const Interval d = interval(need(ir, "range", path), path + ".range");
      if (d.ub() < 0.0) throw Bad{path + ".range", "negative range"};
      for (std::size_t j = 0; j < p.inter_ranges.size(); ++j) {
        const InterRange& o = p.inter_ranges[j];
        if ((o.a == a && o.b == b) || (o.a == b && o.b == a))
          throw Bad{path, "duplicate range between robots " + std::to_string(a) + " and " + std::to_string(b)};
      }
      (void)p.add_inter_range(a, b, d);
    }
  }

  const json& s = need(doc, "solver", "");
  p.solver.epsilon_m = number(need(s, "epsilon", "solver"), "solver.epsilon");
  // problem-v1's epsilon is absolute: every box at or above it is bisected (no epsilon_rel).
  p.solver.epsilon_rel = 0.0;
  if (!(p.solver.epsilon_m > 0.0)) throw Bad{"solver.epsilon", "must be > 0"};
  p.solver.epsilon_yaw_rad = p.solver.epsilon_m;
  if (const json* e = opt(s, "epsilon_yaw")) {
    p.solver.epsilon_yaw_rad = number(*e, "solver.epsilon_yaw");
    if (!(p.solver.epsilon_yaw_rad > 0.0)) throw Bad{"solver.epsilon_yaw", "must be > 0"};
  }
  if (const json* m = opt(s, "max_boxes")) {
    if (!m->is_number_integer() || m->get<std::int64_t>() < 0)
      throw Bad{"solver.max_boxes", "expected an integer >= 0"};
    p.solver.max_boxes = m->get<std::uint64_t>();
  }
  if (const json* q = opt(s, "max_outliers")) {
    if (!q->is_number_integer() || q->get<std::int64_t>() < 0 ||
        q->get<std::int64_t>() > std::int64_t{std::numeric_limits<std::uint32_t>::max()})
      throw Bad{"solver.max_outliers", "expected an integer >= 0 (at most 4294967295)"};
    p.solver.max_outliers = q->get<std::uint32_t>();
  }
  if (const json* d = opt(s, "deadline_ms")) {
    const double ms = number(*d, "solver.deadline_ms");
    if (ms < 0.0) throw Bad{"solver.deadline_ms", "must be >= 0"};
    p.solver.deadline_us = static_cast<std::uint64_t>(std::ceil(ms * 1000.0));
  }

  const ProblemCheck c = p.validate();
  if (!c.ok()) {
    std::string field = to_string(c.field);
    if (c.index) {  // put the index into the first [] of the path
      const auto pos = field.find("[]");
      if (pos != std::string::npos) field.replace(pos, 2, "[" + std::to_string(*c.index) + "]");
    }
    if (c.field == ProblemField::RobotPrior && c.sub_index && *c.sub_index < 6)
      field += std::string(".") + kPoseNames[*c.sub_index];
    throw Bad{field, to_string(c.error)};
  }
}

json iv(const Interval& a) { return json::array({a.lb(), a.ub()}); }

json box3_json(const Box3& b) { return json::array({iv(b[0]), iv(b[1]), iv(b[2])}); }

json pose_json(const Pose& p) {
  json o = json::object();
  for (std::size_t k = 0; k < 6; ++k) o[kPoseNames[k]] = p[k];
  return o;
}

}  // namespace

json problem_to_json(const Problem& p, std::span<const Pose> truth) {
  json d;
  d["format"] = "boundloc-problem/1";
  const Camera& c = p.camera;
  json R = json::array();
  for (std::size_t r = 0; r < 3; ++r)
    R.push_back(json::array({c.R_cam_robot[3 * r], c.R_cam_robot[3 * r + 1], c.R_cam_robot[3 * r + 2]}));
  d["camera"] = {
      {"fx", c.fx},       {"fy", c.fy},
      {"cx", c.cx},       {"cy", c.cy},
      {"width", c.width}, {"height", c.height},
      {"R_cam_robot", R}, {"t_cam_robot", json::array({c.t_cam_robot[0], c.t_cam_robot[1], c.t_cam_robot[2]})}};
  d["base_station"] = {{"position", box3_json(p.base_p_w)}};
  d["landmarks"] = json::array();
  for (std::size_t i = 0; i < p.landmarks.size(); ++i)
    d["landmarks"].push_back({{"id", p.landmarks[i].id}, {"position", box3_json(p.landmarks[i].p_w)}});
  d["robots"] = json::array();
  for (std::size_t k = 0; k < p.robots.size(); ++k) {
    const RobotInput& r = p.robots[k];
    json jr;
    jr["id"] = r.id;
    for (std::size_t c6 = 0; c6 < 6; ++c6) jr["prior"][kPoseNames[c6]] = iv(r.prior[c6]);
    jr["image_points"] = json::array();
    for (std::size_t o = 0; o < r.image_points.size(); ++o)
      jr["image_points"].push_back({{"landmark", r.image_points[o].landmark_id},
                                    {"u", iv(r.image_points[o].u_px)},
                                    {"v", iv(r.image_points[o].v_px)}});
    if (r.has_range_to_base) jr["range_to_base"] = iv(r.range_to_base_m);
    if (k < truth.size()) jr["truth"] = pose_json(truth[k]);
    d["robots"].push_back(jr);
  }
  d["inter_ranges"] = json::array();
  for (std::size_t i = 0; i < p.inter_ranges.size(); ++i)
    d["inter_ranges"].push_back(
        {{"a", p.inter_ranges[i].a}, {"b", p.inter_ranges[i].b}, {"range", iv(p.inter_ranges[i].range_m)}});
  d["solver"] = {{"epsilon", p.solver.epsilon_m},
                 {"epsilon_yaw", p.solver.epsilon_yaw_rad},
                 {"max_boxes", p.solver.max_boxes},
                 {"deadline_ms", static_cast<double>(p.solver.deadline_us) / 1000.0}};
  if (p.solver.max_outliers != 0) d["solver"]["max_outliers"] = p.solver.max_outliers;
  return d;
}

bool parse_problem(const std::string& text, Problem& p, ReadError& err) {
  try {
    json doc;
    EnclosingSax sax(doc);
    if (!json::sax_parse(text, &sax) || !sax.error.empty()) {
      err = ReadError{"", printable(sax.error.empty() ? std::string("JSON syntax error") : sax.error)};
      return false;
    }
    struct Scope {  // the enclosures are valid for this parse only
      explicit Scope(const Enclosures& e) { g_enclosures = &e; }
      ~Scope() { g_enclosures = nullptr; }
    } scope(sax.numbers);
    parse(doc, p);
  } catch (const Bad& b) {
    err = ReadError{printable(b.field), printable(b.message)};
    return false;
  } catch (const std::exception& e) {
    err = ReadError{"", printable(e.what())};
    return false;
  }
  return true;
}

namespace {

/// The whole file as text; false (and err) when it cannot be opened.
bool read_text(const std::string& path, std::string& text, ReadError& err) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    err = ReadError{"", "cannot open the file"};
    return false;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  text = ss.str();
  return true;
}

}  // namespace

bool read_problem_file(const std::string& path, Problem& p, ReadError& err) {
  std::string text;
  return read_text(path, text, err) && parse_problem(text, p, err);
}

namespace {

/// Parses text with the enclosing SAX; false and err on a syntax error.
bool sax_parse(const std::string& text, json& doc, Enclosures& numbers, ReadError& err) {
  EnclosingSax sax(doc);
  if (!json::sax_parse(text, &sax) || !sax.error.empty()) {
    err = ReadError{"", printable(sax.error.empty() ? std::string("JSON syntax error") : sax.error)};
    return false;
  }
  numbers = std::move(sax.numbers);
  return true;
}

double bound(const json& m, const char* key, const std::string& path) {
  const double v = number(need(m, key, path), path + "." + key);
  if (!(v >= 0.0)) throw Bad{path + "." + key, "must be >= 0"};
  return v;
}

}  // namespace

std::uint64_t Sequence::t_us(std::size_t k) const {
  return static_cast<std::uint64_t>(std::llround((t_s[k] - t_s[0]) * 1e6));
}

bool is_sequence_text(const std::string& text) {
  try {
    const json doc = json::parse(text, nullptr, false);
    if (!doc.is_object()) return false;
    const auto it = doc.find("format");
    return it != doc.end() && it->is_string() && it->get<std::string>() == "boundloc-sequence/1";
  } catch (const std::exception&) {
    return false;
  }
}

bool parse_sequence(const std::string& text, Sequence& s, ReadError& err) {
  s = Sequence{};
  std::string prefix;  // the epoch being read, for errors thrown by parse()
  try {
    json doc;
    Enclosures numbers;
    if (!sax_parse(text, doc, numbers, err)) return false;
    if (!doc.is_object()) throw Bad{"", "the document is not a JSON object"};
    const json& f = need(doc, "format", "");
    if (!f.is_string() || f.get<std::string>() != "boundloc-sequence/1")
      throw Bad{"format", "expected \"boundloc-sequence/1\""};
    const json& motion = array_of(need(doc, "motion", ""), "motion");
    for (std::size_t i = 0; i < motion.size(); ++i) {
      const std::string path = "motion[" + std::to_string(i) + "]";
      MotionBounds m;
      m.id = integer(need(motion[i], "id", path), path + ".id");
      for (const MotionBounds& o : s.motion)
        if (o.id == m.id) throw Bad{path + ".id", "duplicate robot id " + std::to_string(m.id)};
      m.max_speed_mps = bound(motion[i], "max_speed_mps", path);
      m.max_vertical_speed_mps = bound(motion[i], "max_vertical_speed_mps", path);
      m.max_yaw_rate_rps = bound(motion[i], "max_yaw_rate_rps", path);
      s.motion.push_back(m);
    }
    const json& epochs = array_of(need(doc, "epochs", ""), "epochs");
    // Each epoch's number enclosures, keyed as parse() spells them (without "epochs[k].").
    std::vector<Enclosures> per_epoch(epochs.size());
    for (auto& [key, e] : numbers) {
      if (key.rfind("epochs[", 0) != 0) continue;
      const auto close = key.find("].", 7);
      if (close == std::string::npos) continue;
      const std::size_t k = std::strtoull(key.c_str() + 7, nullptr, 10);
      if (k < per_epoch.size()) per_epoch[k][key.substr(close + 2)] = e;
    }
    for (std::size_t k = 0; k < epochs.size(); ++k) {  // grown as read: memory follows the valid text
      const std::string path = "epochs[" + std::to_string(k) + "]";
      s.epochs.emplace_back();
      s.truth.emplace_back();
      s.has_truth.emplace_back();
      s.t_s.push_back(number(need(epochs[k], "t_s", path), path + ".t_s"));
      if (k > 0 && !(s.t_s[k] > s.t_s[k - 1]))
        throw Bad{path + ".t_s", "not after epochs[" + std::to_string(k - 1) + "].t_s (" + num(s.t_s[k - 1]) + ")"};
      if (!std::isfinite(s.t_s[k] - s.t_s[0]) || std::fabs(s.t_s[k] - s.t_s[0]) > 1e9)
        throw Bad{path + ".t_s", "more than 1e9 s after epochs[0].t_s"};
      prefix = path + ".";
      struct Scope {
        explicit Scope(const Enclosures& e) { g_enclosures = &e; }
        ~Scope() { g_enclosures = nullptr; }
      } scope(per_epoch[k]);
      parse(epochs[k], s.epochs[k]);
      prefix.clear();
      (void)read_truth(epochs[k], s.truth[k], s.has_truth[k]);
    }
  } catch (const Bad& b) {
    err = ReadError{printable(prefix + b.field), printable(b.message)};
    return false;
  } catch (const std::exception& e) {
    err = ReadError{printable(prefix), printable(e.what())};
    return false;
  }
  return true;
}

bool read_sequence_file(const std::string& path, Sequence& s, ReadError& err) {
  std::string text;
  return read_text(path, text, err) && parse_sequence(text, s, err);
}

json sequence_to_json(std::span<const MotionBounds> motion, std::span<const double> t_s,
                      std::span<const Problem> epochs, std::span<const std::vector<Pose>> truth) {
  json d = json::object();
  d["format"] = "boundloc-sequence/1";
  json m = json::array();
  for (const MotionBounds& b : motion)
    m.push_back({{"id", b.id},
                 {"max_speed_mps", b.max_speed_mps},
                 {"max_vertical_speed_mps", b.max_vertical_speed_mps},
                 {"max_yaw_rate_rps", b.max_yaw_rate_rps}});
  d["motion"] = m;
  json e = json::array();
  for (std::size_t k = 0; k < epochs.size() && k < t_s.size(); ++k) {
    json o = k < truth.size() ? problem_to_json(epochs[k], truth[k]) : problem_to_json(epochs[k]);
    o["t_s"] = t_s[k];
    e.push_back(std::move(o));
  }
  d["epochs"] = e;
  return d;
}

json sequence_epoch_json(const Problem& p, const Result& r, double solve_ms, double t_s, TrackPath path) {
  json o = result_to_json(p, r, solve_ms);
  o["t_s"] = t_s;
  o["track"] = to_string(path);  // extra field: the tracker's path (tracker.hpp)
  return o;
}

json sequence_result_json(json epochs) {
  return json{{"format", "boundloc-sequence-result/1"}, {"epochs", std::move(epochs)}};
}

bool read_truth(const json& doc, std::array<Pose, kMaxRobots>& truth, std::array<bool, kMaxRobots>& has) {
  has.fill(false);
  bool any = false;
  try {
    const json& robots = doc.at("robots");
    for (std::size_t r = 0; r < robots.size() && r < kMaxRobots; ++r) {
      const auto it = robots[r].find("truth");
      if (it == robots[r].end()) continue;
      for (std::size_t k = 0; k < 6; ++k) truth[r][k] = it->at(kPoseNames[k]).get<double>();
      has[r] = true;
      any = true;
    }
  } catch (const json::exception&) {
    return false;
  }
  return any;
}

json result_to_json(const Problem& p, const Result& r, double solve_ms) {
  json doc = json::object();
  doc["format"] = "boundloc-result/1";
  if (r.status == SolveStatus::InvalidProblem) return error_result_json(to_string(r.check.error));
  doc["status"] = r.status == SolveStatus::Infeasible ? "empty" : "ok";
  doc["solver_status"] = to_string(r.status);
  json robots = json::array();
  for (std::size_t i = 0; i < r.robots.size(); ++i) {
    const RobotResult& rr = r.robots[i];
    json o = json::object();
    o["id"] = rr.id;
    if (r.status != SolveStatus::Infeasible) {
      json h = json::object();
      for (std::size_t k = 0; k < 6; ++k) h[kPoseNames[k]] = iv(rr.hull[k]);
      o["hull"] = h;
      json boxes = json::array();
      for (std::size_t b = 0; b < rr.boxes.size(); ++b)
        boxes.push_back({{"x", iv(rr.boxes[b][0])}, {"y", iv(rr.boxes[b][1])}, {"yaw", iv(rr.boxes[b][2])}});
      o["boxes"] = boxes;
      o["boxes_merged"] = rr.boxes_merged;
      o["center"] = pose_json(rr.center);
      o["refined"] = pose_json(rr.refined);
      // Extra field: the yaw arc is wider than kYawAmbiguousRad, the estimates' yaw mean nothing.
      o["yaw_ambiguous"] = rr.yaw_ambiguous;
    } else {
      o["hull"] = nullptr;
      o["boxes"] = json::array();
    }
    robots.push_back(o);
  }
  doc["robots"] = robots;
  if (p.solver.max_outliers != 0) {
    json outliers = json::array();
    for (std::size_t i = 0; i < r.outliers.size() && i < kMaxMeasurements; ++i) {
      const MeasurementId& m = r.outliers[i];
      switch (m.kind) {
        case MeasurementId::Kind::ImagePoint:
          outliers.push_back({{"kind", "image_point"}, {"robot", m.robot}, {"landmark", m.landmark}});
          break;
        case MeasurementId::Kind::RangeToBase:
          outliers.push_back({{"kind", "range_to_base"}, {"robot", m.robot}});
          break;
        case MeasurementId::Kind::InterRange:
          outliers.push_back({{"kind", "inter_range"}, {"a", m.a}, {"b", m.b}});
          break;
      }
    }
    doc["outliers"] = outliers;
  }
  doc["stats"] = {{"boxes_processed", r.stats.boxes_processed},
                  {"solve_ms", solve_ms},
                  {"budget_exhausted", r.stats.box_budget_reached || r.stats.deadline_reached},
                  {"box_budget_reached", r.stats.box_budget_reached},
                  {"deadline_reached", r.stats.deadline_reached},
                  {"capacity_reached", r.stats.capacity_reached},
                  {"contractor_calls", r.stats.contractor_calls},
                  {"coupling_rounds", r.stats.coupling_rounds}};
  return doc;
}

json error_result_json(const std::string& message) {
  return json{{"format", "boundloc-result/1"}, {"status", "error"}, {"message", message}};
}

}  // namespace boundloc::sim
